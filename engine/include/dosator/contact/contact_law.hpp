// A contact law = a normal sub-model composed with the Coulomb-spring tangential sub-model.
// Pure function of (pair kinematics, pair parameters, history, dt): the simulation, the single-contact
// runner, the verification suite and the benchmarks all call exactly this code. Templates, not virtual
// calls, so the inner loop inlines (the LIGGGHTS approach); names read as one word (MercuryDPM style).
#pragma once
#include "dosator/contact/hertz.hpp"
#include "dosator/contact/kinematics.hpp"
#include "dosator/contact/luding.hpp"
#include "dosator/contact/tangential.hpp"

namespace dosator {

template <class NormalModel>
struct ContactLaw {
  using Parameters = typename NormalModel::Parameters;

  static ContactForce evaluate(const PairKinematics& k, const Parameters& p, ContactHistory& h, double dt) {
    const Vec3& n = k.normal;
    const double v_n = dot(k.relative_velocity, n);
    const Vec3 v_t = k.relative_velocity - v_n * n;
    TangentialInput tangential{};
    const double fn = NormalModel::evaluate(k, v_n, p, h, tangential);
    const Vec3 ft = coulomb_spring(h, n, v_t, dt, tangential);
    return {fn * n + ft, ft, fn};
  }
};

using HertzLaw = ContactLaw<HertzNormal>;
using LudingLaw = ContactLaw<LudingNormal>;

} // namespace dosator
