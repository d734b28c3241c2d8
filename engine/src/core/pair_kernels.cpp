#include "dosator/core/pair_kernels.hpp"

#include "dosator/contact/laws.hpp"
#include "dosator/error.hpp"
#include "environment_choice.hpp"

#include <cstdlib>
#include <string_view>

namespace dosator {

// The per-instruction-set units (compiled with their own -m flags, engine/CMakeLists.txt); each returns
// pair_detail::lane_evaluators<its lane type>() and its compactor, if it has one.
#ifdef DOSATOR_PAIR_SSE2
PairUnit pair_evaluators_sse2();
#endif
#ifdef DOSATOR_PAIR_AVX2
PairUnit pair_evaluators_avx2();
#endif
#ifdef DOSATOR_PAIR_AVX512
PairUnit pair_evaluators_avx512();
#endif

namespace {

bool cpu_runs(PairPath path) {
  switch (path) {
  case PairPath::scalar:
    return true;
#ifdef DOSATOR_PAIR_SSE2
  case PairPath::sse2:
    return __builtin_cpu_supports("sse2");
#endif
#ifdef DOSATOR_PAIR_AVX2
  case PairPath::avx2:
    return __builtin_cpu_supports("avx2");
#endif
#ifdef DOSATOR_PAIR_AVX512
  case PairPath::avx512:
    return __builtin_cpu_supports("avx512f");
#endif
  default:
    return false; // not built for this target
  }
}

PairUnit unit(PairPath path) {
  switch (path) {
#ifdef DOSATOR_PAIR_SSE2
  case PairPath::sse2:
    return pair_evaluators_sse2();
#endif
#ifdef DOSATOR_PAIR_AVX2
  case PairPath::avx2:
    return pair_evaluators_avx2();
#endif
#ifdef DOSATOR_PAIR_AVX512
  case PairPath::avx512:
    return pair_evaluators_avx512();
#endif
  default:
    return {}; // the fused scalar loop
  }
}

int lanes_of(PairPath path) {
  switch (path) {
  case PairPath::sse2:
    return 2;
  case PairPath::avx2:
    return 4;
  case PairPath::avx512:
    return 8;
  default:
    return 1;
  }
}

} // namespace

std::vector<PairPath> available_pair_paths() {
  std::vector<PairPath> paths;
  for (PairPath p : {PairPath::scalar, PairPath::sse2, PairPath::avx2, PairPath::avx512})
    if (cpu_runs(p)) paths.push_back(p);
  return paths;
}

PairKernels pair_kernels(PairPath path) {
  const std::vector<PairPath> paths = available_pair_paths();
  PairPath chosen = PairPath::scalar;
  for (PairPath p : paths)
    if (path == PairPath::best || static_cast<int>(p) <= static_cast<int>(path)) chosen = p;
  PairKernels k;
  k.path = chosen;
  k.lanes = lanes_of(chosen);
  const PairUnit u = unit(chosen);
  k.evaluate = u.evaluate;
  k.compact = u.compact;
  return k;
}

std::string PairKernels::description() const {
  switch (path) {
  case PairPath::sse2:
    return "SSE2, 2 lanes";
  case PairPath::avx2:
    return "AVX2, 4 lanes";
  case PairPath::avx512:
    return "AVX-512, 8 lanes";
  default:
    return "scalar";
  }
}

PairPath pair_path_from_environment() {
  return environment_choice("DOSATOR_SIMD", PairPath::best,
                            {{"on", PairPath::best},
                             {"off", PairPath::scalar},
                             {"auto", PairPath::best},
                             {"scalar", PairPath::scalar},
                             {"sse2", PairPath::sse2},
                             {"avx2", PairPath::avx2},
                             {"avx512", PairPath::avx512}});
}

bool prefetches_later(PrefetchLater mode, std::size_t bytes) {
  return mode == PrefetchLater::on || (mode == PrefetchLater::automatic && bytes > prefetch_later_bytes);
}

PrefetchLater prefetch_later_from_environment() {
  return environment_choice(
      "DOSATOR_PREFETCH_LATER", PrefetchLater::automatic,
      {{"on", PrefetchLater::on}, {"off", PrefetchLater::off}, {"auto", PrefetchLater::automatic}});
}

PairContacts PairScratch::reserve(std::size_t n) {
  const std::size_t room = n + pair_padding;
  for (auto* v : {&first, &second, &entry, &pair, &separated, &row_of_entry, &kept_before})
    if (v->size() < room) v->resize(room);
  for (auto* v : {&dx, &dy, &dz, &ri, &rj, &fx, &fy, &fz, &tix, &tiy, &tiz, &tjx, &tjy, &tjz})
    if (v->size() < room) v->resize(room);
  PairContacts c;
  c.first = first.data();
  c.second = second.data();
  c.entry = entry.data();
  c.pair = pair.data();
  c.dx = dx.data();
  c.dy = dy.data();
  c.dz = dz.data();
  c.ri = ri.data();
  c.rj = rj.data();
  c.fx = fx.data();
  c.fy = fy.data();
  c.fz = fz.data();
  c.tix = tix.data();
  c.tiy = tiy.data();
  c.tiz = tiz.data();
  c.tjx = tjx.data();
  c.tjy = tjy.data();
  c.tjz = tjz.data();
  return c;
}

CompactArrays PairScratch::compact_arrays() {
  return {first.data(),     second.data(),       entry.data(),       pair.data(), row_end.data(),
          separated.data(), row_of_entry.data(), kept_before.data(), dx.data(),   dy.data(),
          dz.data(),        ri.data(),           rj.data()};
}

} // namespace dosator
