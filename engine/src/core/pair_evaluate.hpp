// The evaluation step of the pair loop (pair_kernels.hpp) as one template over the lane type T: T = double
// in pair_kernels.cpp, T = Lanes<V, Tag> in the per-instruction-set units pair_sse2.cpp, pair_avx2.cpp and
// pair_avx512.cpp. Gathers the partners' data into lanes, runs the contact law (ContactLaw::evaluate<T>,
// the code the scalar API runs) and scatters forces and history back, lane by lane.
// Private to dosator_core. A unit compiled for one instruction set must instantiate nothing over double
// alone: such an inline function could be picked by the linker for the baseline code (see lanes.hpp).
#pragma once
#include "dosator/contact/contact_law.hpp"
#include "dosator/contact/lanes.hpp"
#include "dosator/core/pair_kernels.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <type_traits>

namespace dosator::pair_detail {

template <class T>
constexpr int width() {
  if constexpr (std::is_same_v<T, double>)
    return 1;
  else
    return T::width;
}

template <class T>
using Index = std::array<std::uint32_t, static_cast<std::size_t>(width<T>())>;

// base[index[w]] in lane w.
template <class T>
T gather(const double* base, const Index<T>& index) {
  if constexpr (std::is_same_v<T, double>) {
    return base[index[0]];
  } else {
    T t;
    for (int w = 0; w < width<T>(); ++w)
      t.v[w] = base[index[static_cast<std::size_t>(w)]];
    return t;
  }
}

template <class T>
Vec3Of<T> gather(const Vec3* base, const Index<T>& index) {
  if constexpr (std::is_same_v<T, double>) {
    return base[index[0]];
  } else {
    Vec3Of<T> t;
    for (int w = 0; w < width<T>(); ++w) {
      const Vec3& a = base[index[static_cast<std::size_t>(w)]];
      t.x.v[w] = a.x;
      t.y.v[w] = a.y;
      t.z.v[w] = a.z;
    }
    return t;
  }
}

template <class T>
ContactHistoryOf<T> gather_history(const ContactHistory* history, const Index<T>& entry) {
  if constexpr (std::is_same_v<T, double>) {
    return history[entry[0]];
  } else {
    ContactHistoryOf<T> h;
    for (int w = 0; w < width<T>(); ++w) {
      const ContactHistory& a = history[entry[static_cast<std::size_t>(w)]];
      h.spring.x.v[w] = a.spring.x;
      h.spring.y.v[w] = a.spring.y;
      h.spring.z.v[w] = a.spring.z;
      h.delta_max.v[w] = a.delta_max;
      h.sliding.bits[w] = a.sliding != 0 ? -1 : 0;
    }
    return h;
  }
}

template <class T>
double lane_value(const T& t, int w) {
  if constexpr (std::is_same_v<T, double>)
    return t;
  else
    return t[w];
}

inline bool flag_lane(std::uint8_t flag, int /*w*/) {
  return flag != 0;
}
template <class M>
bool flag_lane(const M& m, int w) {
  return m.lane(w);
}

// Lanes whose bit is set in `store` write their force parts and history; the others (padding, or lanes
// evaluated with another lane's pair constants) are discarded.
template <class T>
void scatter(const PairContacts& c, ContactHistory* history, const Index<T>& index, const Index<T>& entry,
             unsigned store, const ContactForceOf<T>& f, const Vec3Of<T>& ti, const Vec3Of<T>& tj,
             const ContactHistoryOf<T>& h) {
  for (int w = 0; w < width<T>(); ++w) {
    if (((store >> w) & 1u) == 0) continue;
    const std::size_t k = index[static_cast<std::size_t>(w)];
    c.fx[k] = lane_value(f.force.x, w);
    c.fy[k] = lane_value(f.force.y, w);
    c.fz[k] = lane_value(f.force.z, w);
    c.tix[k] = lane_value(ti.x, w);
    c.tiy[k] = lane_value(ti.y, w);
    c.tiz[k] = lane_value(ti.z, w);
    c.tjx[k] = lane_value(tj.x, w);
    c.tjy[k] = lane_value(tj.y, w);
    c.tjz[k] = lane_value(tj.z, w);
    ContactHistory& out = history[entry[static_cast<std::size_t>(w)]];
    out.spring = {lane_value(h.spring.x, w), lane_value(h.spring.y, w), lane_value(h.spring.z, w)};
    out.delta_max = lane_value(h.delta_max, w);
    out.sliding = flag_lane(h.sliding, w) ? 1 : 0;
  }
}

// The contacts index[0..W) (compacted positions) with one pair table entry: the fused loop's body.
template <class T, class Law>
void evaluate_lanes(const PairContacts& c, const PairParticles& p, ContactHistory* history,
                    const typename Law::Parameters& params, double dt, const Index<T>& index,
                    unsigned store) {
  using lane::sqrt;
  Index<T> i{}, j{}, entry{};
  for (std::size_t w = 0; w < index.size(); ++w) {
    i[w] = c.first[index[w]];
    j[w] = c.second[index[w]];
    entry[w] = c.entry[index[w]];
  }
  const Vec3Of<T> d{gather<T>(c.dx, index), gather<T>(c.dy, index), gather<T>(c.dz, index)};
  const T ri = gather<T>(p.radius, i), rj = gather<T>(p.radius, j);
  const PairKinematicsOf<T> k =
      pair_kinematics_of<T>(d, sqrt(gather<T>(c.dist2, index)), ri, rj, gather<T>(p.mass, i),
                            gather<T>(p.mass, j), gather<T>(p.velocity, i), gather<T>(p.angular_velocity, i),
                            gather<T>(p.velocity, j), gather<T>(p.angular_velocity, j));
  ContactHistoryOf<T> h = gather_history<T>(history, entry);
  const ContactForceOf<T> f = Law::template evaluate<T>(k, params, h, dt);
  const Vec3Of<T> lever = cross(k.normal, f.tangential); // torque_i = -r_i n x F_t, torque_j = -r_j n x F_t
  scatter<T>(c, history, index, entry, store, f, ri * lever, rj * lever, h);
}

// Every contact of `c`, W at a time. The last batch repeats its last contact in the unused lanes. A batch
// whose lanes need different pair table entries (several materials) runs once per lane, storing that lane.
template <class T, class Law>
void evaluate_contacts(const PairContacts& c, const PairParticles& p, ContactHistory* history,
                       const void* table_ptr, double dt) {
  const auto* table = static_cast<const typename Law::Parameters*>(table_ptr);
  constexpr int lanes = width<T>();
  for (std::size_t k0 = 0; k0 < c.count; k0 += lanes) {
    const std::size_t valid = c.count - k0 < lanes ? c.count - k0 : lanes;
    Index<T> index{};
    std::array<std::size_t, static_cast<std::size_t>(lanes)> pair{};
    bool uniform = true;
    for (std::size_t w = 0; w < index.size(); ++w) {
      index[w] = static_cast<std::uint32_t>(k0 + (w < valid ? w : valid - 1));
      pair[w] = p.material[c.first[index[w]]] * p.materials + p.material[c.second[index[w]]];
      uniform = uniform && pair[w] == pair[0];
    }
    if (uniform) {
      evaluate_lanes<T, Law>(c, p, history, table[pair[0]], dt, index, (1u << valid) - 1u);
    } else {
      for (std::size_t w = 0; w < valid; ++w)
        evaluate_lanes<T, Law>(c, p, history, table[pair[w]], dt, index, 1u << w);
    }
  }
}

// The evaluators of lane type T: one per law of ContactLaws, nullptr where the law's normal sub-model is not
// a lane template (pair_kernels() substitutes the scalar one).
template <class T>
std::array<PairEvaluator, ContactLaws::size> lane_evaluators() {
  std::array<PairEvaluator, ContactLaws::size> out{};
  ContactLaws::for_each([&]<class Model>(LawTag<Model>) {
    if constexpr (std::is_same_v<T, double> || LaneNormalModel<typename Model::Normal, T>)
      out[ContactLaws::index_of<Model>] = &evaluate_contacts<T, LawOf<Model>>;
  });
  return out;
}

} // namespace dosator::pair_detail
