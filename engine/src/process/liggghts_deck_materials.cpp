// Our material tables as LIGGGHTS `fix property/global` tables (liggghts_deck.hpp), and back.
#include "dosator/process/liggghts_deck.hpp"

#include "dosator/error.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <sstream>

namespace dosator {

namespace {

constexpr int types = 3;

// The table a pair of types uses: (1,1) the particles', (1,k) wall k's; the wall-wall pairs never touch
// and get the wall's table (any valid values do).
template <class T>
const T& pair_table(const std::array<const T*, 3>& per_type, int i, int j) {
  if (i == liggghts_particle_type) return *per_type[static_cast<std::size_t>(j - 1)];
  if (j == liggghts_particle_type) return *per_type[static_cast<std::size_t>(i - 1)];
  return *per_type[static_cast<std::size_t>(std::max(i, j) - 1)];
}

template <class T>
LiggghtsProperty pair_property(const std::string& name, const std::array<const T*, 3>& per_type,
                               const std::function<double(const T&)>& value) {
  LiggghtsProperty p{name, "peratomtypepair", {}};
  for (int i = 1; i <= types; ++i)
    for (int j = 1; j <= types; ++j)
      p.values.push_back(value(pair_table(per_type, i, j)));
  return p;
}

template <class T>
LiggghtsProperty type_property(const std::string& name, const std::array<const T*, 3>& per_type,
                               const std::function<double(const T&)>& value) {
  LiggghtsProperty p{name, "peratomtype", {}};
  for (const T* t : per_type)
    p.values.push_back(value(*t));
  return p;
}

const std::array<const char*, 3> table_prefix{"", "floor.", "tube."};

void refuse_hold_slip(const MaterialSet& m, const std::array<const LudingParameters*, 3>& t) {
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k]->slip_variant == SlipVariant::hold)
      throw InputError(
          m.source + ": " + table_prefix[k] +
          "luding.slip_variant = \"hold\" has no LIGGGHTS counterpart (tan_luding resets the spring "
          "to the dynamic level and lets it regrow: slip_variant = \"liggghts\")");
}

LiggghtsMaterials luding_materials(const MaterialSet& m) {
  const std::array<const LudingParameters*, 3> t{&m.particles.luding, &m.floor.luding, &m.tube.luding};
  refuse_hold_slip(m, t);
  using P = LudingParameters;
  LiggghtsMaterials out;
  out.properties = {
      pair_property<P>("LoadingStiffness", t, [](const P& p) { return p.k1; }),
      pair_property<P>("UnloadingStiffness", t, [](const P& p) { return p.k2max / p.k1; }),
      pair_property<P>("coefficientAdhesionStiffness", t, [](const P& p) { return p.kc / p.k1; }),
      pair_property<P>("coefficientPlasticityDepth", t, [](const P& p) { return p.phi_f; }),
      pair_property<P>("pullOffForce", t, [](const P& p) { return p.f0; }),
      pair_property<P>("coefficientRestitution", t, [](const P& p) { return p.restitution; }),
      pair_property<P>("coefficientFriction", t, [](const P& p) { return p.mu_s; }),
      // LIGGGHTS reads mu_d as a ratio to mu_s under this name (NOTES item 4); mu_s = 0 forces mu_d = 0.
      pair_property<P>("FluidViscosity", t, [](const P& p) { return p.mu_s > 0 ? p.mu_d / p.mu_s : 0.0; }),
      pair_property<P>("FrictionViscosity", t, [](const P& p) { return p.f_gamma; }),
      pair_property<P>("coeffFrictionStiffness", t, [](const P& p) { return p.f_k; }),
  };
  out.model = "model luding tangential tan_luding";
  // Our Luding law never clamps a tensile normal force; LIGGGHTS does by default when kc = f0 = 0
  // (bench/liggghts_contact/README.md): off, so both engines run the same law.
  out.options = "limitForce off";
  out.notes.push_back("Luding: limitForce off (LIGGGHTS' default clamps tensile forces when kc = f0 = 0; "
                      "dosator never clamps)");
  // Read from LIGGGHTS-PUBLIC's normal_model_luding.h and tangential_model_luding.h (3.8).
  out.notes.push_back(
      "Luding cohesive branch: LIGGGHTS resets delta_max := (k2 + kc)/(k2 - k1) delta with the old "
      "k2 (NOTES item 3); dosator takes the self-consistent root (luding.hpp)");
  out.notes.push_back(
      "tan_luding adds v_t dt to the spring, then projects it into the tangent plane without "
      "restoring its length; dosator turns it into the plane keeping its length (tangential.hpp)");
  return out;
}

