// The pieces of a LIGGGHTS deck of a dosing run (dosator export-liggghts-run, docs/liggghts.md): the tube
// as four STL meshes, the materials as `fix property/global` tables, the motion of Eq. 26-30 as LIGGGHTS
// variable formulas. Atom types: 1 the particles, 2 the floor, 3 the tube.
#pragma once
#include "dosator/contact/laws.hpp"
#include "dosator/core/simulation.hpp"
#include "dosator/io/stl_file.hpp"
#include "dosator/process/motion.hpp"
#include "dosator/process/tube.hpp"

#include <string>
#include <vector>

namespace dosator {

inline constexpr int liggghts_particle_type = 1, liggghts_floor_type = 2, liggghts_tube_type = 3;

// ---- the tube as meshes -----------------------------------------------------------------------------------

// Relative cross-section area error of a regular polygon of `sides` inscribed in its circle:
// 1 - sin(2 pi/N) / (2 pi/N) (area N/2 r^2 sin(2 pi/N) against pi r^2).
// A real as deck text: %.17g, which LIGGGHTS reads back as the same double.
std::string deck_number(double v);

double polygon_area_error(int sides);
// The fewest sides (>= 3) whose area error is below max_error (> 0).
int polygon_sides(double max_error);

// The four surfaces of DosatorTube (tube.hpp) with the lower edge at `lower_edge`, each polygon of `sides`
// facets around the axis with its vertices on the true circles (shared bitwise between the meshes that meet):
// inner_wall (r_i, 0 < zeta < cl), outer_wall (r_o, 0 < zeta < length), rim (zeta = 0, r_i..r_o), piston
// (zeta = cl, r < r_i). Normals point into the space the particles occupy (towards the axis, outwards, -z,
// -z), the vertices wind counter-clockwise seen from there.
struct TubeMeshes {
  int sides = 0;
  double area_error = 0;
  StlSolid inner_wall, outer_wall, rim, piston;
};
TubeMeshes tube_meshes(const TubeGeometry& g, double lower_edge, int sides);

// ---- materials --------------------------------------------------------------------------------------------

enum class HertzCohesion { refuse, sjkr, none };

// One `fix ID all property/global NAME STYLE [N] values...`: STYLE peratomtype (values per type) or
// peratomtypepair (N = 3, values row by row).
struct LiggghtsProperty {
  std::string name, style;
  std::vector<double> values;
  double pair(int i, int j) const; // peratomtypepair entry, types 1..3
};

struct LiggghtsMaterials {
  std::vector<LiggghtsProperty> properties;
  std::string model;              // "model luding tangential tan_luding" (pair_style gran / wall/gran)
  std::string options;            // appended after the model and after the wall definition
  std::vector<std::string> notes; // what LIGGGHTS does differently; printed and in the deck's header
};

struct MaterialSet {
  ContactModelKind model = ContactModelKind::luding;
  Material particles, floor, tube;
  std::string source; // the run file, for messages
};

// The tables of the run's law. Luding (NOTES items 3-4): LoadingStiffness = k1, UnloadingStiffness =
// k2max/k1, coefficientAdhesionStiffness = kc/k1, coefficientPlasticityDepth = phi_f, pullOffForce = f0,
// coefficientRestitution = e, coefficientFriction = mu_s, FluidViscosity = mu_d/mu_s, FrictionViscosity =
// f_gamma, coeffFrictionStiffness = f_k. Hertz (NOTES item 1): youngsModulus, poissonsRatio per type,
// coefficientRestitution, coefficientFriction per pair. Pair (1,1) is the particle table, (1,2) the floor's,
// (1,3) the tube's (our walls use their own table as is: mix_luding / mix_hertz with partner_is_wall).
// InputError (naming the source, key and value) for what LIGGGHTS cannot express: Luding slip_variant
// "hold"; Hertz bond_number > 0 unless `cohesion` is sjkr or none. sjkr: cohesionEnergyDensity per pair
// chosen so that a resting pair of mean_radius has the same equilibrium overlap and force as Eq. 15 (see the
// note it adds); `density` enters Eq. 15.
LiggghtsMaterials liggghts_materials(const MaterialSet& m, HertzCohesion cohesion, double mean_radius,
                                     double density);
// The `fix ... property/global` lines.
std::string property_lines(const LiggghtsMaterials& m);
// The property/global lines of a deck read back (for tests and checks); other lines are skipped.
std::vector<LiggghtsProperty> parse_property_lines(const std::string& deck);
const LiggghtsProperty& find_property(const std::vector<LiggghtsProperty>& p, const std::string& name);
// Our parameters of the pair (1, type) back from Luding tables.
LudingParameters luding_from_properties(const std::vector<LiggghtsProperty>& p, int type);
// Hertz: Y, nu of `type`, e and mu of the pair (1, type), no cohesion.
HertzParameters hertz_from_properties(const std::vector<LiggghtsProperty>& p, int type);

// ---- motion -----------------------------------------------------------------------------------------------

// LIGGGHTS equal-style formulas in `time` [s] (the tube's lower edge): velocity = MotionProfile::velocity
// (Eq. 26 or the constant-speed profile, 0 outside the cycle), position = MotionProfile::z (Eq. 27).
// Numbers at %.17g.
std::string liggghts_velocity_formula(const MotionProfile& m);
std::string liggghts_position_formula(const MotionProfile& m);

} // namespace dosator
