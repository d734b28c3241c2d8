#include "dosator/core/neighbour_list.hpp"

#include "dosator/core/cell_grid.hpp"
#include "dosator/core/wall_history.hpp"
#include "dosator/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <omp.h>
#include <sstream>
#include <utility>

namespace dosator {

bool NeighbourList::needs_rebuild(const Particles& p) const {
  if (position_at_build.size() != p.size() || row_start.size() != p.size() + 1) return true;
  const double limit2 = 0.25 * skin * skin;
  bool rebuild = false;
  const std::size_t n = p.size();
#pragma omp parallel for schedule(static) reduction(|| : rebuild)
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 d = p.position[i] - position_at_build[i];
    rebuild = rebuild || dot(d, d) > limit2;
  }
  return rebuild;
}

namespace {
// NeighbourList::pair_history as stored (the flip negates the spring alone, so it applies to either form).
PackedHistory stored_pair_history(const NeighbourList& l, std::uint32_t i, std::uint32_t j) {
  if (l.row_start.size() < 2) return {};
  for (std::uint32_t k = l.row_start[i]; k < l.row_start[i + 1]; ++k)
    if (l.partner[k] == j) return l.history[k];
  for (std::uint32_t k = l.row_start[j]; k < l.row_start[j + 1]; ++k)
    if (l.partner[k] == i) {
      PackedHistory flipped = l.history[k];
      flipped.spring = -flipped.spring;
      return flipped;
    }
  return {};
}
} // namespace

ContactHistory NeighbourList::pair_history(std::uint32_t i, std::uint32_t j) const {
  return unpack(stored_pair_history(*this, i, j));
}

// Rebuilds then happen about every (r_min / 8) / (v_max dt) steps, e.g. every ~80 steps at 0.8 m/s,
// dt = 1e-7 s, r_min = 50 um.
double default_skin(const std::vector<double>& radius) {
  double r_min = std::numeric_limits<double>::infinity();
  for (double r : radius)
    r_min = std::min(r_min, r);
  return std::isfinite(r_min) ? 0.25 * r_min : 0.0;
}

