#include "dosator/process/packing.hpp"

#include "dosator/contact/parameters.hpp"
#include "dosator/core/cell_grid.hpp"
#include "dosator/core/neighbour_list.hpp"
#include "dosator/error.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

namespace dosator {

SizeDistribution thesis_size_distribution() {
  return {{100e-6, 130e-6, 160e-6, 190e-6, 220e-6}, {0.1, 0.2, 0.4, 0.2, 0.1}};
}

Random::Random(std::uint64_t seed) : state_(seed) {}

std::uint64_t Random::next() { // splitmix64 (Steele, Lea & Flood 2014): fixed output on every platform
  std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

double Random::uniform() {
  return static_cast<double>(next() >> 11) * 0x1.0p-53;
}

namespace {

void check_psd(const SizeDistribution& psd) {
  if (psd.diameters.empty() || psd.diameters.size() != psd.number_fractions.size())
    throw InputError("size distribution: needs as many number fractions as diameters (and at least one)");
  double sum = 0.0;
  for (std::size_t k = 0; k < psd.diameters.size(); ++k) {
    require_positive(psd.diameters[k], "size distribution", "diameter");
    if (!(psd.number_fractions[k] >= 0.0) || !std::isfinite(psd.number_fractions[k]))
      throw InputError("size distribution: number fractions must be finite and >= 0");
    sum += psd.number_fractions[k];
  }
  if (!(sum > 0.0)) throw InputError("size distribution: number fractions sum to zero");
}

double sample_checked(const SizeDistribution& psd, double total, Random& rng) {
  const double u = rng.uniform() * total;
  double cumulative = 0.0;
  for (std::size_t k = 0; k < psd.diameters.size(); ++k) {
    cumulative += psd.number_fractions[k];
    if (u < cumulative) return psd.diameters[k];
  }
  // u within rounding of the total: the last class with a non-zero fraction.
  for (std::size_t k = psd.diameters.size(); k-- > 0;)
    if (psd.number_fractions[k] > 0.0) return psd.diameters[k];
  return psd.diameters.back();
}

double fraction_sum(const SizeDistribution& psd) {
  double s = 0.0;
  for (double f : psd.number_fractions)
    s += f;
  return s;
}

// Candidate pairs of the relaxation: a Verlet list from a cell list with the 13-cell forward half stencil
// (periodic cubic box, >= 3 cells per axis, so no cell is visited twice). Particles are permuted into
// cell order at each build (locality); the pair order is a pure function of the state.
struct PairList {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  std::vector<Vec3> position_at_build;
};

CellGrid packing_grid(const Box& box, double cutoff) {
  CellGrid g;
  for (int a = 0; a < 3; ++a) {
    g.fit_axis(a, box.lo[a], box.length(a), cutoff, true);
    if (g.cells(a) < 3)
      throw InputError("packing: the periodic box (" + std::to_string(box.length(a)) +
                       " m) is shorter than 3 cutoffs; use more particles");
  }
  return g;
}

// Pairs of the particles of one cell with those of its own cell after them and of the 13 cells at
// offsets after (0, 0, 0) in lexicographic order, each within reach.
template <class Test>
void forward_pairs(const CellGrid& g, const CellBins& bins, const CellGrid::Coordinates& c, Test&& test) {
  const std::size_t own = g.index(c);
  for (std::uint32_t i = bins.cell_start[own]; i < bins.cell_start[own + 1]; ++i)
    g.for_each_neighbour_cell(c, [&](std::size_t cell, const CellGrid::Coordinates& o) {
      if (o[0] < 0 || (o[0] == 0 && (o[1] < 0 || (o[1] == 0 && o[2] < 0)))) return; // the backward half
      const std::uint32_t first = cell == own ? i + 1 : bins.cell_start[cell];
      for (std::uint32_t j = first; j < bins.cell_start[cell + 1]; ++j)
        test(i, j);
    });
}

void build_pairs(Particles& p, const Box& box, double skin, PairList& out) {
  double r_max = 0.0;
  for (double r : p.radius)
    r_max = std::max(r_max, r);
  const CellGrid g = packing_grid(box, 2.0 * r_max + skin);
  g.wrap(p.position);
  const CellBins bins = g.bin(p.position);
  p.permute(bins.order);

  const Vec3 half = box.half_length(), full = box.full_length();
  out.pairs.clear();
  auto test = [&](std::uint32_t i, std::uint32_t j) {
    const Vec3 d = minimum_image(p.position[i] - p.position[j], half, full);
    const double reach = p.radius[i] + p.radius[j] + skin;
    if (dot(d, d) < reach * reach) out.pairs.emplace_back(i, j);
  };
  for (int cx = 0; cx < g.cells(0); ++cx)
    for (int cy = 0; cy < g.cells(1); ++cy)
      for (int cz = 0; cz < g.cells(2); ++cz)
        forward_pairs(g, bins, {cx, cy, cz}, test);
  out.position_at_build = p.position;
}

struct OverlapStats {
  std::size_t contacts = 0;
  double sum = 0.0, max = 0.0;
};

// Overlap statistics over the listed pairs at radii `shrink` R; with a displacement array also the
// push that separates each overlapping pair by `relax` of its overlap (shared by inverse mass).
OverlapStats sweep(const Particles& p, const PairList& list, const Box& box, double shrink, double relax,
                   std::vector<Vec3>* displacement) {
  const Vec3 half = box.half_length(), full = box.full_length();
  OverlapStats s;
  if (displacement) displacement->assign(p.size(), Vec3{});
  for (const auto& [i, j] : list.pairs) {
    const Vec3 d = minimum_image(p.position[i] - p.position[j], half, full);
    const double sum_r = shrink * (p.radius[i] + p.radius[j]);
    const double dist2 = dot(d, d);
    if (dist2 >= sum_r * sum_r) continue;
    const double dist = std::sqrt(dist2);
    const double overlap = sum_r - dist;
    ++s.contacts;
    s.sum += overlap;
    s.max = std::max(s.max, overlap);
    if (!displacement) continue;
    // Coincident centres (possible in the random start): a fixed direction derived from the indices.
    const std::uint32_t axis = (i + j) % 3;
    const Vec3 normal = dist > 1e-12 * sum_r
                            ? (1.0 / dist) * d
                            : Vec3{axis == 0 ? 1.0 : 0.0, axis == 1 ? 1.0 : 0.0, axis == 2 ? 1.0 : 0.0};
    const double mi = p.mass[i], mj = p.mass[j];
    const double push = relax * overlap;
    (*displacement)[i] += (push * mj / (mi + mj)) * normal;
    (*displacement)[j] -= (push * mi / (mi + mj)) * normal;
  }
  return s;
}

} // namespace

double sample_diameter(const SizeDistribution& psd, Random& rng) {
  check_psd(psd);
  return sample_checked(psd, fraction_sum(psd), rng);
}

namespace {

// The random start: radii drawn by number fraction, the periodic cube whose side gives the solid
// fraction, centres uniform in it (one random-number stream: all radii, then all centres).
struct RandomStart {
  Particles particles;
  Box box;
  double r_mean = 0.0, r_min = 0.0;
};

RandomStart random_start(std::size_t n, const SizeDistribution& psd, double solid_fraction,
                         std::uint64_t seed, double density) {
  Random rng(seed);
  const double total = fraction_sum(psd);
  std::vector<double> radius(n);
  double volume = 0.0, r_sum = 0.0, r_min = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    radius[i] = 0.5 * sample_checked(psd, total, rng);
    volume += (4.0 / 3.0) * std::numbers::pi * radius[i] * radius[i] * radius[i];
    r_sum += radius[i];
    r_min = std::min(r_min, radius[i]);
  }
  RandomStart start;
  start.r_mean = r_sum / static_cast<double>(n);
  start.r_min = r_min;
  const double length = std::cbrt(volume / solid_fraction);
  start.box.lo = {0, 0, 0};
  start.box.hi = {length, length, length};
  start.box.periodic = {true, true, true};
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 x;
    for (int a = 0; a < 3; ++a)
      x[a] = length * rng.uniform();
    start.particles.add(x, radius[i], density);
  }
  return start;
}

struct Relaxation {
  int sweeps = 0, builds = 0;
};

// The geometric relaxation of packing.hpp: Jacobi sweeps with heavy-ball momentum on the shrunk radii
// until the mean overlap is small (or max_sweeps). Leaves the particles' velocities zero.
Relaxation relax_overlaps(Particles& p, const Box& box, double r_mean, double r_min) {
  constexpr double shrink = 1.0 - 5e-4; // radii during the relaxation (see packing.hpp)
  constexpr double relax = 0.5;         // fraction of each overlap removed per sweep
  constexpr double tolerance = 1e-4;    // stop: mean overlap (shrunk radii) < tolerance * mean radius
  constexpr int max_sweeps = 2000;
  constexpr double momentum = 0.7; // heavy-ball factor on the previous move (see below)
  // Skin of one minimum radius: the relaxation moves spheres by up to ~R per sweep at the start.
  const double skin = r_min;
  const std::size_t n = p.size();
  PairList list;
  std::vector<Vec3> displacement;
  Relaxation r;
  for (; r.sweeps < max_sweeps; ++r.sweeps) {
    bool rebuild = list.position_at_build.size() != n;
    for (std::size_t i = 0; i < n && !rebuild; ++i) {
      const Vec3 d = p.position[i] - list.position_at_build[i];
      rebuild = dot(d, d) > 0.25 * skin * skin;
    }
    if (rebuild) {
      build_pairs(p, box, skin, list); // permutes p, the momentum in p.velocity included
      ++r.builds;
    }
    const OverlapStats s = sweep(p, list, box, shrink, relax, &displacement);
    if (s.contacts == 0 || s.sum / static_cast<double>(s.contacts) < tolerance * r_mean) break;
    // Heavy-ball step: the particle "velocity" holds the previous move (momentum). Larger factors than 0.7
    // overshoot and open the contacts; smaller ones need many more sweeps (the measured trade-off:
    // bench/RESULTS.md, "Packing").
    for (std::size_t i = 0; i < n; ++i) {
      p.velocity[i] = momentum * p.velocity[i] + displacement[i];
      p.position[i] += p.velocity[i];
    }
  }
  for (Vec3& v : p.velocity)
    v = {};
  return r;
}

} // namespace

