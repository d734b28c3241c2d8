#include "dosator/packing.hpp"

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

double Random::uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

} // namespace dosator
