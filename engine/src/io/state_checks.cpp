#include "dosator/io/state_checks.hpp"

#include "dosator/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace dosator {

namespace {

std::string number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

std::string vector_text(const Vec3& v) {
  std::string text = "(";
  text.append(number(v.x)).append(", ").append(number(v.y)).append(", ").append(number(v.z)).append(")");
  return text;
}

// Throws the InputError for particle i.
struct Refuse {
  const Particles& p;
  const std::string& file;
  [[noreturn]] void operator()(const char* field, std::size_t i, const std::string& value,
                               const std::string& why) const {
    const std::string id = i < p.id.size() ? std::to_string(p.id[i]) : std::string("?");
    throw InputError(file + ": /particles/" + field + "[" + std::to_string(i) + "] (id " + id +
                     ") = " + value + ": " + why);
  }
};

bool close_to(double value, double expected) {
  return std::abs(value - expected) <= particle_relative_tolerance * std::abs(expected);
}

bool finite(const Vec3& v) {
  return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

bool in_period(double x, double side) {
  return x >= -0.25 * side && x < 1.25 * side;
}

void check_position(const Refuse& refuse, const Particles& p, const ParticleLimits& l, std::size_t i) {
  const Vec3& x = p.position[i];
  const std::string value = vector_text(x);
  if (!finite(x)) refuse("position", i, value, "not finite");
  if (!in_period(x.x, l.box_x) || !in_period(x.y, l.box_y))
    refuse("position", i, value,
           "outside the periodic box " + number(l.box_x) + " x " + number(l.box_y) +
               " m (by more than a quarter side)");
  if (!(x.z > l.floor_z))
    refuse("position", i, value, "centre at or below the floor z = " + number(l.floor_z));
  if (l.top_z && !(x.z <= *l.top_z))
    refuse("position", i, value,
           "centre above the bed height " + number(*l.top_z) + " m the bed was trimmed at");
}

void check_motion(const Refuse& refuse, const Particles& p, std::size_t i) {
  if (!finite(p.velocity[i])) refuse("velocity", i, vector_text(p.velocity[i]), "not finite");
  if (!finite(p.angular_velocity[i]))
    refuse("angular_velocity", i, vector_text(p.angular_velocity[i]), "not finite");
  if (!finite(p.force[i])) refuse("force", i, vector_text(p.force[i]), "not finite");
  if (!finite(p.torque[i])) refuse("torque", i, vector_text(p.torque[i]), "not finite");
}

// Radius, mass and inverses of a solid sphere of the material's density (Particles::add).
void check_body(const Refuse& refuse, const Particles& p, const ParticleLimits& l, std::size_t i) {
  if (p.material[i] >= l.densities.size())
    refuse("material", i, std::to_string(p.material[i]),
           "undefined (materials 0 .. " + std::to_string(l.densities.size()) + " - 1)");
  const double r = p.radius[i], m = p.mass[i], density = l.densities[p.material[i]];
  if (!(r > 0) || !std::isfinite(r)) refuse("radius", i, number(r), "not positive and finite");
  if (!(m > 0) || !std::isfinite(m)) refuse("mass", i, number(m), "not positive and finite");
  const double expected = density * (4.0 / 3.0) * std::numbers::pi * r * r * r;
  if (!close_to(m, expected))
    refuse("mass", i, number(m),
           "not density x 4/3 pi radius^3 = " + number(expected) + " kg (density " + number(density) + ")");
  const double im = p.inverse_mass[i], ii = p.inverse_inertia[i];
  const bool fixed = im == 0.0; // a fixed particle: both inverses 0 (Particles::add)
  if (!fixed && !close_to(im, 1.0 / m)) refuse("inverse_mass", i, number(im), "not 0 (fixed) or 1 / mass");
  const double inverse_inertia = fixed ? 0.0 : 1.0 / (0.4 * m * r * r);
  if (fixed ? ii != 0.0 : !close_to(ii, inverse_inertia))
    refuse("inverse_inertia", i, number(ii),
           "not 1 / (2/5 mass radius^2) = " + number(inverse_inertia) + (fixed ? " (a fixed particle)" : ""));
}

void check_ids(const Refuse& refuse, const Particles& p) {
  std::vector<std::size_t> order(p.size());
  for (std::size_t i = 0; i < order.size(); ++i) {
    order[i] = i;
    if (p.id[i] >= p.next_id)
      refuse("id", i, std::to_string(p.id[i]), "not below next_id = " + std::to_string(p.next_id));
  }
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return p.id[a] < p.id[b]; });
  for (std::size_t k = 1; k < order.size(); ++k)
    if (p.id[order[k]] == p.id[order[k - 1]])
      refuse("id", std::max(order[k], order[k - 1]), std::to_string(p.id[order[k]]),
             "repeated (also particle " + std::to_string(std::min(order[k], order[k - 1])) + ")");
}

} // namespace

void check_particles(const Particles& p, const ParticleLimits& limits, const std::string& file) {
  const Refuse refuse{p, file};
  const std::size_t n = p.size();
  p.for_each_field([&](const char* name, const char*, const auto& values) {
    if (values.size() != n)
      throw InputError(file + ": /particles/" + name + " has " + std::to_string(values.size()) +
                       " entries, /particles/position has " + std::to_string(n));
  });
  for (std::size_t i = 0; i < n; ++i) {
    check_position(refuse, p, limits, i);
    check_body(refuse, p, limits, i);
    check_motion(refuse, p, i);
  }
  check_ids(refuse, p);
}

} // namespace dosator
