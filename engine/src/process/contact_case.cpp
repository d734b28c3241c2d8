#include "dosator/process/contact_case.hpp"

#include "dosator/io/config.hpp"
#include "dosator/error.hpp"

#include <cmath>

namespace dosator {

namespace {

HertzParameters read_hertz(ConfigReader& r) {
  HertzParameters p;
  p.youngs_modulus = r.number("hertz.youngs_modulus", p.youngs_modulus);
  p.poisson_ratio = r.number("hertz.poisson_ratio", p.poisson_ratio);
  p.restitution = r.number("hertz.restitution", p.restitution);
  p.friction = r.number("hertz.friction", p.friction);
  p.bond_number = r.number("hertz.bond_number", p.bond_number);
  return p;
}

LudingParameters read_luding(ConfigReader& r) {
  LudingParameters p;
  p.k1 = r.number("luding.k1", p.k1);
  p.k2max = r.number("luding.k2max", p.k2max);
  p.kc = r.number("luding.kc", p.kc);
  p.phi_f = r.number("luding.phi_f", p.phi_f);
  p.f0 = r.number("luding.f0", p.f0);
  p.restitution = r.number("luding.restitution", p.restitution);
  p.mu_s = r.number("luding.mu_s", p.mu_s);
  p.mu_d = r.number("luding.mu_d", p.mu_d);
  p.f_k = r.number("luding.f_k", p.f_k);
  p.f_gamma = r.number("luding.f_gamma", p.f_gamma);
  p.slip_variant = r.choice("luding.slip_variant", "liggghts", {"liggghts", "hold"}) == "hold"
                       ? SlipVariant::hold
                       : SlipVariant::liggghts;
  return p;
}

} // namespace

void validate(const ContactCase& c, std::string_view context) {
  require_positive(c.radius, context, "radius");
  if (c.partner == PartnerKind::particle) require_positive(c.partner_radius, context, "partner_radius");
  require_positive(c.density, context, "density");
  require_positive(c.dt, context, "dt");
  require_positive(c.duration, context, "duration");
  require_non_negative(c.gravity, context, "gravity");
  for (auto [v, name] : {std::pair{c.vz, "vz"}, {c.vx, "vx"}, {c.omega_y, "omega_y"}})
    if (!std::isfinite(v)) require_range(v, -1e300, true, 1e300, true, context, name);
  const double smallest = c.partner == PartnerKind::particle ? std::min(c.radius, c.partner_radius) : c.radius;
  require_range(c.gap, -smallest, false, 1e300, true, context, "gap");
  if (c.output_every < 1)
    throw InputError(std::string(context) + ": output_every = " + std::to_string(c.output_every) +
                     " is out of range: must be >= 1");
  if (c.duration / c.dt > 2e9)
    throw InputError(std::string(context) + ": duration / dt = " + std::to_string(c.duration / c.dt) +
                     " steps is out of range: must be <= 2e9");
  const std::string table = std::string(context) + " [" + std::string(to_string(c.model)) + "]";
  if (c.model == ContactModelKind::hertz) validate(c.hertz, table);
  else validate(c.luding, table);
}

ContactCase load_contact_case(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  ConfigReader r(file, overrides);
  ContactCase c;
  c.model = r.choice("model", "hertz", {"hertz", "luding"}) == "hertz" ? ContactModelKind::hertz
                                                                      : ContactModelKind::luding;
  c.partner = r.choice("partner", "wall", {"wall", "particle"}) == "wall" ? PartnerKind::wall
                                                                         : PartnerKind::particle;
  c.partner_fixed = r.boolean("partner_fixed", c.partner_fixed);
  c.radius = r.number("radius", c.radius);
  c.partner_radius = r.number("partner_radius", c.radius);
  c.density = r.number("density", c.density);
  c.vz = r.number("vz", c.vz);
  c.vx = r.number("vx", c.vx);
  c.omega_y = r.number("omega_y", c.omega_y);
  c.gap = r.number("gap", c.gap);
  c.gravity = r.number("gravity", c.gravity);
  c.dt = r.number("dt", c.dt);
  c.duration = r.number("duration", c.duration);
  c.output_every = r.integer("output_every", c.output_every);
  // Only the chosen model's table may appear: a [luding] table in a Hertz case is a mistake.
  if (c.model == ContactModelKind::hertz) c.hertz = read_hertz(r);
  else c.luding = read_luding(r);
  r.finish();
  validate(c, r.source());
  return c;
}

} // namespace dosator
