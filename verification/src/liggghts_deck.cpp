// A single-contact case as a LIGGGHTS deck (see liggghts_deck.hpp for the material mapping and its sources).
#include "dosator/verification/liggghts_deck.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

namespace dosator::verification {

namespace {
std::string num(double x) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}

bool free_partner(const ContactCase& c) {
  return c.partner == PartnerKind::particle && !c.partner_fixed;
}

std::vector<LiggghtsProperty> hertz_properties(const HertzParameters& h) {
  return {{"youngsModulus", "peratomtype", h.youngs_modulus},
          {"poissonsRatio", "peratomtype", h.poisson_ratio},
          {"coefficientRestitution", "peratomtypepair 1", h.restitution},
          {"coefficientFriction", "peratomtypepair 1", h.friction}};
}

// LIGGGHTS takes k2max and kc relative to k1 and mu_d relative to mu_s (normal_model_luding.h: k2Max =
// kn kn2k1, kc = kn2kc kn; tangential_model_luding.h: xmuD = xmuS coeffMu, kt = kn kT2kcMax, gammat =
// gamman coeffFricVisc).
std::vector<LiggghtsProperty> luding_properties(const LudingParameters& l) {
  const std::string pair = "peratomtypepair 1";
  return {{"LoadingStiffness", pair, l.k1},
          {"UnloadingStiffness", pair, l.k2max / l.k1},
          {"coefficientAdhesionStiffness", pair, l.kc / l.k1},
          {"coefficientPlasticityDepth", pair, l.phi_f},
          {"pullOffForce", pair, l.f0},
          {"coefficientRestitution", pair, l.restitution},
          {"coefficientFriction", pair, l.mu_s},
          {"FluidViscosity", pair, l.mu_d / l.mu_s},
          {"FrictionViscosity", pair, l.f_gamma},
          {"coeffFrictionStiffness", pair, l.f_k}};
}

std::string contact_model(const ContactCase& c) {
  return c.model == ContactModelKind::hertz ? "model hertz tangential history"
                                            : "model luding tangential tan_luding";
}
// Model settings go after the model on pair_style gran, after the wall definition on fix wall/gran.
std::string settings(const LiggghtsDeckOptions& o) {
  if (!o.limit_force) return "";
  return *o.limit_force ? " limitForce on" : " limitForce off";
}

// Half-width of a cubic box around the origin that holds both spheres over the whole run.
double box_half_width(const ContactCase& c) {
  const double reach = c.radius + (c.partner == PartnerKind::particle ? c.partner_radius : 0.0);
  const double travel = (std::fabs(c.vx) + std::fabs(c.vz) + std::fabs(c.omega_y) * c.radius) * c.duration +
                        0.5 * c.gravity * c.duration * c.duration;
  return 4.0 * reach + 2.0 * travel;
}

void write_setup(std::ostream& o, const ContactCase& c) {
  o << "units si\natom_style granular\natom_modify map array\nboundary f f f\nnewton off\n"
    << "communicate single vel yes\n"
    // LIGGGHTS refuses E > 1e9 Pa in SI units unless told (a guard, no physics): Chung & Ooi's materials
    << "hard_particles yes\n"
    << "neighbor " << num(0.5 * std::min(c.radius, c.partner_radius)) << " bin\nneigh_modify delay 0\n";
}

void write_bodies(std::ostream& o, const ContactCase& c, const LiggghtsDeckOptions& options) {
  const std::string model = contact_model(c), set = settings(options);
  o << "pair_style gran " << model << set << "\npair_coeff * *\n";
  if (c.partner == PartnerKind::wall)
    o << "fix floor all wall/gran " << model << " primitive type 1 zplane 0.0" << set << '\n';
  // A fixed partner is not integrated (it keeps its mass for m_eff, as ours does).
  o << (free_partner(c) ? "group free id 1 2\n" : "group free id 1\n");
  if (c.gravity > 0) o << "fix gravity free gravity " << num(c.gravity) << " vector 0.0 0.0 -1.0\n";
  o << "fix integrate free nve/sphere\n";
}
} // namespace

