#include "dosator/process/bed_file.hpp"

#include "dosator/process/memory_report.hpp"

#include "dosator/error.hpp"
#include "dosator/io/state_file.hpp"
#include "dosator/process/bed.hpp"
#include "dosator/process/bed_tiling.hpp"

#include <cmath>
#include <cstdio>
#include <utility>

namespace dosator {

namespace {

std::string exact(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

// The root attributes of a state file, taken out by name; what is left over are the "other" ones.
struct Attributes {
  std::filesystem::path file;
  std::map<std::string, std::string> text;
  std::map<std::string, double> numbers;

  std::optional<std::string> take_text(const std::string& name) {
    auto it = text.find(name);
    if (it == text.end()) return std::nullopt;
    std::optional<std::string> v = std::move(it->second);
    text.erase(it);
    return v;
  }
  std::optional<double> take_number(const std::string& name) {
    auto it = numbers.find(name);
    if (it == numbers.end()) return std::nullopt;
    const double v = it->second;
    numbers.erase(it);
    return v;
  }
  // A box side, the height or the density: present, finite and > 0.
  double take_positive(const std::string& name) {
    const std::optional<double> v = take_number(name);
    if (!v) throw InputError(file.string() + ": not a dosator bed (attribute '" + name + "' is missing)");
    if (!(*v > 0) || !std::isfinite(*v))
      throw InputError(file.string() + ": attribute '" + name + "' = " + exact(*v) + " must be positive");
    return *v;
  }
  // Seeds are stored as doubles; they are integers in [0, 2^64).
  std::optional<std::uint64_t> take_seed() {
    const std::optional<double> v = take_number("seed");
    if (!v) return std::nullopt;
    if (!(*v >= 0) || *v != std::floor(*v) || !(*v < 0x1p64))
      throw InputError(file.string() + ": attribute 'seed' = " + exact(*v) +
                       " is not a non-negative integer");
    return static_cast<std::uint64_t>(*v);
  }
};

void check_one_wall(const std::filesystem::path& path, const Simulation::State& s) {
  if (s.wall_history.size() != 1)
    throw InputError(path.string() + ": a bed has exactly one wall (the floor); this file has " +
                     std::to_string(s.wall_history.size()) + " wall contact slots");
}

template <class T, class V>
void put(std::map<std::string, T>& m, const char* name, const std::optional<V>& v) {
  if (v) m[name] = static_cast<T>(*v);
}

} // namespace

BedFile read_bed_file(const std::filesystem::path& path) {
  Attributes a{path, {}, {}};
  BedFile b;
  b.state = read_state(path, &a.text, &a.numbers);
  memory_phase("bed file: state read");
  b.box_x = a.take_positive("box_x");
  b.box_y = a.take_positive("box_y");
  b.bed_height = a.take_positive("bed_height");
  b.density = a.take_positive("density");
  check_one_wall(path, b.state);
  b.model = a.take_text("model");
  b.kind = a.take_text("kind");
  b.config = a.take_text("config");
  b.source = a.take_text("source");
  b.stepped_from = a.take_text("stepped_from");
  b.step_overrides = a.take_text("step_overrides");
  b.program_version = a.take_text("program_version").value_or("");
  b.seed = a.take_seed();
  b.settling_velocity = a.take_number("settling_velocity");
  b.bulk_density = a.take_number("bulk_density");
  b.solid_fraction = a.take_number("solid_fraction");
  b.dt = a.take_number("dt");
  b.other_text = std::move(a.text);
  b.other_numbers = std::move(a.numbers);
  check_particles(b.state.particles, bed_particle_limits(b, true), path.string());
  memory_phase("bed file: checked");
  return b;
}

ParticleLimits bed_particle_limits(const BedFile& bed, bool as_stored) {
  ParticleLimits l;
  l.box_x = bed.box_x;
  l.box_y = bed.box_y;
  l.floor_z = 0.0;
  l.densities = {bed.density}; // material 0: the particles' (bed_simulation.hpp)
  // create_bed trims at the height (process/bed.cpp, trim_and_measure); an import may keep particles above
  // a given --bed-height, and `dosator step` moves them.
  const bool trimmed = bed.kind == "bed" && !bed.source && !bed.stepped_from && bed.config;
  if (as_stored && trimmed) l.top_z = bed.bed_height;
  return l;
}

namespace {

// The bed's root attributes as read_bed_file reads them.
struct BedAttributes {
  std::map<std::string, std::string> text;
  std::map<std::string, double> numbers;
};

BedAttributes bed_attributes(const BedFile& b) {
  std::map<std::string, std::string> text = b.other_text;
  std::map<std::string, double> numbers = b.other_numbers;
  text.erase("program_version"); // this program writes the file
  put(text, "model", b.model);
  put(text, "kind", b.kind);
  put(text, "config", b.config);
  put(text, "source", b.source);
  put(text, "stepped_from", b.stepped_from);
  put(text, "step_overrides", b.step_overrides);
  numbers["box_x"] = b.box_x;
  numbers["box_y"] = b.box_y;
  numbers["bed_height"] = b.bed_height;
  numbers["density"] = b.density;
  put(numbers, "seed", b.seed);
  put(numbers, "settling_velocity", b.settling_velocity);
  put(numbers, "bulk_density", b.bulk_density);
  put(numbers, "solid_fraction", b.solid_fraction);
  put(numbers, "dt", b.dt);
  return {std::move(text), std::move(numbers)};
}

} // namespace

void write_bed_file(const std::filesystem::path& path, const BedFile& b) {
  check_one_wall(path, b.state);
  const BedAttributes a = bed_attributes(b);
  write_state(path, b.state, a.text, a.numbers);
}

void write_bed_file(const std::filesystem::path& path, BedFile&& b) {
  check_one_wall(path, b.state);
  const BedAttributes a = bed_attributes(b);
  write_state(path, std::move(b.state), a.text, a.numbers);
}

BedFile make_bed_file(const BedConfig& c, const BedReport& report, Simulation::State state) {
  BedFile b;
  b.state = std::move(state);
  const BedConfig cell = settling_cell(c); // the box the state was settled in
  b.box_x = cell.box_x;
  b.box_y = cell.box_y;
  b.bed_height = c.height;
  b.density = c.material.density;
  b.model = std::string(to_string(c.model));
  b.kind = "bed";
  b.config = c.toml_text;
  b.seed = c.seed;
  b.settling_velocity = c.settling_velocity;
  b.bulk_density = report.bulk_density;
  b.solid_fraction = report.solid_fraction;
  b.dt = c.dt;
  if (c.tiles_x == 1 && c.tiles_y == 1) return b;
  // The copies of the settled cell (bed_tiling.hpp). The configuration says how (box.tiles_x, tiles_y);
  // tile_bed's comment line is left off: it is written for `dosator tile-bed`.
  BedFile tiled =
      tile_bed(b, c.tiles_x, c.tiles_y, "its settling cell (" + c.source + ", box.tiles_x, tiles_y)");
  tiled.config = c.toml_text;
  return tiled;
}

} // namespace dosator
