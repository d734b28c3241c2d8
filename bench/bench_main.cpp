// dosator_bench: Google Benchmark suite for the engine's hot paths on a dense random packing of the
// thesis PSD (dense_random_packing, phi = 0.58, fully periodic cube, seed 1). See RESULTS.md.
//
//   BM_Step<model>/N/threads     Simulation::step() with dt = 1e-9 s and gravity 0: the whole step
//                                (two half kicks, drift, needs_rebuild, force zeroing, pair loop); the
//                                bed barely moves, so no list rebuild happens in the timed steps
//                                (counter `rebuilds` says so).
//   BM_PairLoop<model>/N         the force evaluation alone, serial: Simulation::reevaluate_forces (the
//                                engine's compute_forces: force zeroing + the pair loop, no walls here),
//                                exactly the code a step runs, without the springs advancing.
//   BM_ContactLaw<model>/N       the contact law alone (Law::evaluate, the kernel the pair loop calls),
//                                serial, over the touching pairs of the same packing with their
//                                kinematics precomputed into an array: no neighbour list, no gathers
//                                of particle data, no force scatter. contacts/s here against
//                                BM_PairLoop's says how much of the pair loop is the law's arithmetic.
//   BM_PairGeometry/N/scatter    the pair loop without the law, serial: list traversal, gathers of
//                                particle data, minimum image, touching test and the kinematics of
//                                Simulation::pair_forces; scatter = 1 also adds a stand-in force
//                                (overlap x normal) to both particles as the loop does. With
//                                BM_ContactLaw it splits BM_PairLoop's time into law / geometry / scatter.
//   BM_Rebuild/N/threads/carry   rebuild_neighbour_list at the engine's default skin (r_min / 4);
//                                carry = 1 passes the previous list (zero histories carried over), 0 a
//                                fresh one, 2 the previous list with a history on every touching pair and
//                                a ListCarry lent: the path Simulation takes, the in-place carry timed.
//
// Counters (rates are per second of wall time): particle_steps/s, entries/s (list entries visited),
// contacts/s (touching pairs evaluated), entries/particle, contacts/particle (touching pairs / N; the
// coordination number is twice that), bytes/particle (capacities of the particle arrays, the
// neighbour list and, in BM_Step, the wall histories, sparse: only particles touching a wall hold one, after
// set-up / N; the rebuild's transient buffers are not counted).
#include "dosator/contact/laws.hpp"
#include "dosator/core/neighbour_list.hpp"
#include "dosator/core/simulation.hpp"
#include "dosator/process/packing.hpp"

#include <benchmark/benchmark.h>
#include <sys/resource.h>
#include <omp.h>

#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

