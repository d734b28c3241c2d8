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
    v.reserve(list_capacity(n));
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

// Fills row_start and partner for the sorted particles (history not touched: the caller sizes it and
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
  fit(list.partner, list.row_start[n]); // list.history: sized by the caller, which carries or zeroes it
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t k = list.row_start[i];
    search.partners(static_cast<std::uint32_t>(i), [&](std::uint32_t j) { list.partner[k++] = j; });
  }
}

// Marks an entry that no kept record maps to (target) and a full-row search that found nothing.
constexpr std::uint32_t no_entry = 0xFFFFFFFFu;

// The list's records with a history (touching, or touched since their last zeroing) moved to the front of
// list.history, in the same rows and order, their partners into c.target and their rows' CSR into
// c.row_start: what the carry reads of the previous list, since a pair it does not find reads as zero, as the
// dropped pairs' histories are. In place: each thread moves its static block of rows to the block's first
// entry, then the blocks are moved down in order; a record's destination is never after its source and a
// block's never reaches the next block's records, so no record is overwritten before it is read. Returns the
// count of kept records.
std::size_t keep_histories_in_place(NeighbourList& l, ListCarry& c) {
  const std::size_t n = l.row_start.size() - 1;
  fit(c.row_start, n + 1);
  c.row_start[0] = 0;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    std::uint32_t count = 0;
    for (std::uint32_t e = l.row_start[i]; e < l.row_start[i + 1]; ++e)
      count += holds_history(l.history[e]) ? 1 : 0;
    c.row_start[i + 1] = count;
  }
  prefix_sum(c.row_start);
  const std::size_t kept = c.row_start[n];
  fit(c.target, kept);
  // Allocated before the team starts: on the main thread's heap. Per block: its first row.
  std::vector<std::size_t> block_row(static_cast<std::size_t>(std::max(omp_get_max_threads(), 1)) + 1, n);
  std::size_t blocks = 1;
  PackedHistory* h = l.history.data();
#pragma omp parallel
  {
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    const auto threads = static_cast<std::size_t>(omp_get_num_threads()); // <= omp_get_max_threads()
    const std::size_t begin = n * t / threads, end = n * (t + 1) / threads;
    block_row[t] = begin;
#pragma omp single nowait
    blocks = threads;
    std::uint32_t to = l.row_start[begin]; // this block's own first entry
    for (std::size_t i = begin; i < end; ++i) {
      std::uint32_t k = c.row_start[i];
      for (std::uint32_t e = l.row_start[i]; e < l.row_start[i + 1]; ++e)
        if (holds_history(h[e])) {
          h[to++] = h[e];
          c.target[k++] = l.partner[e];
        }
    }
  }
  for (std::size_t b = 0; b < blocks; ++b) { // serial: block b's destination may hold block b - 1's records
    const std::size_t first = block_row[b], last = b + 1 < blocks ? block_row[b + 1] : n;
    const PackedHistory* from = h + l.row_start[first];
    PackedHistory* to = h + c.row_start[first]; // to <= from
    if (to != from) std::copy(from, from + (c.row_start[last] - c.row_start[first]), to);
  }
  return kept;
}

// The entry of pair (a, b) in the list: in a's row with partner b, or in b's row with partner a (flipped
// true); no_entry if not listed.
std::uint32_t find_entry(const NeighbourList& l, std::uint32_t a, std::uint32_t b, bool& flipped) {
  for (std::uint32_t e = l.row_start[a]; e < l.row_start[a + 1]; ++e)
    if (l.partner[e] == b) {
      flipped = false;
      return e;
    }
  for (std::uint32_t e = l.row_start[b]; e < l.row_start[b + 1]; ++e)
    if (l.partner[e] == a) {
      flipped = true;
      return e;
    }
  return no_entry;
}

// Each kept record's entry in the new list (c.target: its old partner in, its new entry out), the record
// oriented for it: a pair found in its other particle's row now has its spring negated, the history-flip of
// NeighbourList::pair_history. The same pairing as carry_history's search from the new entries: a pair is
// listed once in each list.
void find_targets(NeighbourList& list, ListCarry& c, const std::vector<std::uint32_t>& new_to_old) {
  const std::size_t n = new_to_old.size();
  fit(c.new_index, n);
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < n; ++k)
    c.new_index[new_to_old[k]] = static_cast<std::uint32_t>(k);
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t u = 0; u < n; ++u)
    for (std::uint32_t k = c.row_start[u]; k < c.row_start[u + 1]; ++k) {
      bool flipped = false;
      c.target[k] = find_entry(list, c.new_index[u], c.new_index[c.target[k]], flipped);
      if (c.target[k] != no_entry && flipped) list.history[k].spring = -list.history[k].spring;
    }
}

