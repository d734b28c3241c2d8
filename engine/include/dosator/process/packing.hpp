// Particle size distributions and random packings (benchmarks, tests, bed insertion).
#pragma once
#include "dosator/core/box.hpp"
#include "dosator/core/particles.hpp"

#include <cstdint>
#include <vector>

namespace dosator {

// Discrete size distribution: class diameters [m] and their number fractions (normalised on use).
struct SizeDistribution {
  std::vector<double> diameters;
  std::vector<double> number_fractions;
};

// Thesis Fig. 11 / NOTES.md: five classes 100-220 um (mean 160 um), number fractions 10/20/40/20/10 %.
SizeDistribution thesis_size_distribution();

// Deterministic random numbers that do not depend on the standard library's distributions.
class Random {
public:
  explicit Random(std::uint64_t seed);
  double uniform(); // [0, 1)
  std::uint64_t next();

private:
  std::uint64_t state_;
};

// One diameter drawn by number fraction (inverse CDF on one uniform(); classes in the order given).
// Throws InputError on an empty distribution, mismatched lengths, a negative fraction or a zero sum.
double sample_diameter(const SizeDistribution& psd, Random& rng);

// What dense_random_packing did and what it produced. "Contact" = a pair with positive overlap.
struct PackingReport {
  std::size_t particles = 0;
  double box_length = 0.0;        // side of the cubic periodic box [m]
  double solid_fraction = 0.0;    // particle volume / box volume
  double mean_radius = 0.0;       // [m]
  int iterations = 0;             // relaxation sweeps
  int list_builds = 0;            // neighbour-list builds during the relaxation
  std::size_t contacts = 0;       // touching pairs
  double coordination = 0.0;      // mean contacts per particle, 2 contacts / N
  double mean_overlap = 0.0;      // mean overlap over touching pairs [m]
  double max_overlap = 0.0;       // [m]
  double seconds = 0.0;           // wall time of the generation
};

// Dense random packing of n spheres in a fully periodic cubic box.
//  - Radii are drawn from `psd` by number fraction (sample_diameter); the box side L is chosen so that
//    the spheres' volume is `solid_fraction` of L^3 (0.58 is a loose random packing; the thesis bed is
//    about 0.55). The box is written to `box_out` (lo = 0, hi = L, periodic on all three axes).
//  - Centres are uniform in the box, then the overlaps are relaxed geometrically: every sweep moves both
//    spheres of each overlapping pair apart along their normal by 0.5 of the overlap, shared in inverse
//    proportion to their masses (Jacobi sweep), plus 0.7 of the previous move (heavy-ball momentum: far
//    fewer sweeps than plain Jacobi at nearly the same coordination). Candidate pairs come from
//    a private Verlet list (cell list, 13-cell half stencil, skin = smallest radius, rebuilt when a
//    sphere has moved half the skin).
//  - The radii are shrunk by (1 - 5e-4) during the relaxation and restored afterwards, so that the
//    pairs the relaxation leaves touching end with an overlap of about 1e-3 of the mean radius: the
//    contact network of a settled cohesive bed (Luding f0/k1 = 1e-7 m = 1.25e-3 R at the mean size).
//  - Stop criterion: the mean overlap of the touching pairs at the shrunk radii is below 1e-4 of the
//    mean radius (or 2000 sweeps). At the true radii the thesis PSD at 0.58 then gives mean overlap
//    1.13e-3 <R>, max ~1e-2 <R>, coordination 4.3 (sweeps and times: bench/RESULTS.md, "Packing").
// Deterministic for a given (n, psd, solid_fraction, seed) on every platform and thread count
// (serial sweeps; Random is splitmix64). Velocities are zero. The particle order is the engine's
// spatial (cell) order. Throws InputError if the box is shorter than 3 cutoffs (n too small).
Particles dense_random_packing(std::size_t n, const SizeDistribution& psd, double solid_fraction,
                               std::uint64_t seed, Box& box_out, double density = 1539.0,
                               PackingReport* report = nullptr);

// Contacts (pairs with positive overlap), solid fraction and overlaps of a set of particles (uses the
// engine's neighbour list with zero skin on a copy). iterations, list_builds and seconds stay 0.
PackingReport measure_packing(Particles particles, const Box& box);

} // namespace dosator
