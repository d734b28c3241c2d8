#include "dosator/process/contact_case.hpp"

#include "dosator/io/config.hpp"
#include "dosator/io/law_config.hpp"
#include "dosator/error.hpp"

#include <cmath>

namespace dosator {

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
  validate(c.model, c, std::string(context) + " [" + std::string(to_string(c.model)) + "]");
}

ContactCase load_contact_case(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  ConfigReader r(file, overrides);
  ContactCase c;
  c.model = read_contact_model(r, c.model);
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
  read_law_tables(r, c.model, c, "");
  r.finish();
  validate(c, r.source());
  return c;
}

} // namespace dosator
