// dosator_packing_report [N ...] [--fraction F] [--seed S]: generation statistics of dense_random_packing.
#include "dosator/core/neighbour_list.hpp"
#include "dosator/process/packing.hpp"

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  std::vector<std::size_t> sizes;
  double fraction = 0.58;
  std::uint64_t seed = 1;
  for (int a = 1; a < argc; ++a) {
    const std::string s = argv[a];
    if (s == "--fraction" && a + 1 < argc)
      fraction = std::atof(argv[++a]);
    else if (s == "--seed" && a + 1 < argc)
      seed = std::strtoull(argv[++a], nullptr, 10);
    else
      sizes.push_back(std::strtoull(argv[a], nullptr, 10));
  }
  if (sizes.empty()) sizes = {10000, 100000};
  std::printf("%8s %9s %7s %6s %6s %10s %8s %10s %10s %8s %8s %16s\n", "N", "L[mm]", "phi", "sweeps",
              "builds", "contacts", "Z", "<ov>/<R>", "max/<R>", "ent/N", "gen[s]", "hash");
  for (std::size_t n : sizes) {
    dosator::Box box;
    dosator::PackingReport r;
    dosator::Particles p = dosator::dense_random_packing(n, dosator::thesis_size_distribution(), fraction,
                                                         seed, box, 1539.0, &r);
    // FNV-1a of the position and radius bits (determinism check across runs, thread counts, builds).
    std::uint64_t hash = 1469598103934665603ULL;
    auto mix = [&](double v) {
      std::uint64_t bits;
      std::memcpy(&bits, &v, sizeof bits);
      for (int k = 0; k < 8; ++k)
        hash = (hash ^ ((bits >> (8 * k)) & 0xff)) * 1099511628211ULL;
    };
    for (std::size_t i = 0; i < p.size(); ++i) {
      for (int a = 0; a < 3; ++a)
        mix(p.position[i][a]);
      mix(p.radius[i]);
    }
    // List entries per particle at the engine's default skin.
    dosator::NeighbourList list;
    std::vector<std::uint32_t> perm;
    dosator::rebuild_neighbour_list(p, box, dosator::default_skin(p.radius), list, perm);
    std::printf("%8zu %9.4f %7.4f %6d %6d %10zu %8.3f %10.2e %10.2e %8.3f %8.2f %016llx\n", n,
                r.box_length * 1e3, r.solid_fraction, r.iterations, r.list_builds, r.contacts, r.coordination,
                r.mean_overlap / r.mean_radius, r.max_overlap / r.mean_radius,
                static_cast<double>(list.pair_count()) / static_cast<double>(n), r.seconds,
                static_cast<unsigned long long>(hash));
  }
}