// SJKR cohesionEnergyDensity k of one pair: F_sjkr = k A with A = 2 pi R_eff delta (small overlaps), matched
// to Eq. 15's F0 = Bo rho g 4/3 pi R_eff^3 at the overlap where the Hertz spring 4/3 Y_eff sqrt(R_eff)
// delta^1.5 (Eq. 11) balances F0: the same resting overlap and force for a pair of that R_eff.
double sjkr_energy_density(double bond, double youngs_eff, double r_eff, double density) {
  const double f0 =
      bond * density * bond_reference_gravity * (4.0 / 3.0) * std::numbers::pi * r_eff * r_eff * r_eff;
  if (!(f0 > 0)) return 0.0;
  const double delta = std::pow(3.0 * f0 / (4.0 * youngs_eff * std::sqrt(r_eff)), 2.0 / 3.0);
  return f0 / (2.0 * std::numbers::pi * r_eff * delta);
}

void hertz_cohesion(const MaterialSet& m, const std::array<const HertzParameters*, 3>& t,
                    HertzCohesion cohesion, double mean_radius, double density, LiggghtsMaterials& out) {
  std::size_t cohesive = t.size();
  for (std::size_t k = 0; k < t.size() && cohesive == t.size(); ++k)
    if (t[k]->bond_number > 0) cohesive = k;
  if (cohesive == t.size()) return;
  char text[32]; // the shortest text that reads back as the same double: as the user wrote it
  const std::to_chars_result written = std::to_chars(text, text + sizeof text, t[cohesive]->bond_number);
  const std::string key =
      m.source + ": " + table_prefix[cohesive] + "hertz.bond_number = " + std::string(text, written.ptr);
  if (cohesion == HertzCohesion::refuse)
    throw InputError(key +
                     ": the Hertz law's constant Bond-number cohesion (Eq. 15) has no LIGGGHTS counterpart; "
                     "--hertz-cohesion sjkr (SJKR matched at the resting overlap) or none (no cohesion) "
                     "picks an approximation");
  if (cohesion == HertzCohesion::none) {
    out.notes.push_back("Hertz cohesion dropped (--hertz-cohesion none): " + key + " is not in the deck");
    return;
  }
  // SJKR acts in contact only: a cohesion range (F0 while apart, hertz.hpp) would be dropped silently.
  for (std::size_t k = 0; k < t.size(); ++k)
    if (t[k]->cohesion_range > 0) {
      const std::to_chars_result r = std::to_chars(text, text + sizeof text, t[k]->cohesion_range);
      throw InputError(
          m.source + ": " + table_prefix[k] + "hertz.cohesion_range = " + std::string(text, r.ptr) +
          ": LIGGGHTS' SJKR cohesion acts in contact only, the cohesion range has no counterpart; "
          "--hertz-cohesion none (no cohesion) or a range of 0 exports");
    }
  LiggghtsProperty k{"cohesionEnergyDensity", "peratomtypepair", std::vector<double>(9, 0.0)};
  for (int wall = 1; wall <= types; ++wall) {
    const bool is_wall = wall != liggghts_particle_type;
    const HertzParameters& w = *t[static_cast<std::size_t>(wall - 1)];
    const HertzPairParameters pair = mix_hertz(m.particles.hertz, w, is_wall, density);
    const double bond = is_wall ? w.bond_number : m.particles.hertz.bond_number;
    const double value =
        sjkr_energy_density(bond, pair.youngs_eff, is_wall ? mean_radius : 0.5 * mean_radius, density);
    const auto index = static_cast<std::size_t>(wall - 1);
    k.values[index] = value;     // (1, wall)
    k.values[3 * index] = value; // (wall, 1)
  }
  out.properties.push_back(k);
  out.model += " cohesion sjkr";
  out.options +=
      " tangential_reduce on"; // the Coulomb limit sees the repulsive force only, as ours (hertz.hpp)
  out.notes.push_back(
      "Hertz cohesion (--hertz-cohesion sjkr): " + key +
      " is replaced by SJKR, F = -k 2 pi R_eff delta while touching, k per pair so that a resting "
      "pair of the bed's mean radius " +
      deck_number(mean_radius) +
      " m has Eq. 15's force at the same Hertz overlap; Eq. 15 is a constant force, SJKR grows "
      "with the overlap");
}

