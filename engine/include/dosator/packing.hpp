// Particle size distributions and random packings (benchmarks, tests, bed insertion).
#pragma once
#include "dosator/box.hpp"
#include "dosator/particles.hpp"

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

} // namespace dosator
