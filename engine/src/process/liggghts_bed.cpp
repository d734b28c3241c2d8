// A powder bed <-> a LIGGGHTS data file (atom_style granular): the conversion on top of the data-file
// reader and writer of io/liggghts_io.hpp, for running the same bed side by side in LIGGGHTS
// (bench/compare_liggghts.sh) and for importing beds made there. Layout: docs/file-formats.md.
#include "dosator/process/liggghts_bed.hpp"

#include "dosator/error.hpp"
#include "dosator/process/bed.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <unordered_map>

namespace dosator {

namespace {

// x wrapped into [0, length); values already inside are returned unchanged (bit for bit).
double wrap(double x, double length) {
  if (x >= 0.0 && x < length) return x;
  double w = x - length * std::floor(x / length);
  if (!(w < length) || w < 0.0) w = 0.0; // rounding at the upper end
  return w;
}

} // namespace

LiggghtsData bed_to_liggghts(const Simulation::State& bed, double box_x, double box_y, double density,
                             const std::string& title) {
  const Particles& p = bed.particles;
  if (p.size() == 0) throw InputError("bed: no particles");
  if (!(box_x > 0) || !(box_y > 0) || !(density > 0))
    throw InputError("bed: box sides and density must be positive");
  LiggghtsData d;
  d.title = title;
  d.atom_types = 1;
  d.has_velocities = true;
  double top = 0, d_max = 0;
  d.atoms.reserve(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.inverse_mass[i] == 0.0)
      throw InputError("bed: particle " + std::to_string(p.id[i]) +
                       " is fixed in space; a LIGGGHTS data file cannot say so");
    if (p.material[i] != 0)
      throw InputError("bed: particle " + std::to_string(p.id[i]) + " has material " +
                       std::to_string(p.material[i]) + "; a bed has one particle material (0)");
    LiggghtsAtom a;
    a.id = static_cast<std::int64_t>(p.id[i]) + 1;
    a.type = 1;
    a.diameter = 2.0 * p.radius[i];
    a.density = density;
    a.position = {wrap(p.position[i].x, box_x), wrap(p.position[i].y, box_y), p.position[i].z};
    a.velocity = p.velocity[i];
    a.angular_velocity = p.angular_velocity[i];
    top = std::max(top, p.position[i].z + p.radius[i]);
    d_max = std::max(d_max, a.diameter);
    d.atoms.push_back(a);
  }
  std::sort(d.atoms.begin(), d.atoms.end(),
            [](const LiggghtsAtom& a, const LiggghtsAtom& b) { return a.id < b.id; });
  d.lo = {0, 0, 0};
  d.hi = {box_x, box_y, top + 4.0 * d_max};
  return d;
}

LiggghtsData bed_to_liggghts(const BedFile& bed, const std::string& title) {
  return bed_to_liggghts(bed.state, bed.box_x, bed.box_y, bed.density, title);
}