namespace {

// v resized to n, its storage kept where it is large enough and otherwise replaced with room to spare: the
// list's arrays are refilled at every rebuild with slightly different lengths, and storage freed and
// allocated anew each time leaves holes in the heap that stay resident (bench/RESULTS.md, "Memory at
// peak, session 18").
template <class T>
void fit(std::vector<T>& v, std::size_t n) {
  if (v.capacity() < n) {
    std::vector<T>().swap(v);
    v.reserve(n + n / 8);
  }
  v.resize(n);
}

// Smallest and largest coordinate a of the points (min and max are exact: any split gives the same values).
std::pair<double, double> bounds(const std::vector<Vec3>& x, int a) {
  double lo = x[0][a], hi = lo;
  const std::size_t n = x.size();
#pragma omp parallel for schedule(static) reduction(min : lo) reduction(max : hi)
  for (std::size_t i = 0; i < n; ++i) {
    lo = std::min(lo, x[i][a]);
    hi = std::max(hi, x[i][a]);
  }
  return {lo, hi};
}

double largest(const std::vector<double>& r) {
  double r_max = 0.0;
  const std::size_t n = r.size();
#pragma omp parallel for schedule(static) reduction(max : r_max)
  for (std::size_t i = 0; i < n; ++i)
    r_max = std::max(r_max, r[i]);
  return r_max;
}

// Counts c[1..n] in place to their running sums (c[0] = 0 stays): per static block of threads a partial
// sum, then each block adds the sums of the blocks before it. Integer sums, so exactly the serial result.
void prefix_sum(std::vector<std::uint32_t>& c) {
  const std::size_t n = c.size() - 1;
  // Allocated before the team starts: on the main thread's heap.
  std::vector<std::uint32_t> block_sum(static_cast<std::size_t>(std::max(omp_get_max_threads(), 1)) + 1, 0);
#pragma omp parallel
  {
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    const auto threads = static_cast<std::size_t>(omp_get_num_threads()); // <= omp_get_max_threads()
    const std::size_t begin = 1 + n * t / threads, end = 1 + n * (t + 1) / threads;
    for (std::size_t i = begin + 1; i < end; ++i)
      c[i] += c[i - 1];
    block_sum[t + 1] = end > begin ? c[end - 1] : 0;
#pragma omp barrier
    std::uint32_t offset = 0;
    for (std::size_t u = 0; u <= t; ++u)
      offset += block_sum[u];
    for (std::size_t i = begin; i < end; ++i)
      c[i] += offset;
  }
}

// The list's cells, no smaller than the cutoff 2 R_max + reach + skin, so that every pair within reach lies
// in the same or adjacent cells. Periodic axes span the box and need >= 3 cells (the stencil then never
// visits a cell twice); open axes span the particles' bounds.
CellGrid list_grid(const Particles& p, const Box& box, double cutoff) {
  CellGrid g;
  for (int a = 0; a < 3; ++a) {
    if (box.periodic[a]) {
      g.fit_axis(a, box.lo[a], box.length(a), cutoff, true);
      if (g.cells(a) < 3) {
        std::ostringstream msg;
        msg << "box: periodic axis "
            << "xyz"[a] << " has length " << box.length(a) << " m, shorter than 3 cutoffs (" << 3 * cutoff
            << " m = 3 x (largest diameter + cohesion range + skin)); enlarge the box or make the axis "
               "non-periodic";
        throw InputError(msg.str());
      }
      continue;
    }
    const auto [lo, hi] = bounds(p.position, a);
    g.fit_axis(a, lo, hi - lo, cutoff, false);
  }
  // Slabs along x, one cell column each. A periodic ring needs an even count >= 4 so that even and odd
  // slabs never share particles; an odd periodic count merges to one fewer (larger) cell columns.
  if (box.periodic[0] && g.cells(0) % 2 == 1 && g.cells(0) >= 5) g.set_cell_count(0, g.cells(0) - 1);
  return g;
}

// Slabs are the cell columns along x; one slab holds everything on a periodic ring that cannot split
// into an even count (3 columns).
int slab_count(const CellGrid& g) {
  return !g.periodic(0) || g.cells(0) % 2 == 0 ? g.cells(0) : 1;
}

// Particles of slab s are [start[s], start[s+1]) of the cell-sorted order.
std::vector<std::uint32_t> slab_ranges(const CellGrid& g, int slabs,
                                       const std::vector<std::uint32_t>& cell_start) {
  const std::size_t cells_per_column =
      static_cast<std::size_t>(g.cells(1)) * static_cast<std::size_t>(g.cells(2));
  std::vector<std::uint32_t> start(static_cast<std::size_t>(slabs) + 1, 0);
  for (int s = 0; s <= slabs; ++s) {
    const std::size_t column =
        slabs == 1 ? (s == 0 ? 0 : static_cast<std::size_t>(g.cells(0))) : static_cast<std::size_t>(s);
    start[static_cast<std::size_t>(s)] = cell_start[column * cells_per_column];
  }
  return start;
}

// Partners of particle i in the half list, in list order. Ownership of a pair (whose row lists it):
// within one slab the lower index; across slabs the particle of slab s owns its pairs with slab s+1
// (cyclically on a periodic ring). With slabs = cell columns and particles sorted by cell (x slowest),
// that means: skip column x-1, take all of column x+1, and in column x (or everywhere when there is one
// slab) keep j > i, i.e. cells after i's own cell entirely, its own cell from i+1 on. The same pairs in
// the same order as testing every candidate, at half the cost.
struct HalfListSearch {
  const Particles& p;
  const CellGrid& grid;
  const std::vector<std::uint32_t>& cell_start;
  bool by_slab; // more than one slab: only the x-forward half of the stencil
  Vec3 half, full;
  double margin; // listed: |d| < R_i + R_j + margin

  template <class Emit>
  void partners(std::uint32_t i, Emit&& emit) const {
    const Vec3& xi = p.position[i];
    const CellGrid::Coordinates c = grid.coordinates(xi);
    const std::size_t own_cell = grid.index(c);
    auto scan = [&](std::size_t cell, const CellGrid::Coordinates& offset) {
      std::uint32_t first = cell_start[cell];
      if (offset[0] == 0 || !by_slab) {
        if (cell < own_cell) return;
        if (cell == own_cell) first = i + 1;
      }
      for (std::uint32_t j = first; j < cell_start[cell + 1]; ++j) {
        const Vec3 d = minimum_image(xi - p.position[j], half, full);
        const double reach = p.radius[i] + p.radius[j] + margin;
        if (dot(d, d) < reach * reach) emit(j);
      }
    };
    grid.for_each_neighbour_cell(c, scan, by_slab ? 0 : -1);
  }
};

// Fills row_start and partner for the sorted particles (history sized to match, not written: the caller
// carries or zeroes it): a counting pass, then a filling pass.
void build_half_list(const HalfListSearch& search, std::size_t n, NeighbourList& list) {
  fit(list.row_start, n + 1);
  std::fill(list.row_start.begin(), list.row_start.end(), 0u);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t count = 0;
    search.partners(static_cast<std::uint32_t>(i), [&](std::uint32_t) { ++count; });
    list.row_start[i + 1] = count;
  }
  prefix_sum(list.row_start);
  fit(list.partner, list.row_start[n]);
  fit(list.history, list.row_start[n]); // every entry written by carry_history or zeroed by the caller
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t k = list.row_start[i];
    search.partners(static_cast<std::uint32_t>(i), [&](std::uint32_t j) { list.partner[k++] = j; });
  }
}

