// The evaluation step of the pair loop (pair_kernels.hpp) as one template over the lane type
// T = Lanes<V, Tag>, instantiated in the per-instruction-set units pair_sse2.cpp, pair_avx2.cpp and
// pair_avx512.cpp. Loads W compacted contacts as whole vectors, brings the particles' data and the
// histories into lanes (gathers, or whole records transposed where the unit has them), runs the contact law
// (ContactLaw::evaluate<T>, the code the scalar API runs) and stores forces and histories back.
// Private to dosator_core. A unit compiled for one instruction set must instantiate nothing over double
// alone: such an inline function could be picked by the linker for the baseline code (see lanes.hpp).
//
// The unit's Tag provides, besides sqrt (lanes.hpp):
//   Index                              W uint32 in one GCC vector;
//   V gather(const double* b, Index i) lane w = b[i[w]];
//   void scatter(double* b, Index i, V v)  b[i[w]] = v[w] (lanes that repeat an index write equal values);
// and, optionally, the same moves for records of F consecutive doubles (faster where gathers are slow):
//   std::array<V, F> load_records<F>(const double* b, Index i)   out[f] lane w = b[i[w] + f];
//   void store_records<F>(double* b, Index i, const std::array<V, F>& v)   b[i[w] + f] = v[f] lane w.
// Either way the lanes get the same doubles, so the bits do not depend on which the unit has.
#pragma once
#include "dosator/contact/contact_law.hpp"
#include "dosator/contact/lanes.hpp"
#include "dosator/core/pair_kernels.hpp"

#include <array>
#include <bit>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <limits>
#include <type_traits>