LiggghtsExpressibility liggghts_expressibility(const ContactCase& c) {
  if (c.model == ContactModelKind::hertz && c.hertz.bond_number > 0)
    return {false, "Hertz with our constant Bond-number cohesion F_0 = -Bo rho g 4/3 pi R_eff^3 (Eq. 15): "
                   "LIGGGHTS-PUBLIC has no counterpart (its cohesion models, e.g. SJKR, are other laws)"};
  if (c.model == ContactModelKind::luding && c.luding.slip_variant == SlipVariant::hold)
    return {false,
            "Luding slip_variant = hold (thesis outlook 3.1.4): LIGGGHTS' tan_luding always resets the "
            "spring to mu_d F_C / k_t and lets it regrow (our `liggghts` variant), the saw-tooth between "
            "mu_d and mu_s F_C in sustained sliding"};
  const double e = c.model == ContactModelKind::hertz ? c.hertz.restitution : c.luding.restitution;
  if (e <= 0.05)
    return {false, "restitution " + num(e) +
                       ": LIGGGHTS-PUBLIC requires 0.05 < coefficientRestitution <= 1 "
                       "(global_properties.cpp)"};
  if (c.model == ContactModelKind::luding && (c.luding.mu_s <= 0 || c.luding.mu_d <= 0))
    return {false, "Luding with mu_s = 0 or mu_d = 0: LIGGGHTS takes mu_d as FluidViscosity = mu_d/mu_s and "
                   "requires it > 0"};
  return {};
}

std::vector<LiggghtsProperty> liggghts_properties(const ContactCase& c) {
  const LiggghtsExpressibility e = liggghts_expressibility(c);
  if (!e.expressible) throw std::invalid_argument("not expressible in LIGGGHTS: " + e.reason);
  return c.model == ContactModelKind::hertz ? hertz_properties(c.hertz) : luding_properties(c.luding);
}

long liggghts_steps(const ContactCase& c) {
  return std::lround(c.duration / c.dt);
}

LiggghtsData liggghts_case_data(const ContactCase& c) {
  LiggghtsData d;
  d.title = "dosator verify --engine liggghts: one single-contact case";
  const double h = box_half_width(c);
  d.lo = {-h, -h, -h};
  d.hi = {h, h, h};
  const bool wall = c.partner == PartnerKind::wall;
  // Same initial centre as run_contact_case: gap + radius (+ partner radius) above the wall / origin.
  LiggghtsAtom mover;
  mover.id = 1;
  mover.diameter = 2 * c.radius;
  mover.density = c.density;
  mover.position = {0.0, 0.0, c.gap + c.radius + (wall ? 0.0 : c.partner_radius)};
  mover.velocity = {c.vx, 0.0, c.vz};
  mover.angular_velocity = {0.0, c.omega_y, 0.0};
  d.atoms.push_back(mover);
  if (!wall) {
    LiggghtsAtom partner;
    partner.id = 2;
    partner.diameter = 2 * c.partner_radius;
    partner.density = c.density;
    d.atoms.push_back(partner);
  }
  d.has_velocities = true;
  return d;
}

bool liggghts_safe_path(const std::filesystem::path& p) {
  const std::string s = p.string();
  return !s.empty() && s.find_first_of(" \t\n\r\"'$#&") == std::string::npos;
}

std::string liggghts_deck(const ContactCase& c, const LiggghtsDeckOptions& options) {
  for (const std::filesystem::path& p : {options.data, options.dump})
    if (!liggghts_safe_path(p))
      throw std::invalid_argument("LIGGGHTS deck: the path '" + p.string() +
                                  "' has a character LIGGGHTS' input parser would split or expand");
  std::ostringstream o;
  o << "# Written by dosator verify --engine liggghts: one single-contact case (docs/contact-runner.md "
       "set-up)\n";
  write_setup(o, c);
  o << "read_data " << options.data.string() << '\n';
  int n = 0;
  for (const LiggghtsProperty& p : liggghts_properties(c))
    o << "fix m" << ++n << " all property/global " << p.name << ' ' << p.kind << ' ' << num(p.value) << '\n';
  write_bodies(o, c, options);
  o << "timestep " << num(c.dt) << '\n'
    << "dump trace all custom 1 " << options.dump.string() << " id x z vx vz omegay fx fz mass\n"
    << "dump_modify trace sort id format \"%d";
  for (int k = 0; k < 8; ++k)
    o << " %.17g"; // x z vx vz omegay fx fz mass
  o << "\"\nthermo 1000000000\nrun " << liggghts_steps(c) << '\n';
  return o.str();
}

} // namespace dosator::verification