LiggghtsMaterials hertz_materials(const MaterialSet& m, HertzCohesion cohesion, double mean_radius,
                                  double density) {
  const std::array<const HertzParameters*, 3> t{&m.particles.hertz, &m.floor.hertz, &m.tube.hertz};
  using P = HertzParameters;
  LiggghtsMaterials out;
  out.properties = {
      type_property<P>("youngsModulus", t, [](const P& p) { return p.youngs_modulus; }),
      type_property<P>("poissonsRatio", t, [](const P& p) { return p.poisson_ratio; }),
      pair_property<P>("coefficientRestitution", t, [](const P& p) { return p.restitution; }),
      pair_property<P>("coefficientFriction", t, [](const P& p) { return p.friction; }),
  };
  out.model = "model hertz tangential history";
  out.options = "limitForce off"; // LIGGGHTS' default for Hertz, written out: dosator never clamps
  hertz_cohesion(m, t, cohesion, mean_radius, density, out);
  return out;
}

} // namespace

double LiggghtsProperty::pair(int i, int j) const {
  return values.at(static_cast<std::size_t>(types) * static_cast<std::size_t>(i - 1) +
                   static_cast<std::size_t>(j - 1));
}

LiggghtsMaterials liggghts_materials(const MaterialSet& m, HertzCohesion cohesion, double mean_radius,
                                     double density) {
  return m.model == ContactModelKind::luding ? luding_materials(m)
                                             : hertz_materials(m, cohesion, mean_radius, density);
}

std::string property_lines(const LiggghtsMaterials& m) {
  std::string s;
  int k = 0;
  for (const LiggghtsProperty& p : m.properties) {
    // Appended piece by piece (GCC 12 warns falsely, -Wrestrict, on "literal" + std::string temporaries).
    s.append("fix m").append(std::to_string(++k)).append(" all property/global ").append(p.name);
    s.append(" ").append(p.style);
    if (p.style == "peratomtypepair") s.append(" ").append(std::to_string(types));
    for (double v : p.values)
      s.append(" ").append(deck_number(v));
    s += "\n";
  }
  return s;
}

std::vector<LiggghtsProperty> parse_property_lines(const std::string& deck) {
  std::vector<LiggghtsProperty> out;
  std::istringstream in(deck);
  for (std::string line; std::getline(in, line);) {
    std::istringstream s(line);
    std::string fix, id, group, style;
    LiggghtsProperty p;
    if (!(s >> fix >> id >> group >> style >> p.name >> p.style) || fix != "fix" ||
        style != "property/global")
      continue;
    if (p.style == "peratomtypepair") {
      int n = 0;
      s >> n;
    }
    for (double v = 0; s >> v;)
      p.values.push_back(v);
    out.push_back(p);
  }
  return out;
}

const LiggghtsProperty& find_property(const std::vector<LiggghtsProperty>& p, const std::string& name) {
  for (const LiggghtsProperty& q : p)
    if (q.name == name) return q;
  throw std::out_of_range("no property/global " + name);
}

LudingParameters luding_from_properties(const std::vector<LiggghtsProperty>& p, int type) {
  const auto v = [&](const char* name) { return find_property(p, name).pair(liggghts_particle_type, type); };
  LudingParameters l;
  l.k1 = v("LoadingStiffness");
  l.k2max = v("UnloadingStiffness") * l.k1;
  l.kc = v("coefficientAdhesionStiffness") * l.k1;
  l.phi_f = v("coefficientPlasticityDepth");
  l.f0 = v("pullOffForce");
  l.restitution = v("coefficientRestitution");
  l.mu_s = v("coefficientFriction");
  l.mu_d = v("FluidViscosity") * l.mu_s;
  l.f_gamma = v("FrictionViscosity");
  l.f_k = v("coeffFrictionStiffness");
  return l;
}

HertzParameters hertz_from_properties(const std::vector<LiggghtsProperty>& p, int type) {
  HertzParameters h;
  h.youngs_modulus = find_property(p, "youngsModulus").values.at(static_cast<std::size_t>(type - 1));
  h.poisson_ratio = find_property(p, "poissonsRatio").values.at(static_cast<std::size_t>(type - 1));
  h.restitution = find_property(p, "coefficientRestitution").pair(liggghts_particle_type, type);
  h.friction = find_property(p, "coefficientFriction").pair(liggghts_particle_type, type);
  h.bond_number = 0;
  return h;
}

} // namespace dosator