namespace {

using namespace dosator;

struct Bed {
  Particles particles;
  Box box;
  PackingReport report;
};

// One packing per N for the whole process (generation takes ~0.3 s at 10^4, ~3 s at 10^5).
const Bed& bed(std::size_t n) {
  static std::map<std::size_t, std::unique_ptr<Bed>> cache;
  auto& slot = cache[n];
  if (!slot) {
    slot = std::make_unique<Bed>();
    slot->particles = dense_random_packing(n, thesis_size_distribution(), 0.58, 1, slot->box, 1539.0,
                                           &slot->report);
    const PackingReport& r = slot->report;
    std::fprintf(stderr,
                 "# packing N=%zu: L=%.4f mm phi=%.4f Z=%.3f mean overlap %.3g <R> max %.3g <R>, "
                 "%d sweeps, %.2f s\n",
                 n, r.box_length * 1e3, r.solid_fraction, r.coordination, r.mean_overlap / r.mean_radius,
                 r.max_overlap / r.mean_radius, r.iterations, r.seconds);
  }
  return *slot;
}

template <class T>
double capacity_bytes(const std::vector<T>& v) {
  return static_cast<double>(v.capacity() * sizeof(T));
}

double particle_bytes(const Particles& p) {
  return capacity_bytes(p.position) + capacity_bytes(p.velocity) + capacity_bytes(p.angular_velocity) +
         capacity_bytes(p.force) + capacity_bytes(p.torque) + capacity_bytes(p.radius) +
         capacity_bytes(p.mass) + capacity_bytes(p.inverse_mass) + capacity_bytes(p.inverse_inertia) +
         capacity_bytes(p.material) + capacity_bytes(p.id);
}

double list_bytes(const NeighbourList& l) {
  return capacity_bytes(l.row_start) + capacity_bytes(l.partner) + capacity_bytes(l.history) +
         capacity_bytes(l.slab_start) + capacity_bytes(l.position_at_build);
}

SimulationSettings bench_settings(ContactModelKind model, int threads) {
  SimulationSettings s;
  s.model = model;
  s.dt = 1e-9;
  s.gravity = {0, 0, 0};
  s.threads = threads;
  return s;
}

void set_threads(int threads) {
  // The OpenMP team size is process-global: set it for every benchmark, not only when > 0.
  omp_set_num_threads(threads);
}

template <class Model>
void BM_Step(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  const Bed& b = bed(n);
  set_threads(threads);
  Simulation sim(b.box, bench_settings(contact_model<Model>(), threads), {Material{}});
  sim.particles() = b.particles;
  sim.prepare();
  const long builds0 = sim.neighbour_list().builds;
  const double entries = static_cast<double>(sim.neighbour_list().pair_count());
  const double contacts = static_cast<double>(sim.contact_count());
  const double bytes = particle_bytes(sim.particles()) + list_bytes(sim.neighbour_list()) +
                       static_cast<double>(sim.wall_history_bytes());
  for (auto _ : state) {
    sim.step();
  }
  const double dn = static_cast<double>(n);
  state.counters["particle_steps/s"] = benchmark::Counter(dn, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["entries/s"] = benchmark::Counter(entries, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["contacts/s"] =
      benchmark::Counter(static_cast<double>(sim.contact_count()), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["entries/particle"] = entries / dn;
  state.counters["contacts/particle"] = contacts / dn;
  state.counters["bytes/particle"] = bytes / dn;
  state.counters["rebuilds"] = static_cast<double>(sim.neighbour_list().builds - builds0);
  // Peak resident memory of the whole process over N: meaningful when one benchmark runs per process
  // (bench/run.sh --benchmark_filter='BM_Step/luding/N:1000000/threads:1$'), otherwise an upper bound.
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  state.counters["peak_rss_bytes/particle"] = 1024.0 * static_cast<double>(usage.ru_maxrss) / dn;
}

// The force evaluation alone (the engine's own compute_forces: zeroing + the pair loop; no walls here),
// serial, through Simulation::reevaluate_forces, which does not advance the springs.
template <class Model>
void BM_PairLoop(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const Bed& b = bed(n);
  set_threads(1);
  Simulation sim(b.box, bench_settings(contact_model<Model>(), 1), {Material{}});
  sim.particles() = b.particles;
  sim.prepare(); // list built, forces at t = 0
  const std::size_t touching = sim.contact_count();
  for (auto _ : state) {
    sim.reevaluate_forces();
    benchmark::ClobberMemory();
  }
  const double dn = static_cast<double>(n);
  const double entries = static_cast<double>(sim.neighbour_list().pair_count());
  state.counters["particle_steps/s"] = benchmark::Counter(dn, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["entries/s"] = benchmark::Counter(entries, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["contacts/s"] =
      benchmark::Counter(static_cast<double>(touching), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["entries/particle"] = entries / dn;
  state.counters["contacts/particle"] = static_cast<double>(touching) / dn;
}

// The law over the touching pairs of the packing; their kinematics computed once with pair_kinematics,
// as Simulation::pair_forces does.
template <class Model>
void BM_ContactLaw(benchmark::State& state) {
  using Law = LawOf<Model>;
  const auto n = static_cast<std::size_t>(state.range(0));
  const Bed& b = bed(n);
  Particles p = b.particles;
  NeighbourList list;
  std::vector<std::uint32_t> new_to_old;
  rebuild_neighbour_list(p, b.box, default_skin(p.radius), list, new_to_old);
  const Vec3 half = b.box.half_length(), full = b.box.full_length();
  std::vector<PairKinematics> kin;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t e = list.row_start[i]; e < list.row_start[i + 1]; ++e) {
      const std::uint32_t j = list.partner[e];
      const Vec3 d = minimum_image(p.position[i] - p.position[j], half, full);
      const double sum_r = p.radius[i] + p.radius[j], dist = norm(d);
      if (dist >= sum_r) continue;
      // A spread of relative velocities (the packing is at rest): both slip states and load branches occur.
      const double u = 0.01 * static_cast<double>(kin.size() % 7) - 0.03;
      kin.push_back(pair_kinematics(d, dist, p.radius[i], p.radius[j], p.mass[i], p.mass[j], Vec3{u, -u, 0.5 * u},
                                    Vec3{}, Vec3{}, Vec3{}));
    }
  const Material material{};
  const auto& parameters = law_parameters<Model>(material);
  const typename Law::Parameters table = Model::mix(parameters, parameters, false, material.density);
  std::vector<ContactHistory> history(kin.size());
  Vec3 sink{};
  for (auto _ : state) {
    for (std::size_t c = 0; c < kin.size(); ++c)
      sink += Law::evaluate(kin[c], table, history[c], 1e-9).force;
    benchmark::DoNotOptimize(sink);
  }
  state.counters["contacts/s"] =
      benchmark::Counter(static_cast<double>(kin.size()), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["contacts/particle"] = static_cast<double>(kin.size()) / static_cast<double>(n);
}

void BM_PairGeometry(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const bool scatter = state.range(1) != 0;
  const Bed& b = bed(n);
  Particles p = b.particles;
  NeighbourList list;
  std::vector<std::uint32_t> new_to_old;
  rebuild_neighbour_list(p, b.box, default_skin(p.radius), list, new_to_old);
  const Vec3 half = b.box.half_length(), full = b.box.full_length();
  std::size_t touching = 0;
  for (auto _ : state) {
    Vec3 sink{};
    touching = 0;
    for (std::uint32_t i = 0; i < p.size(); ++i) {
      const Vec3 xi = p.position[i], vi = p.velocity[i], wi = p.angular_velocity[i];
      const double ri = p.radius[i], mi = p.mass[i];
      Vec3 fi{};
      for (std::uint32_t e = list.row_start[i]; e < list.row_start[i + 1]; ++e) {
        const std::uint32_t j = list.partner[e];
        const Vec3 d = minimum_image(xi - p.position[j], half, full);
        const double rj = p.radius[j];
        const double sum_r = ri + rj;
        const double dist2 = dot(d, d);
        if (dist2 >= sum_r * sum_r) continue;
        ++touching;
        const PairKinematics k = pair_kinematics(d, std::sqrt(dist2), ri, rj, mi, p.mass[j], vi, wi, p.velocity[j],
                                                 p.angular_velocity[j]);
        const Vec3 f = (k.overlap * k.effective_radius * k.effective_mass) * k.normal + k.relative_velocity;
        if (scatter) {
          fi += f;
          p.force[j] -= f;
        } else {
          sink += f;
        }
      }
      if (scatter) p.force[i] += fi;
    }
    benchmark::DoNotOptimize(sink);
    benchmark::ClobberMemory();
  }
  const double entries = static_cast<double>(list.pair_count());
  state.counters["entries/s"] = benchmark::Counter(entries, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["contacts/s"] =
      benchmark::Counter(static_cast<double>(touching), benchmark::Counter::kIsIterationInvariantRate);
}

void BM_Rebuild(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  const bool carry = state.range(2) != 0;
  const bool histories = state.range(2) == 2;
  const Bed& b = bed(n);
  set_threads(threads);
  Particles p = b.particles;
  const double skin = default_skin(p.radius);
  NeighbourList list;
  std::vector<std::uint32_t> new_to_old;
  rebuild_neighbour_list(p, b.box, skin, list, new_to_old);
  ListCarry lent;
  std::size_t touching = 0;
  if (histories) // the packing does not move, so the same pairs keep these through every rebuild
    for (std::size_t i = 0; i < n; ++i)
      for (std::uint32_t e = list.row_start[i]; e < list.row_start[i + 1]; ++e) {
        const std::uint32_t j = list.partner[e];
        const Vec3 d = minimum_image(p.position[i] - p.position[j], b.box.half_length(), b.box.full_length());
        if (dot(d, d) >= (p.radius[i] + p.radius[j]) * (p.radius[i] + p.radius[j])) continue;
        list.history[e] = PackedHistory{{1e-9, -2e-9, 0.0}, 1e-8};
        ++touching;
      }
  for (auto _ : state) {
    if (histories) {
      rebuild_neighbour_list(p, b.box, skin, list, new_to_old, 0.0, &lent);
    } else if (carry) {
      rebuild_neighbour_list(p, b.box, skin, list, new_to_old);
    } else {
      NeighbourList fresh;
      rebuild_neighbour_list(p, b.box, skin, fresh, new_to_old);
      benchmark::DoNotOptimize(fresh.partner.data());
    }
  }
  const double dn = static_cast<double>(n);
  const double entries = static_cast<double>(list.pair_count());
  state.counters["particles/s"] = benchmark::Counter(dn, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["entries/s"] = benchmark::Counter(entries, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["entries/particle"] = entries / dn;
  if (histories) state.counters["carried/particle"] = static_cast<double>(touching) / dn;
  state.counters["bytes/particle"] = (particle_bytes(p) + list_bytes(list)) / dn;
}

void step_args(benchmark::internal::Benchmark* b) {
  b->ArgNames({"N", "threads"});
  for (long n : {10000L, 100000L, 1000000L})
    for (long t : {1L, 2L}) b->Args({n, t});
  b->Unit(benchmark::kMillisecond)->UseRealTime();
}

// The serial benchmarks: one argument N, milliseconds, wall time.
void serial_args(benchmark::internal::Benchmark* b) { b->ArgName("N")->Unit(benchmark::kMillisecond)->UseRealTime(); }

} // namespace

// The per-law benchmarks, for every law of the registry (BM_Step/hertz, BM_Step/luding, ...), registered
// before the ones below so that the run order stays: all BM_Step, all BM_PairLoop, all BM_ContactLaw.
[[maybe_unused]] const bool law_benchmarks_registered = [] {
  auto name = [](std::string_view bench, std::string_view law) {
    return std::string(bench) + "/" + std::string(law);
  };
  ContactLaws::for_each([&]<class M>(LawTag<M>) {
    benchmark::RegisterBenchmark(name("BM_Step", M::name).c_str(), BM_Step<M>)->Apply(step_args);
  });
  ContactLaws::for_each([&]<class M>(LawTag<M>) {
    benchmark::RegisterBenchmark(name("BM_PairLoop", M::name).c_str(), BM_PairLoop<M>)
        ->Apply(serial_args)
        ->Arg(10000)
        ->Arg(100000);
  });
  ContactLaws::for_each([&]<class M>(LawTag<M>) {
    benchmark::RegisterBenchmark(name("BM_ContactLaw", M::name).c_str(), BM_ContactLaw<M>)
        ->Apply(serial_args)
        ->Arg(100000);
  });
  return true;
}();
BENCHMARK(BM_PairGeometry)
    ->ArgNames({"N", "scatter"})
    ->ArgsProduct({{100000}, {0, 1}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_Rebuild)
    ->ArgNames({"N", "threads", "carry"})
    ->ArgsProduct({{10000, 100000}, {1, 2}, {1, 2}})
    ->Args({10000, 1, 0})
    ->Args({100000, 1, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

BENCHMARK_MAIN();