// The list reduced to its pairs with a history (touching, or touched since their last zeroing), in the same
// rows and order: what carry_history reads of a previous list, since a pair it does not find reads as zero,
// as the dropped pairs' histories are. A rebuild holds this while it refills the list's arrays.
void pairs_with_history(const NeighbourList& l, NeighbourList& kept) {
  const std::size_t n = l.row_start.size() - 1;
  fit(kept.row_start, n + 1);
  kept.row_start[0] = 0;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t count = 0;
    for (std::uint32_t e = l.row_start[i]; e < l.row_start[i + 1]; ++e)
      count += holds_history(l.history[e]) ? 1 : 0;
    kept.row_start[i + 1] = count;
  }
  prefix_sum(kept.row_start);
  fit(kept.partner, kept.row_start[n]);
  fit(kept.history, kept.row_start[n]);
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t k = kept.row_start[i];
    for (std::uint32_t e = l.row_start[i]; e < l.row_start[i + 1]; ++e)
      if (holds_history(l.history[e])) {
        kept.partner[k] = l.partner[e];
        kept.history[k++] = l.history[e];
      }
  }
}

// to = from, the copy in parallel (static: each thread writes the block of particles it owns).
void copy_positions(const std::vector<Vec3>& from, std::vector<Vec3>& to) {
  fit(to, from.size());
  const std::size_t n = from.size();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    to[i] = from[i];
}

} // namespace

void carry_history(const NeighbourList& previous, const std::vector<std::uint32_t>& previous_index,
                   NeighbourList& list) {
  const std::size_t n = list.row_start.empty() ? 0 : list.row_start.size() - 1;
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t e = list.row_start[i]; e < list.row_start[i + 1]; ++e)
      list.history[e] = stored_pair_history(previous, previous_index[i], previous_index[list.partner[e]]);
}

void rebuild_neighbour_list(Particles& p, const Box& box, double skin, NeighbourList& list,
                            std::vector<std::uint32_t>& new_to_old, double reach, NeighbourList* carry) {
  const std::size_t n = p.size();
  const double margin = skin + reach; // beyond R_i + R_j (reach 0: the skin, bit for bit)
  // Checked first (it throws for a short periodic axis), so that a refused rebuild leaves the list as it was.
  const CellGrid grid = n > 0 ? list_grid(p, box, 2.0 * largest(p.radius) + margin) : CellGrid{};
  list.skin = skin;
  list.reach = reach;
  ++list.builds;
  if (n == 0) { // nothing to sort: one empty slab
    list.row_start = {0};
    list.partner.clear();
    list.history.clear();
    list.slab_start = {0, 0};
    list.position_at_build.clear();
    new_to_old.clear();
    return;
  }
  // Only the pairs with a history are carried over (into `carry`'s storage, kept by the caller between
  // rebuilds); the list's own arrays are then refilled in place.
  NeighbourList local;
  NeighbourList& previous = carry != nullptr ? *carry : local;
  const bool carried = list.row_start.size() == n + 1;
  if (carried) pairs_with_history(list, previous);
  grid.wrap(p.position); // periodic coordinates are continuous between builds
  // Spatial order, x slowest; the sort is stable, so the order is a pure function of the state.
  CellBins bins = grid.bin(p.position);
  p.permute(bins.order);
  const int slabs = slab_count(grid);
  list.slab_start = slab_ranges(grid, slabs, bins.cell_start);
  build_half_list({p, grid, bins.cell_start, slabs > 1, box.half_length(), box.full_length(), margin}, n,
                  list);
  if (carried)
    carry_history(previous, bins.order, list);
  else
    std::fill(list.history.begin(), list.history.end(), PackedHistory{});
  copy_positions(p.position, list.position_at_build);
  new_to_old = std::move(bins.order);
}

std::vector<std::pair<std::uint32_t, std::uint32_t>> brute_force_pairs(const Particles& p, const Box& box,
                                                                       double skin) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  const Vec3 half = box.half_length(), full = box.full_length();
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t j = i + 1; j < p.size(); ++j) {
      const Vec3 d = minimum_image(p.position[i] - p.position[j], half, full);
      const double reach = p.radius[i] + p.radius[j] + skin;
      if (dot(d, d) < reach * reach) pairs.emplace_back(i, j);
    }
  return pairs;
}

} // namespace dosator