namespace {

// One density: the bed format (and the Hertz cohesion, Eq. 15) has one particle density.
double import_density(const LiggghtsData& d, const ImportOptions& o) {
  const std::string& src = o.source;
  if (o.density) {
    const double density = *o.density;
    if (!(density > 0) || !std::isfinite(density))
      throw InputError(src + ": --density " + std::to_string(density) + " must be positive");
    return density;
  }
  // LIGGGHTS writes densities it computed from mass and volume, so one material's density can differ in
  // the last bits from atom to atom (1539 and 1539.0000000000002, 1 ulp apart): densities within 1e-12
  // relative of the first atom's are that density, and the bed gets the first atom's value.
  constexpr double same_density = 1e-12;
  const LiggghtsAtom& first = d.atoms.front();
  for (const LiggghtsAtom& a : d.atoms)
    if (std::abs(a.density - first.density) > same_density * std::max(a.density, first.density)) {
      char b[512];
      std::snprintf(
          b, sizeof b,
          "%s:%d: atom %lld has density %.17g, atom %lld (line %d) has %.17g: a dosator bed holds one "
          "particle density; give --density RHO to use one for every atom",
          src.c_str(), a.line, static_cast<long long>(a.id), a.density, static_cast<long long>(first.id),
          first.line, first.density);
      throw InputError(b);
    }
  return first.density;
}

struct AddedAtoms {
  std::size_t types_used = 0;
  double z_max = 0; // highest particle centre [m]
};

// The atoms as particles of `p` (positions wrapped into [0, lx) x [0, ly), ids = LIGGGHTS id - 1).
AddedAtoms add_atoms(const LiggghtsData& d, const std::string& src, double density, double lx, double ly,
                     Particles& p) {
  AddedAtoms added;
  std::vector<int> types;
  std::uint64_t next_id = 0;
  for (const LiggghtsAtom& a : d.atoms) {
    const Vec3 x{wrap(a.position.x - d.lo.x, lx), wrap(a.position.y - d.lo.y, ly), a.position.z};
    if (!(x.z > 0.0)) {
      char b[256];
      std::snprintf(b, sizeof b, "%s:%d: atom %lld has its centre at z = %.17g, at or below the floor z = 0",
                    src.c_str(), a.line, static_cast<long long>(a.id), x.z);
      throw InputError(b);
    }
    try {
      p.add(x, 0.5 * a.diameter, density, 0, a.velocity, a.angular_velocity);
    } catch (const InputError& e) {
      throw InputError(src + ":" + std::to_string(a.line) + ": atom " + std::to_string(a.id) + ": " +
                       e.what());
    }
    p.id.back() = static_cast<std::uint64_t>(a.id - 1);
    next_id = std::max(next_id, static_cast<std::uint64_t>(a.id));
    if (std::find(types.begin(), types.end(), a.type) == types.end()) types.push_back(a.type);
    added.z_max = std::max(added.z_max, x.z);
  }
  p.next_id = next_id;
  added.types_used = types.size();
  return added;
}

// The bed's attributes: box, density, height h (given or the highest centre), bulk density and solid
// fraction below h, and where it came from.
void describe_imported_bed(const ImportOptions& o, double h, BedFile& bed) {
  if (!(h > 0) || !std::isfinite(h)) throw InputError(o.source + ": --bed-height must be positive");
  const Particles& p = bed.state.particles;
  double mass = 0, volume = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    mass += p.mass[i];
    volume += sphere_volume_below(p.position[i].z, p.radius[i], h);
  }
  const double area = bed.box_x * bed.box_y;
  bed.bed_height = h;
  bed.bulk_density = mass / (area * h);
  bed.solid_fraction = volume / (area * h);
  const std::string abs = std::filesystem::absolute(o.source).string();
  bed.kind = "bed";
  bed.source = abs;
  bed.config = "# imported from the LIGGGHTS data file " + abs + " by dosator import-liggghts\n";
}

// What the user should know about the import.
std::vector<std::string> import_notes(const LiggghtsData& d, std::size_t types_used) {
  std::vector<std::string> notes;
  if (types_used > 1)
    notes.push_back(std::to_string(types_used) +
                    " atom types are used; a bed has one particle material, so every particle gets the run's "
                    "[luding] / [hertz] table");
  if (!d.has_velocities) notes.emplace_back("no Velocities section: every particle starts at rest");
  if (d.lo.z != 0.0) {
    char b[128];
    std::snprintf(b, sizeof b, "the data file's zlo is %g m; the floor of the bed is at z = 0", d.lo.z);
    notes.emplace_back(b);
  }
  return notes;
}

} // namespace

ImportedBed liggghts_to_bed(const LiggghtsData& d, const ImportOptions& o) {
  if (d.atoms.empty()) throw InputError(o.source + ": no atoms");
  const double density = import_density(d, o);
  const double lx = d.hi.x - d.lo.x, ly = d.hi.y - d.lo.y;
  Material m;
  m.density = density;
  Simulation sim = make_bed_simulation(ContactModelKind::luding, m, m, lx, ly, SimulationSettings{});
  const AddedAtoms added = add_atoms(d, o.source, density, lx, ly, sim.particles());
  try {
    sim.prepare();
  } catch (const InputError& e) {
    throw InputError(o.source + ": " + e.what());
  }
  ImportedBed out;
  BedFile& bed = out.bed;
  bed.state = sim.state();
  bed.state.time = 0;
  bed.state.steps = 0;
  bed.box_x = lx;
  bed.box_y = ly;
  bed.density = density;
  describe_imported_bed(o, o.bed_height ? *o.bed_height : added.z_max, bed);
  out.notes = import_notes(d, added.types_used);
  return out;
}

} // namespace dosator
