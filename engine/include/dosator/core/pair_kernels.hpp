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
#include "dosator/core/packed_history.hpp"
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
  const double *ri = nullptr, *rj = nullptr;                // the radii of i and j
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
                               PackedHistory* history, const void* table, double dt);

// What pass (1) writes, as plain pointers into a PairScratch (the per-instruction-set units use no
// std::vector: nothing of theirs may be an inline function the baseline code could link, lanes.hpp).
struct CompactArrays {
  std::uint32_t *first, *second, *entry, *pair, *row_end, *separated, *row_of_entry, *kept_before;
  double *dx, *dy, *dz, *ri, *rj;
};

// Per-thread buffers of the three passes, reused from step to step; one cache line or more each, so that
// no two threads' buffers share a line.
struct alignas(64) PairScratch {
  std::vector<std::uint32_t> first, second, entry, pair, row_end, separated;
  std::vector<std::uint32_t> row_of_entry, kept_before; // a compactor's own (pair_avx512.cpp)
  std::vector<double> dx, dy, dz, ri, rj, fx, fy, fz, tix, tiy, tiz, tjx, tjy, tjz;
  // Room for n contacts and their padding; returns the view of the arrays (count 0).
  PairContacts reserve(std::size_t n);
  CompactArrays compact_arrays(); // the compaction's arrays (valid until the next reserve)
};

// The partners' data that passes (2) and (3) of a chunk read or write, which pass (1) prefetches (it reads
// none of it): a row's partners in the next cell column lie a column of particles ahead, beyond the caches
// once the particles' arrays outgrow the last level (bench/RESULTS.md, "The partners' data for all three
// passes").
struct PairPrefetch {
  const Vec3* velocity = nullptr;         // pass (2), the evaluation
  const Vec3* angular_velocity = nullptr; // pass (2)
  const double* mass = nullptr;           // pass (2): m_eff
  const Vec3* force = nullptr;            // pass (3), the accumulation: written
  const Vec3* torque = nullptr;           // pass (3): written
};

// What pass (1), the compaction, reads: the particles, the neighbour list (rows of partners) and the box.
struct PairCompactInput {
  const Vec3* position = nullptr;
  const double* radius = nullptr;
  const std::uint16_t* material = nullptr; // read only when materials > 1
  std::size_t materials = 1;
  const std::uint32_t* partner = nullptr;
  const std::uint32_t* row_start = nullptr;
  const PackedHistory* history = nullptr;  // prefetched, not read
  std::uint32_t last_entry = 0;            // the list's last entry (prefetches stay inside the list)
  Vec3 half, full;                         // minimum_image (box.hpp)
  double range = 0.0; // reach beyond touching (cohesion, law_traits.hpp); 0: touching pairs alone
  PairPrefetch later; // prefetched, not read: every array set, or all nullptr (not prefetched)
};

// Whether pass (1) prefetches the later passes' partner data too (PairPrefetch). They pay once the particles'
// arrays and the list outgrow the last-level cache and cost a little below it (bench/RESULTS.md, "The
// partners' data for all three passes": +37 % at 1e6 particles, -2 % at 42k), so automatic turns them on
// above prefetch_later_bytes (a fixed size: a virtual machine's reported cache sizes are not the core's).
enum class PrefetchLater { automatic, on, off };
inline constexpr std::size_t prefetch_later_bytes = std::size_t{64} << 20;
// The choice for pair data of `bytes` (the particles' arrays and the list's entries).
bool prefetches_later(PrefetchLater mode, std::size_t bytes);
// What DOSATOR_PREFETCH_LATER asks for: unset, "" or "auto" = automatic; "on"; "off". InputError naming the
// variable and its value otherwise.
PrefetchLater prefetch_later_from_environment();

// Pass (1) over rows begin .. end into a PairScratch's arrays: the kept entries in list order in first,
// second, entry, pair (materials > 1), dx, dy, dz, ri, rj; the running kept count after each row in row_end;
// the entries not kept, in list order, in separated. The arrays need room for the rows' entries plus
// pair_padding (a compactor may write whole vectors past what it keeps).
struct PairCompaction {
  std::uint32_t kept = 0;   // entries kept: touching, or within range of touching (range > 0)
  std::uint32_t apart = 0;  // entries not kept (their pairs separated: the caller drops their history)
  std::size_t touching = 0; // of the kept, those touching
};
using PairCompactor = PairCompaction (*)(const PairCompactInput& in, std::uint32_t begin, std::uint32_t end,
                                         const CompactArrays& out);

// The compaction one entry at a time (pair_compact.cpp): the reference every compactor gives the bits of,
// and the one used where a path has none of its own or the bed has several materials.
PairCompaction compact_rows_scalar(const PairCompactInput& in, std::uint32_t begin, std::uint32_t end,
                                   const CompactArrays& out);

// The instruction sets of the evaluation step. `best` = the widest this CPU runs.
enum class PairPath { scalar, sse2, avx2, avx512, best };

// What a per-instruction-set unit provides (its one entry point, pair_kernels.cpp).
struct PairUnit {
  std::array<PairEvaluator, ContactLaws::size> evaluate{};
  PairCompactor compact = nullptr;
};

struct PairKernels {
  PairPath path = PairPath::scalar;
  int lanes = 1;
  // Per law, in ContactLaws order; nullptr: the law runs the fused scalar loop (the scalar path, and a law
  // whose normal sub-model is not a lane template on a SIMD path).
  std::array<PairEvaluator, ContactLaws::size> evaluate{};
  // The path's own compaction where every pair uses one pair-table entry; nullptr: compact_rows_scalar.
  // (AVX-512 and AVX2: the entries in vectors across rows, the touching ones moved to the front by
  // vcompress or by a table permutation; SSE2's 2 lanes would gain little.)
  PairCompactor compact = nullptr;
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

} // namespace dosator
