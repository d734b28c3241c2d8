#include "dosator/process/liggghts_deck.hpp"

#include "dosator/error.hpp"

#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <sstream>

namespace dosator {

std::string deck_number(double v) {
  char s[40];
  std::snprintf(s, sizeof s, "%.17g", v);
  return s;
}

namespace {

Vec3 ring_point(const TubeGeometry& g, double r, double z, int k, int sides) {
  const double phi = 2.0 * std::numbers::pi * static_cast<double>(k % sides) / static_cast<double>(sides);
  return {g.axis_x + r * std::cos(phi), g.axis_y + r * std::sin(phi), z};
}

// A facet with its normal from the winding (right-hand rule).
StlFacet facet(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = cross(b - a, c - a);
  return {(1.0 / norm(n)) * n, {a, b, c}};
}

} // namespace

double polygon_area_error(int sides) {
  const double x = 2.0 * std::numbers::pi / static_cast<double>(sides);
  return 1.0 - std::sin(x) / x;
}

int polygon_sides(double max_error) {
  if (!(max_error > 0.0)) throw InputError("polygon area error " + deck_number(max_error) + ": must be > 0");
  int n = 3;
  while (!(polygon_area_error(n) < max_error))
    ++n;
  return n;
}

// Ring points are computed by one function from (r, z, k), so the meshes that meet share vertices bitwise.
TubeMeshes tube_meshes(const TubeGeometry& g, double lower_edge, int sides) {
  if (sides < 3)
    throw InputError("tube mesh: sides = " + std::to_string(sides) + " is out of range: must be >= 3");
  const double ri = 0.5 * g.inner_diameter, ro = ri + g.wall_thickness;
  const double z0 = lower_edge, zc = lower_edge + g.chamber_length, zt = lower_edge + g.length;
  const auto A = [&](int k) { return ring_point(g, ri, z0, k, sides); };
  const auto B = [&](int k) { return ring_point(g, ri, zc, k, sides); };
  const auto C = [&](int k) { return ring_point(g, ro, z0, k, sides); };
  const auto D = [&](int k) { return ring_point(g, ro, zt, k, sides); };
  const Vec3 P{g.axis_x, g.axis_y, zc};
  TubeMeshes m;
  m.sides = sides;
  m.area_error = polygon_area_error(sides);
  m.inner_wall.name = "inner_wall";
  m.outer_wall.name = "outer_wall";
  m.rim.name = "rim";
  m.piston.name = "piston";
  for (int k = 0; k < sides; ++k) {
    m.inner_wall.facets.push_back(facet(A(k), B(k), B(k + 1))); // towards the axis
    m.inner_wall.facets.push_back(facet(A(k), B(k + 1), A(k + 1)));
    m.outer_wall.facets.push_back(facet(C(k), C(k + 1), D(k + 1))); // outwards
    m.outer_wall.facets.push_back(facet(C(k), D(k + 1), D(k)));
    m.rim.facets.push_back(facet(A(k), A(k + 1), C(k + 1))); // -z
    m.rim.facets.push_back(facet(A(k), C(k + 1), C(k)));
    m.piston.facets.push_back(facet(P, B(k + 1), B(k))); // -z
  }
  return m;
}

} // namespace dosator