Particles dense_random_packing(std::size_t n, const SizeDistribution& psd, double solid_fraction,
                               std::uint64_t seed, Box& box_out, double density, PackingReport* report) {
  const auto t0 = std::chrono::steady_clock::now();
  check_psd(psd);
  require_range(solid_fraction, 0.0, false, 0.64, false, "packing", "solid_fraction");
  require_positive(density, "packing", "density");
  if (n == 0) throw InputError("packing: needs at least one particle");
  RandomStart start = random_start(n, psd, solid_fraction, seed, density);
  Particles& p = start.particles;
  const Relaxation relaxation = relax_overlaps(p, start.box, start.r_mean, start.r_min);
  // Final order: spatially sorted, positions wrapped into the box.
  {
    NeighbourList fresh;
    std::vector<std::uint32_t> new_to_old;
    rebuild_neighbour_list(p, start.box, 0.0, fresh, new_to_old);
  }
  box_out = start.box;
  if (report) {
    *report = measure_packing(p, start.box);
    report->iterations = relaxation.sweeps;
    report->list_builds = relaxation.builds;
    report->seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return std::move(start.particles);
}

PackingReport measure_packing(Particles p, const Box& box) {
  PackingReport r;
  r.particles = p.size();
  if (p.size() == 0) return r;
  NeighbourList list;
  std::vector<std::uint32_t> new_to_old;
  rebuild_neighbour_list(p, box, 0.0, list, new_to_old);
  PairList pairs;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t e = list.row_start[i]; e < list.row_start[i + 1]; ++e)
      pairs.pairs.emplace_back(i, list.partner[e]);
  const OverlapStats s = sweep(p, pairs, box, 1.0, 0.0, nullptr);
  double volume = 0.0, r_sum = 0.0;
  for (double rad : p.radius) {
    volume += (4.0 / 3.0) * std::numbers::pi * rad * rad * rad;
    r_sum += rad;
  }
  double box_volume = 1.0;
  for (int a = 0; a < 3; ++a)
    box_volume *= box.length(a);
  r.box_length = box.length(0);
  r.solid_fraction = volume / box_volume;
  r.mean_radius = r_sum / static_cast<double>(p.size());
  r.contacts = s.contacts;
  r.coordination = 2.0 * static_cast<double>(s.contacts) / static_cast<double>(p.size());
  r.mean_overlap = s.contacts ? s.sum / static_cast<double>(s.contacts) : 0.0;
  r.max_overlap = s.max;
  return r;
}

} // namespace dosator
