// The dosator nozzle: a vertical tube (hollow cylinder) with the piston inside, moving along its axis
// (thesis Section 2.4.1, Fig. 5). No piston stroke: the thesis dosed without compression, so the piston
// face stays at chamber_length above the lower edge.
//
// Geometry is a body of revolution about the vertical axis through (axis_x, axis_y). In the meridional
// half-plane (r, zeta), zeta = z - lower_edge, the solid is
//   the tube wall  [r_i, r_o] x [0, length],        r_i = d/2, r_o = r_i + t,
//   the piston     [0, r_i]   x [chamber_length, length].
// A sphere touches six primitives, one contact slot each:
//   inner_wall  r = r_i, 0 < zeta < cl, sphere at r < r_i, normal towards the axis
//   outer_wall  r = r_o, 0 < zeta < length, sphere at r > r_o, normal outwards
//   rim         zeta = 0, r_i < r < r_o, sphere below, normal -z
//   piston      zeta = cl, r < r_i, sphere below (inside the chamber), normal -z
//   inner_edge  the circle (r_i, 0), for centres with r <= r_i and zeta <= 0
//   outer_edge  the circle (r_o, 0), for centres with r >= r_o and zeta <= 0
// A face reports a contact only when the foot of the perpendicular lies strictly inside the face and the
// centre is on its open side at 0 < distance < R; an edge only when the centre lies in its Voronoi region
// (the closed quadrant beyond both adjacent faces). The face and edge regions therefore tile the outside
// of the convex corners without overlap or gap, and overlap and normal are continuous across their
// boundaries (but the tangential spring history, being per slot, restarts when a sphere crosses from a
// face into an edge region). A centre inside the solid (a sphere pushed through the wall) gives no
// contact at all rather than one on the wrong side. The concave corner (r_i, cl) needs no slot: the inner
// wall and the piston both act there. The tube's top end (zeta = length) has no contact: make `length`
// long enough to stay above the bed.
// On the axis (r = 0) the radial direction is taken as +x, deterministically.
// Overlap = R - distance; WallContact.normal is the unit vector from the surface point to the centre;
// surface_velocity = (0, 0, v_tube) for every slot.
//
// Wall thickness default, 0.3 mm: the thesis does not state it (NOTES.md item 6). Capsule-filler dosator
// nozzles of 1.9-3.4 mm bore are thin-walled steel tubes whose tip is about 0.3-0.5 mm thick; 0.3 mm is at
// the thin end (the rim pushes the fewest particles aside) yet about two mean particle diameters (160 um),
// so the rim is a face a particle can rest on rather than a knife edge. It is configurable; a 0.2 / 0.5 mm sensitivity run is the way to check its effect on
// the dosed mass.
#pragma once
#include "dosator/process/motion.hpp"
#include "dosator/core/vec3.hpp"
#include "dosator/core/walls.hpp"

#include <array>
#include <string_view>
#include <vector>

namespace dosator {

inline constexpr double default_wall_thickness = 0.3e-3; // [m], see above

struct TubeGeometry {
  double inner_diameter = 0.0;                    // d [m]
  double wall_thickness = default_wall_thickness; // t [m]
  double chamber_length = 0.0;                    // cl [m]: lower edge to piston face
  double length = 0.0;                            // total length above the lower edge [m], > cl
  double axis_x = 0.0, axis_y = 0.0;              // axis position [m]
};

// Throws InputError naming the field unless d > 0, t > 0, cl > 0, length > cl (all finite) and the axis
// is finite. `context` prefixes the message (e.g. "case.toml: [dosator]").
void validate(const TubeGeometry& g, std::string_view context);

class DosatorTube final : public Wall {
public:
  enum Slot : int { inner_wall = 0, outer_wall, rim, piston, inner_edge, outer_edge, slot_count };

  // Validates g (InputError) and places the tube at motion.z(0).
  DosatorTube(const TubeGeometry& g, const MotionProfile& motion);

  int max_contacts() const override { return slot_count; }
  // Bounding cylinder of the tube grown by the radius: most bed particles stop here.
  bool may_touch(const Vec3& centre, double radius) const override;
  bool contact(int slot, const Vec3& centre, double radius, WallContact& out) const override;
  // Lower edge at motion.z(t); surface velocity (0, 0, motion.velocity(t)).
  void move_to(double t) override;
  // The tube moves along z alone: the tube with its lower edge at z = 0, raised by lower_edge().
  std::optional<Vec3> translation() const override { return Vec3{0.0, 0.0, zb_}; }

  double lower_edge() const { return zb_; }
  double velocity() const { return v_; }
  // Centre strictly inside the chamber: r < d/2 and lower_edge < z < lower_edge + cl (thesis: only
  // particles with their centre inside the nozzle count towards the dosed mass).
  bool in_chamber(const Vec3& centre) const;
  double chamber_volume() const; // pi d^2/4 cl [m^3]
  double piston_area() const;    // pi d^2/4 [m^2]
  const TubeGeometry& geometry() const { return g_; }
  const MotionProfile& motion() const { return motion_; }
  double inner_radius() const { return ri_; }
  double outer_radius() const { return ro_; }

  // Triangulated surface at the current position, for ParaView: inner cylinder (0 < zeta < cl), outer
  // cylinder (0 < zeta < length), rim annulus (zeta = 0) and piston disk (zeta = cl), each with
  // `segments` (>= 3, else InputError) divisions around the axis. Triangles are wound counter-clockwise
  // seen from outside the solid (their normals point into the space the particles occupy). Vertices and
  // triangles are replaced, not appended.
  void surface_mesh(int segments, std::vector<Vec3>& vertices,
                    std::vector<std::array<int, 3>>& triangles) const;

private:
  TubeGeometry g_;
  MotionProfile motion_;
  double ri_, ro_;
  double zb_ = 0.0; // lower edge
  double v_ = 0.0;  // axial velocity
};

} // namespace dosator