namespace dosator::pair_detail {

// The history is gathered as the four doubles of a PackedHistory record (core/packed_history.hpp): the
// spring, and delta_max with the `sliding` flag in its sign bit.
static_assert(sizeof(Vec3) == 3 * sizeof(double));
static_assert(sizeof(PackedHistory) == 4 * sizeof(double));
static_assert(offsetof(PackedHistory, delta_max_sliding) == 3 * sizeof(double));
inline constexpr int history_stride = 4;

template <class T>
using IndexOf = typename T::Target::Index;

template <class T>
T load(const double* p) {
  typename T::Vector v;
  std::memcpy(&v, p, sizeof(v));
  return T(v);
}
template <class T>
void store(double* p, const T& t) {
  std::memcpy(p, &t.v, sizeof(t.v));
}
template <class T>
IndexOf<T> load_index(const std::uint32_t* p) {
  IndexOf<T> v;
  std::memcpy(&v, p, sizeof(v));
  return v;
}

template <class T, int Fields>
concept HasRecords = requires(const double* b, double* o, IndexOf<T> i,
                              std::array<typename T::Vector, Fields> v) {
  { T::Target::template load_records<Fields>(b, i) } -> std::same_as<std::array<typename T::Vector, Fields>>;
  T::Target::template store_records<Fields>(o, i, v);
};

// Records of Fields doubles at b + i[w], by the unit's record loads where it has them, else one gather per
// field.
template <class T, int Fields>
std::array<typename T::Vector, Fields> load_records(const double* b, const IndexOf<T>& i) {
  if constexpr (HasRecords<T, Fields>) {
    return T::Target::template load_records<Fields>(b, i);
  } else {
    std::array<typename T::Vector, Fields> out;
    for (int f = 0; f < Fields; ++f)
      out[f] = T::Target::gather(b + f, i);
    return out;
  }
}

template <class T, int Fields>
void store_records(double* b, const IndexOf<T>& i, const std::array<typename T::Vector, Fields>& v) {
  if constexpr (HasRecords<T, Fields>) {
    T::Target::template store_records<Fields>(b, i, v);
  } else {
    for (int f = 0; f < Fields; ++f)
      T::Target::scatter(b + f, i, v[f]);
  }
}

// The Vec3 array `base` at the particles index3 / 3 (index3 = 3 x particle index).
template <class T>
Vec3Of<T> gather3(const Vec3* base, const IndexOf<T>& index3) {
  const auto r = load_records<T, 3>(&base->x, index3);
  return {T(r[0]), T(r[1]), T(r[2])};
}

// unpack (packed_history.hpp) in lanes: delta_max = the record's fourth double without its sign bit,
// sliding = that sign bit.
template <class T>
ContactHistoryOf<T> gather_history(const PackedHistory* history, const IndexOf<T>& entry4) {
  const auto r = load_records<T, history_stride>(&history->spring.x, entry4);
  using Bits = typename T::Bits;
  const Bits sign = Bits{} + std::numeric_limits<std::int64_t>::min(); // the sign bit of each lane
  const Bits packed = std::bit_cast<Bits>(r[3]);
  ContactHistoryOf<T> h;
  h.spring = {T(r[0]), T(r[1]), T(r[2])};
  h.delta_max = T(std::bit_cast<typename T::Vector>(packed & ~sign));
  h.sliding.bits = (packed & sign) != Bits{};
  return h;
}

// pack in lanes: delta_max (>= 0, so its sign bit is clear) with the sign bit set where sliding.
template <class T>
void scatter_history(PackedHistory* history, const IndexOf<T>& entry4, const ContactHistoryOf<T>& h) {
  using Bits = typename T::Bits;
  const Bits sign = Bits{} + std::numeric_limits<std::int64_t>::min(); // the sign bit of each lane
  const Bits packed = std::bit_cast<Bits>(h.delta_max.v) | (h.sliding.bits & sign);
  store_records<T, history_stride>(
      &history->spring.x, entry4,
      {h.spring.x.v, h.spring.y.v, h.spring.z.v, std::bit_cast<typename T::Vector>(packed)});
}

// The contacts k0 .. k0 + W of `c`: the fused loop's body. Lanes with another pair table entry than lane 0
// (several materials) are evaluated again with theirs; the kinematics do not depend on it.
template <class T, class Law>
void evaluate_batch(const PairContacts& c, const PairParticles& p, PackedHistory* history,
                    const typename Law::Parameters* table, double dt, std::size_t k0) {
  using lane::sqrt;
  using Index = IndexOf<T>;
  const Index i1 = load_index<T>(c.first + k0), j1 = load_index<T>(c.second + k0);
  const Index i3 = i1 * 3u, j3 = j1 * 3u;
  const Index e4 = load_index<T>(c.entry + k0) * static_cast<std::uint32_t>(history_stride);
  const Vec3Of<T> d{load<T>(c.dx + k0), load<T>(c.dy + k0), load<T>(c.dz + k0)};
  const T ri(load<T>(c.ri + k0)), rj(load<T>(c.rj + k0)); // the compaction's (read there already)
  const PairKinematicsOf<T> k = pair_kinematics_of<T>(
      d, sqrt(dot(d, d)), ri, rj, T(T::Target::gather(p.mass, i1)), T(T::Target::gather(p.mass, j1)),
      gather3<T>(p.velocity, i3), gather3<T>(p.angular_velocity, i3), gather3<T>(p.velocity, j3),
      gather3<T>(p.angular_velocity, j3));
  const ContactHistoryOf<T> h0 = gather_history<T>(history, e4);
  // One law evaluation per distinct pair table entry of the batch (one in a one-material bed), written
  // with one call site so that the law inlines.
  const Index pair = c.pair == nullptr ? Index{} : load_index<T>(c.pair + k0);
  ContactForceOf<T> f;
  ContactHistoryOf<T> h;
  decltype(pair == pair[0]) done{}; // lanes whose pair table entry has been evaluated
  for (int w = 0; w < T::width; ++w) {
    if (done[w] != 0) continue;
    const auto same = pair == pair[w];
    const typename T::Mask m{__builtin_convertvector(same, typename T::Bits)};
    ContactHistoryOf<T> hw = h0;
    const ContactForceOf<T> fw = Law::template evaluate<T>(k, table[pair[w]], hw, dt);
    f = {select(m, fw.force, f.force), select(m, fw.tangential, f.tangential),
         select(m, fw.normal_force, f.normal_force)};
    h = {select(m, hw.spring, h.spring), select(m, hw.delta_max, h.delta_max),
         (m & hw.sliding) | ((!m) & h.sliding)};
    done |= same;
  }
  const Vec3Of<T> lever = cross(k.normal, f.tangential); // torque_i = -r_i n x F_t, torque_j = -r_j n x F_t
  const Vec3Of<T> ti = ri * lever, tj = rj * lever;
  store(c.fx + k0, f.force.x);
  store(c.fy + k0, f.force.y);
  store(c.fz + k0, f.force.z);
  store(c.tix + k0, ti.x);
  store(c.tiy + k0, ti.y);
  store(c.tiz + k0, ti.z);
  store(c.tjx + k0, tj.x);
  store(c.tjy + k0, tj.y);
  store(c.tjz + k0, tj.z);
  scatter_history<T>(history, e4, h);
}

// Every contact of `c`, W at a time (the padding fills the last batch).
template <class T, class Law>
void evaluate_contacts(const PairContacts& c, const PairParticles& p, PackedHistory* history,
                       const void* table, double dt) {
  static_assert(T::width <= static_cast<int>(pair_padding));
  const auto* t = static_cast<const typename Law::Parameters*>(table);
  for (std::size_t k0 = 0; k0 < c.count; k0 += T::width)
    evaluate_batch<T, Law>(c, p, history, t, dt, k0);
}

// The evaluators of lane type T: one per law of ContactLaws, nullptr where the law's normal sub-model is not
// a lane template (the fused scalar loop runs it).
template <class T>
std::array<PairEvaluator, ContactLaws::size> lane_evaluators() {
  std::array<PairEvaluator, ContactLaws::size> out{};
  ContactLaws::for_each([&]<class Model>(LawTag<Model>) {
    if constexpr (LaneNormalModel<typename Model::Normal, T>)
      out[ContactLaws::index_of<Model>] = &evaluate_contacts<T, LawOf<Model>>;
  });
  return out;
}

} // namespace dosator::pair_detail
