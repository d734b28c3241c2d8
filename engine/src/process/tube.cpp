#include "dosator/process/tube.hpp"

#include "dosator/error.hpp"
#include "dosator/contact/parameters.hpp"

#include <cmath>
#include <numbers>
#include <sstream>
#include <string>
#include <utility>

namespace dosator {

void validate(const TubeGeometry& g, std::string_view context) {
  require_positive(g.inner_diameter, context, "inner_diameter");
  require_positive(g.wall_thickness, context, "wall_thickness");
  require_positive(g.chamber_length, context, "chamber_length");
  if (!(g.length > g.chamber_length) || !std::isfinite(g.length)) {
    std::ostringstream msg;
    msg.precision(17);
    msg << context << (context.empty() ? "" : ": ") << "length = " << g.length
        << " is out of range: must be > chamber_length = " << g.chamber_length
        << " and finite (the tube, lower edge to top, holds the chamber and the piston)";
    throw InputError(msg.str());
  }
  for (const auto& [value, field] : {std::pair{g.axis_x, "axis_x"}, std::pair{g.axis_y, "axis_y"}})
    if (!std::isfinite(value)) {
      std::ostringstream msg;
      msg << context << (context.empty() ? "" : ": ") << field << " = " << value << " is out of range: must be finite";
      throw InputError(msg.str());
    }
}

DosatorTube::DosatorTube(const TubeGeometry& g, const MotionProfile& motion) : g_(g), motion_(motion) {
  validate(g_, "dosator tube");
  ri_ = 0.5 * g_.inner_diameter;
  ro_ = ri_ + g_.wall_thickness;
  name = "dosator";
  move_to(0.0);
}

void DosatorTube::move_to(double t) {
  zb_ = motion_.z(t);
  v_ = motion_.velocity(t);
}

bool DosatorTube::may_touch(const Vec3& centre, double radius) const {
  const double zeta = centre.z - zb_;
  if (!(zeta > -radius && zeta < g_.length + radius)) return false;
  const double dx = centre.x - g_.axis_x, dy = centre.y - g_.axis_y;
  const double reach = ro_ + radius;
  return dx * dx + dy * dy < reach * reach;
}

bool DosatorTube::contact(int slot, const Vec3& centre, double radius, WallContact& out) const {
  const double zeta = centre.z - zb_;
  // Everything lies in -R < zeta < length + R, r < r_o + R: most bed particles leave here without a sqrt.
  if (!(zeta > -radius && zeta < g_.length + radius)) return false;
  const double dx = centre.x - g_.axis_x, dy = centre.y - g_.axis_y;
  const double r2 = dx * dx + dy * dy;
  const double reach = ro_ + radius;
  if (!(r2 < reach * reach)) return false;
  const double r = std::sqrt(r2);
  // Radial unit vector; +x on the axis (any direction is right there; this one is deterministic).
  const Vec3 er = r > 0.0 ? Vec3{dx / r, dy / r, 0.0} : Vec3{1.0, 0.0, 0.0};
  double distance = 0.0;
  Vec3 normal;
  switch (slot) {
  case inner_wall:
    if (!(zeta > 0.0 && zeta < g_.chamber_length)) return false;
    distance = ri_ - r;
    normal = -er;
    break;
  case outer_wall:
    if (!(zeta > 0.0 && zeta < g_.length)) return false;
    distance = r - ro_;
    normal = er;
    break;
  case rim:
    if (!(r > ri_ && r < ro_)) return false;
    distance = -zeta;
    normal = {0.0, 0.0, -1.0};
    break;
  case piston:
    if (!(r < ri_)) return false;
    distance = g_.chamber_length - zeta;
    normal = {0.0, 0.0, -1.0};
    break;
  case inner_edge:
  case outer_edge: {
    if (!(zeta <= 0.0)) return false;
    double dr = 0.0;
    if (slot == inner_edge) {
      if (!(r <= ri_)) return false;
      dr = r - ri_;
    } else {
      if (!(r >= ro_)) return false;
      dr = r - ro_;
    }
    distance = std::sqrt(dr * dr + zeta * zeta);
    if (!(distance > 0.0 && distance < radius)) return false;
    const double inv = 1.0 / distance;
    normal = Vec3{(dr * inv) * er.x, (dr * inv) * er.y, zeta * inv};
    break;
  }
  default:
    return false;
  }
  if (!(distance > 0.0 && distance < radius)) return false;
  out.normal = normal;
  out.overlap = radius - distance;
  out.surface_velocity = {0.0, 0.0, v_};
  return true;
}

bool DosatorTube::in_chamber(const Vec3& centre) const {
  const double dx = centre.x - g_.axis_x, dy = centre.y - g_.axis_y;
  const double zeta = centre.z - zb_;
  return dx * dx + dy * dy < ri_ * ri_ && zeta > 0.0 && zeta < g_.chamber_length;
}

double DosatorTube::piston_area() const { return 0.25 * std::numbers::pi * g_.inner_diameter * g_.inner_diameter; }

double DosatorTube::chamber_volume() const { return piston_area() * g_.chamber_length; }

void DosatorTube::surface_mesh(int segments, std::vector<Vec3>& vertices,
                               std::vector<std::array<int, 3>>& triangles) const {
  if (segments < 3)
    throw InputError("dosator tube: surface mesh segments = " + std::to_string(segments) +
                     " is out of range: must be >= 3");
  const int s = segments;
  vertices.clear();
  triangles.clear();
  vertices.reserve(4 * static_cast<std::size_t>(s) + 1);
  triangles.reserve(7 * static_cast<std::size_t>(s));
  // Rings: A = (r_i, 0), B = (r_i, cl), C = (r_o, 0), D = (r_o, length); then the piston centre P.
  const double rr[4] = {ri_, ri_, ro_, ro_};
  const double zz[4] = {zb_, zb_ + g_.chamber_length, zb_, zb_ + g_.length};
  for (int ring = 0; ring < 4; ++ring)
    for (int k = 0; k < s; ++k) {
      const double phi = 2.0 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(s);
      vertices.push_back({g_.axis_x + rr[ring] * std::cos(phi), g_.axis_y + rr[ring] * std::sin(phi), zz[ring]});
    }
  vertices.push_back({g_.axis_x, g_.axis_y, zb_ + g_.chamber_length});
  const auto A = [s](int k) { return k % s; };
  const auto B = [s](int k) { return s + k % s; };
  const auto C = [s](int k) { return 2 * s + k % s; };
  const auto D = [s](int k) { return 3 * s + k % s; };
  const int P = 4 * s;
  for (int k = 0; k < s; ++k) {
    triangles.push_back({A(k), B(k), B(k + 1)}); // inner cylinder, normal towards the axis
    triangles.push_back({A(k), B(k + 1), A(k + 1)});
    triangles.push_back({C(k), C(k + 1), D(k + 1)}); // outer cylinder, normal outwards
    triangles.push_back({C(k), D(k + 1), D(k)});
    triangles.push_back({A(k), A(k + 1), C(k + 1)}); // rim annulus, normal -z
    triangles.push_back({A(k), C(k + 1), C(k)});
    triangles.push_back({P, B(k + 1), B(k)});        // piston disk, normal -z
  }
}

} // namespace dosator
