// The traits every contact law declares once, in its own header (see HertzModel in hertz.hpp):
//
//   struct XModel {
//     static constexpr std::string_view name = "x";   // the `model = "x"` of configuration files
//     using Parameters = XParameters;                 // a material's user parameters (SI)
//     using Normal = XNormal;                         // normal sub-model; the law is ContactLaw<Normal>
//     using PairParameters = XNormal::Parameters;     // constants of one material pair
//     struct Slot { XParameters x; };                 // where a material keeps them: material.x
//     static constexpr auto slot = &Slot::x;
//     static constexpr auto numbers = std::to_array<NumberParameter<XParameters>>({...});
//     static constexpr std::array<ChoiceParameter<XParameters>, 0> choices{};
//     static PairParameters mix(const Parameters& a, const Parameters& b, bool partner_is_wall, double
//     density); static CollisionTimes collision_times(const Parameters& p, const LightestPair& pair);
//   };
//
// The list of laws (laws.hpp) generates from these the model-name parse, the material storage, the
// reading (io/law_config.hpp), the validation, the pair tables and the dispatch of the force loop, and
// the time-step report. This header holds the vocabulary: parameter tables with units and ranges.
#pragma once
#include "dosator/contact/parameters.hpp"

#include <concepts>
#include <cstddef>
#include <limits>
#include <span>
#include <string_view>

namespace dosator {

// One side of an allowed range: a number, or the current value of another parameter of the same table
// (`parameter`, e.g. k2max >= k1). +-infinity, exclusive, means no bound on that side.
struct Bound {
  double value = 0.0;
  bool inclusive = true;
  std::string_view parameter{};
};

// The allowed range of a parameter; values must also be finite. `note` says why, in messages.
struct Range {
  Bound lo, hi;
  std::string_view note{};

  static constexpr double inf = std::numeric_limits<double>::infinity();
  static constexpr Range positive() { return {{0.0, false}, {inf, false}}; }    // (0, inf)
  static constexpr Range non_negative() { return {{0.0, true}, {inf, false}}; } // [0, inf)
  static constexpr Range open(double lo, double hi) { return {{lo, false}, {hi, false}}; }
  static constexpr Range open_closed(double lo, double hi) { return {{lo, false}, {hi, true}}; }
  static constexpr Range closed(double lo, double hi) { return {{lo, true}, {hi, true}}; }
  // [lo, parameter], e.g. mu_d in [0, mu_s].
  static constexpr Range closed(double lo, std::string_view parameter) {
    return {{lo, true}, {0.0, true, parameter}};
  }
  static constexpr Range at_most(double hi, std::string_view note) {
    return {{-inf, false}, {hi, true}, note};
  }
  static constexpr Range at_least(std::string_view parameter, std::string_view note) {
    return {{0.0, true, parameter}, {inf, false}, note};
  }
};

// A numeric user parameter: its key inside the law's table, its SI unit, where it is stored, its range.
template <class P>
struct NumberParameter {
  std::string_view name;
  std::string_view unit;
  double P::*member;
  Range range;
};

// A user parameter that names one of a few variants (e.g. luding.slip_variant); `names` is indexed by
// the value that get / set exchange with the parameter struct.
template <class P>
struct ChoiceParameter {
  std::string_view name;
  std::span<const std::string_view> names;
  std::size_t (*get)(const P&);
  void (*set)(P&, std::size_t);
};

// The pair a time step must resolve: two of the lightest particles of one material (lighter than a
// particle on a wall), approaching at the characteristic speed (<= 0 when unknown).
struct LightestPair {
  double radius = 0;           // r_min [m]
  double density = 0;          // [kg/m^3]
  double effective_radius = 0; // R_eff = r_min / 2 [m] (Eq. 7)
  double effective_mass = 0;   // m_eff = m_min / 2 [kg] (Eq. 8)
  double speed = 0;            // [m/s]
};

// A law's time-step limits; 0 = this limit does not apply.
struct CollisionTimes {
  double collision = 0; // [s] dt <= collision / 10
  double rayleigh = 0;  // [s] dt <= 0.2 rayleigh
};

// Throws InputError "context: name = value is out of range: must be <range>" unless value lies in
// `range`, whose parameter bounds (if any) have the values lo / hi.
void require_in_range(double value, const Range& range, double lo, double hi, std::string_view context,
                      std::string_view name);

template <class P, std::size_t N>
constexpr const NumberParameter<P>* find_number(const std::array<NumberParameter<P>, N>& table,
                                                std::string_view name) {
  for (const NumberParameter<P>& n : table)
    if (n.name == name) return &n;
  return nullptr;
}

// A range may only refer to a parameter listed before it (validation runs in table order, so that
// parameter is known to be valid when it bounds another).
template <class P, std::size_t N>
constexpr bool ranges_refer_to_earlier_parameters(const std::array<NumberParameter<P>, N>& table) {
  for (std::size_t k = 0; k < N; ++k)
    for (const Bound& b : {table[k].range.lo, table[k].range.hi}) {
      if (b.parameter.empty()) continue;
      bool earlier = false;
      for (std::size_t j = 0; j < k; ++j)
        earlier = earlier || table[j].name == b.parameter;
      if (!earlier) return false;
    }
  return true;
}

// Validates every numeric parameter of Model's table in table order; `context` as for require_positive.
template <class Model>
void validate_parameters(const typename Model::Parameters& p, std::string_view context) {
  for (const auto& n : Model::numbers) {
    auto bound = [&](const Bound& b) {
      return b.parameter.empty() ? b.value : p.*(find_number(Model::numbers, b.parameter)->member);
    };
    require_in_range(p.*n.member, n.range, bound(n.range.lo), bound(n.range.hi), context, n.name);
  }
}

// Pair constants of a law that can act on pairs apart: they declare the separation [m] up to which an entry
// still acts (delta_n >= -cohesion_range; 0 = in contact only), as the Hertz option does (hertz.hpp). The one
// place that names the member: the kernel's branch for pairs apart (contact_law.hpp), the pair loop's reach,
// the neighbour list and the wall contacts all go through this concept or interaction_range.
template <class PairParameters>
concept RangedPairParameters = requires(const PairParameters& p) {
  { p.cohesion_range } -> std::convertible_to<double>;
};

// The separation [m] up to which a pair table entry still acts; 0 for a law without a range.
template <class PairParameters>
double interaction_range(const PairParameters& p) {
  if constexpr (RangedPairParameters<PairParameters>)
    return p.cohesion_range;
  else
    return 0.0;
}

// What the list of laws requires of a law's traits.
template <class M>
concept ContactLawModel = requires(const typename M::Parameters& p, const typename M::Slot& slot,
                                   const LightestPair& pair) {
  { M::name } -> std::convertible_to<std::string_view>;
  { slot.*M::slot } -> std::convertible_to<const typename M::Parameters&>;
  { M::mix(p, p, false, 1.0) } -> std::same_as<typename M::PairParameters>;
  { M::collision_times(p, pair) } -> std::same_as<CollisionTimes>;
  requires std::same_as<typename M::PairParameters, typename M::Normal::Parameters>;
  requires std::equality_comparable<typename M::PairParameters>;
  requires ranges_refer_to_earlier_parameters(M::numbers);
};

} // namespace dosator