// Moves kept record k (at list.history[k]) to its entry c.target[k] in place and zeroes every entry that
// receives none. Records moving forward (target >= k) are moved from the last down, so each is read before
// anything is written over it; the few moving back are set aside first and placed last.
void place_kept(std::vector<PackedHistory>& history, ListCarry& c, std::size_t kept, std::size_t entries) {
  fit(c.received, (entries + 63) / 64);
  std::fill(c.received.begin(), c.received.end(), std::uint64_t{0});
  const auto mark = [&](std::uint32_t e) { c.received[e / 64] |= std::uint64_t{1} << (e % 64); };
  c.backward.clear();
  for (std::size_t k = 0; k < kept; ++k)
    if (c.target[k] != no_entry && c.target[k] < k) c.backward.emplace_back(c.target[k], history[k]);
  for (std::size_t k = kept; k-- > 0;) {
    const std::uint32_t e = c.target[k];
    if (e == no_entry || e < k) continue;
    history[e] = history[k];
    mark(e);
  }
  for (const auto& [e, record] : c.backward) {
    history[e] = record;
    mark(e);
  }
  const std::size_t words = c.received.size();
#pragma omp parallel for schedule(static)
  for (std::size_t w = 0; w < words; ++w) {
    const std::size_t first = 64 * w, last = std::min(first + 64, entries);
    for (std::size_t e = first; e < last; ++e)
      if (((c.received[w] >> (e - first)) & 1u) == 0) history[e] = PackedHistory{};
  }
}

// history resized to n with its first `keep` records kept (fit's policy otherwise: the storage stays where it
// is large enough, else is replaced with room to spare, here by a copy of the kept records).
void fit_keeping(std::vector<PackedHistory>& history, std::size_t n, std::size_t keep) {
  if (history.capacity() < n) {
    std::vector<PackedHistory> grown;
    grown.reserve(list_capacity(n));
    grown.assign(history.begin(), history.begin() + static_cast<std::ptrdiff_t>(keep));
    history.swap(grown);
  }
  history.resize(n);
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
                            std::vector<std::uint32_t>& new_to_old, double reach, ListCarry* carry) {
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
  // Only the pairs with a history are carried over, inside list.history (keep_histories_in_place); the
  // index arrays that go with them are `carry`'s, kept by the caller between rebuilds.
  ListCarry local;
  ListCarry& c = carry != nullptr ? *carry : local;
  const bool carried = list.row_start.size() == n + 1;
  const std::size_t kept = carried ? keep_histories_in_place(list, c) : 0;
  grid.wrap(p.position); // periodic coordinates are continuous between builds
  // Spatial order, x slowest; the sort is stable, so the order is a pure function of the state. It is
  // sorted into new_to_old's storage (the previous permutation is not read again): one 4 B per particle
  // array for both, handed back to new_to_old at the end.
  CellBins& bins = c.sort;
  bins.order.swap(new_to_old);
  grid.bin(p.position, bins);
  // The positions at build are dead until copy_positions below: their storage is the particles' scratch.
  p.permute(bins.order, list.position_at_build);
  const int slabs = slab_count(grid);
  list.slab_start = slab_ranges(grid, slabs, bins.cell_start);
  build_half_list({p, grid, bins.cell_start, slabs > 1, box.half_length(), box.full_length(), margin}, n,
                  list);
  const std::size_t entries = list.row_start[n];
  fit_keeping(list.history, std::max(entries, kept), kept);
  if (carried) {
    find_targets(list, c, bins.order);
    place_kept(list.history, c, kept, entries);
  } else {
    c.backward.clear();
    std::fill(list.history.begin(), list.history.end(), PackedHistory{});
  }
  list.history.resize(entries);
  copy_positions(p.position, list.position_at_build);
  new_to_old.swap(bins.order);
  // bins.order now holds what it held before the sort: nothing, unless the carry came with an order array of
  // its own; freed, so that one permutation array is kept.
  std::vector<std::uint32_t>().swap(bins.order);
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
