// The pair loop's evaluation step and its dispatch to an instruction set (ARCHITECTURE.md, "SIMD pair loop").
// Simulation::pair_forces runs each slab in three passes: (1) the touching entries of the slab's rows are
// compacted in list order (separated pairs lose their history); (2) an evaluator computes every compacted
// contact's force and torque parts and updates its history, W contacts at a time (contacts are independent
// here); (3) the forces are summed per particle in exactly the list order of the fused loop. The evaluators
// are the one ContactLaw template instantiated for T = double (scalar) and for the lane types of SSE2,
// AVX2 and AVX-512 (2, 4, 8 lanes): every path gives the same bits.
#pragma once
#include "dosator/contact/kinematics.hpp"
#include "dosator/contact/laws.hpp"
#include "dosator/core/vec3.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace dosator {

// A chunk of touching contacts in list order, structure of arrays, as an evaluator reads and writes them.
// Every array holds `count` contacts and then the last contact repeated up to the next multiple of
// pair_padding, so that an evaluator loads and stores whole vectors (the repeated lanes compute and
// write the same values as the contact they copy).
inline constexpr std::size_t pair_padding = 8; // the widest lane count
struct PairContacts {
  std::size_t count = 0;
  std::size_t touching = 0; // of them, touching (delta_n > 0): less than count within a cohesion range
  const std::uint32_t* first = nullptr;  // particle i (the row)
  const std::uint32_t* second = nullptr; // particle j (the partner)
  const std::uint32_t* entry = nullptr;  // list entry: index of the contact's history
  // pair table index material_i * M + material_j; nullptr: 0 for every contact (one material)
  const std::uint32_t* pair = nullptr;
  const double *dx = nullptr, *dy = nullptr, *dz = nullptr; // d = x_i - x_j, minimum image
  double *fx = nullptr, *fy = nullptr, *fz = nullptr;       // out: contact force on i
  // out: r_i (n x F_t) and r_j (n x F_t), subtracted from the torques of i and j
  double *tix = nullptr, *tiy = nullptr, *tiz = nullptr;
  double *tjx = nullptr, *tjy = nullptr, *tjz = nullptr;
};

// What the evaluators read of the particles.
struct PairParticles {
  const Vec3* velocity = nullptr;
  const Vec3* angular_velocity = nullptr;
  const double* radius = nullptr;
  const double* mass = nullptr;
};

// Evaluates every contact of `contacts` with the pair table `table` (a const Law::Parameters*).
using PairEvaluator = void (*)(const PairContacts& contacts, const PairParticles& particles,
                               ContactHistory* history, const void* table, double dt);

// The instruction sets of the evaluation step. `best` = the widest this CPU runs.
enum class PairPath { scalar, sse2, avx2, avx512, best };

struct PairKernels {
  PairPath path = PairPath::scalar;
  int lanes = 1;
  // Per law, in ContactLaws order; nullptr: the law runs the fused scalar loop (the scalar path, and a law
  // whose normal sub-model is not a lane template on a SIMD path).
  std::array<PairEvaluator, ContactLaws::size> evaluate{};
  std::string description() const; // e.g. "AVX-512, 8 lanes"
};

// The evaluators of `path`, or of the widest path this CPU and build support below it. A law whose normal
// sub-model is not a lane template (LaneNormalModel) gets none (the fused scalar loop) on every path.
PairKernels pair_kernels(PairPath path);
// The paths this CPU and build run, scalar first.
std::vector<PairPath> available_pair_paths();
// The path DOSATOR_SIMD asks for: unset, "on" or "auto" = best; "off" or "scalar"; "sse2", "avx2",
// "avx512". InputError naming the variable and its value otherwise.
PairPath pair_path_from_environment();

// Per-thread buffers of the three passes, reused from step to step; one cache line or more each, so that
// no two threads' buffers share a line.
struct alignas(64) PairScratch {
  std::vector<std::uint32_t> first, second, entry, pair, row_end, separated;
  std::vector<double> dx, dy, dz, fx, fy, fz, tix, tiy, tiz, tjx, tjy, tjz;
  // Room for n contacts and their padding; returns the view of the arrays (count 0).
  PairContacts reserve(std::size_t n);
};

} // namespace dosator
