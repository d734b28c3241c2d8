// A contact law = a normal sub-model composed with the Coulomb-spring tangential sub-model.
// Pure function of (pair kinematics, pair parameters, history, dt): the simulation, the single-contact
// runner, the verification suite and the benchmarks all call exactly this code. Templates, not virtual
// calls, so the inner loop inlines (the LIGGGHTS approach); names read as one word (MercuryDPM style).
#pragma once
#include "dosator/contact/hertz.hpp"
#include "dosator/contact/kinematics.hpp"
#include "dosator/contact/law_traits.hpp"
#include "dosator/contact/luding.hpp"
#include "dosator/contact/tangential.hpp"

#include <concepts>

namespace dosator {

template <class NormalModel>
struct ContactLaw {
  using Parameters = typename NormalModel::Parameters;

  // T = double: one contact (the public API); T = Lanes: W contacts of the SIMD pair loop, the same code.
  template <class T>
  DOSATOR_KERNEL static ContactForceOf<T> evaluate(const PairKinematicsOf<T>& k, const Parameters& p,
                                                   ContactHistoryOf<T>& h, double dt) {
    const Vec3Of<T>& n = k.normal;
    const T v_n = dot(k.relative_velocity, n);
    const Vec3Of<T> v_t = k.relative_velocity - v_n * n;
    TangentialInputOf<T> tangential{};
    const T fn = NormalModel::evaluate(k, v_n, p, h, tangential);
    Vec3Of<T> ft = coulomb_spring<T>(h, n, v_t, dt, tangential);
    // A pair apart (delta_n < 0) reaches a law only within a cohesion range (RangedPairParameters,
    // law_traits.hpp): the surfaces do not touch, so there is no tangential force and the spring starts
    // afresh at the next contact, as for a pair that leaves the list's reach.
    // Only a law with a range pays for the test (a pair table entry's range is the same for every lane).
    if constexpr (RangedPairParameters<Parameters>) {
      using lane::any, lane::is_set, lane::select, lane::to_flag;
      const MaskOf<T> apart = k.overlap < 0.0;
      if (p.cohesion_range > 0.0 && any(apart)) {
        ft = select(apart, Vec3Of<T>{}, ft);
        h.spring = select(apart, Vec3Of<T>{}, h.spring);
        h.sliding = to_flag(is_set(h.sliding) & !apart);
      }
    }
    return {fn * n + ft, ft, fn};
  }
};

// A normal sub-model the SIMD pair loop can run on lane type L: its evaluate is a template over the lane
// type (a law whose evaluate takes doubles only, such as a test law, runs on the scalar path).
template <class NormalModel, class L>
concept LaneNormalModel = requires(const PairKinematicsOf<L>& k, L v_n,
                                   const typename NormalModel::Parameters& p, ContactHistoryOf<L>& h,
                                   TangentialInputOf<L>& t) {
  { NormalModel::evaluate(k, v_n, p, h, t) } -> std::same_as<L>;
};

using HertzLaw = ContactLaw<HertzNormal>;
using LudingLaw = ContactLaw<LudingNormal>;

} // namespace dosator
