#include "dosator/io/state_file.hpp"

#include "dosator/error.hpp"
#include "dosator/io/hdf5.hpp"
#include "dosator_file.hpp"

#include <limits>
#include <set>
#include <stdexcept>
#include <type_traits>

namespace dosator {

namespace {

constexpr std::int64_t state_format_version = 1;
const std::set<std::string> state_reserved{"format", "format_version", "time", "steps"};

// ---- writing ----------------------------------------------------------------------------------------------

// Column by column, each written block by block (h5::Group::write_blocks): the temporary beside the
// histories is one block of 512 KiB, not a column (24 B per entry for the spring): a state is written while
// the simulation holds its own copy, at the run's memory peak.
void write_history(const h5::Group& g, const std::vector<ContactHistory>& h) {
  auto column = [&](const char* name, auto member) {
    using T = std::decay_t<decltype(std::declval<ContactHistory>().*member)>;
    g.write_blocks<T>(name, h.size(), [&](std::size_t first, std::vector<T>& block) {
      for (std::size_t k = 0; k < block.size(); ++k)
        block[k] = h[first + k].*member;
    });
  };
  column("spring", &ContactHistory::spring);
  column("delta_max", &ContactHistory::delta_max);
  column("sliding", &ContactHistory::sliding);
}

// The writers below take the state as const (write_state(const State&)) or as their own
// (write_state(State&&)): then each array is freed as soon as it is in the file, so that the state and the
// file's image (about as large) are not both whole in memory at once.
template <class T>
void release(const std::vector<T>&) {}
template <class T>
void release(std::vector<T>& v) {
  std::vector<T>().swap(v);
}

template <class P>
void write_particles(const h5::File& f, P& p) {
  h5::Group g = f.create_group("particles");
  g.set_uint64_attribute("count", p.size());
  g.set_uint64_attribute("next_id", p.next_id);
  p.for_each_field([&](const char* name, const char* unit, auto& values) {
    h5::Dataset d = g.write(name, values);
    if (*unit != '\0') d.set_string_attribute("units", unit);
    release(values);
  });
}

template <class L>
void write_neighbour_list(const h5::File& f, L& l) {
  h5::Group g = f.create_group("neighbour_list");
  g.set_double_attribute("skin", l.skin);
  g.set_int64_attribute("builds", static_cast<std::int64_t>(l.builds));
  g.write("row_start", l.row_start);
  release(l.row_start);
  g.write("partner", l.partner);
  release(l.partner);
  g.write("slab_start", l.slab_start);
  g.write("position_at_build", l.position_at_build).set_string_attribute("units", "m");
  release(l.position_at_build);
  h5::Group h = g.create_group("history");
  write_history(h, l.history);
  release(l.history);
}

template <class W>
void write_wall_history(const h5::File& f, W& wall_history) {
  h5::Group g = f.create_group("wall_history");
  g.set_int64_attribute("slots", static_cast<std::int64_t>(wall_history.size()));
  for (std::size_t w = 0; w < wall_history.size(); ++w) {
    h5::Group slot = g.create_group("slot_" + std::to_string(w));
    auto&& h = wall_history[w]; // a reference into a State, or one slot made dense (SimulationView)
    write_history(slot, h);
    release(h);
  }
}

// A simulation's state read in place, as write_state_file reads a State: the wall histories, which the
// simulation holds sparse (core/wall_history.hpp), made dense one slot at a time.
struct WallSlots {
  const Simulation& sim;
  std::size_t size() const { return sim.wall_slot_count(); }
  std::vector<ContactHistory> operator[](std::size_t slot) const { return sim.wall_slot_history(slot); }
};
struct SimulationView {
  const Particles& particles;
  const NeighbourList& list;
  WallSlots wall_history;
  double time;
  long steps;
};

// ---- reading ----------------------------------------------------------------------------------------------

// Column by column into the histories, each column read block by block (h5::Dataset::read_blocks): beside
// the histories only one block of 512 KiB, never a whole column (the spring's is 24 B per entry).
std::vector<ContactHistory> read_history(const h5::Group& g) {
  // Sized by the spring's rows (N x 3; any other shape is refused by its read_blocks below).
  const std::vector<std::uint64_t> rows = g.open_dataset("spring").shape();
  std::vector<ContactHistory> h(rows.size() == 2 ? rows[0] : 0);
  auto column = [&](const char* name, auto member) {
    using T = std::decay_t<decltype(std::declval<ContactHistory>().*member)>;
    const h5::Dataset d = g.open_dataset(name);
    const std::vector<std::uint64_t> shape = d.shape();
    if (!shape.empty() && shape[0] != h.size())
      g.fail(std::string(name) + " has " + std::to_string(shape[0]) + " entries, spring has " +
             std::to_string(h.size()));
    d.read_blocks<T>([&](std::size_t first, const std::vector<T>& block) {
      for (std::size_t k = 0; k < block.size(); ++k)
        h[first + k].*member = block[k];
    });
  };
  column("spring", &ContactHistory::spring);
  column("delta_max", &ContactHistory::delta_max);
  column("sliding", &ContactHistory::sliding);
  h5::release_free_memory(); // HDF5's chunk buffers of these reads: not resident beside the next ones
  return h;
}

Particles read_particles(const h5::File& f) {
  h5::Group g = f.open_group("particles");
  Particles p;
  p.next_id = g.uint64_attribute("next_id");
  p.for_each_field([&](const char* name, const char*, auto& values) {
    values = g.open_dataset(name).read<typename std::decay_t<decltype(values)>::value_type>();
  });
  if (g.uint64_attribute("count") != p.size())
    g.fail("attribute 'count' does not match the length of /particles/position");
  return p;
}

NeighbourList read_neighbour_list(const h5::File& f) {
  h5::Group g = f.open_group("neighbour_list");
  NeighbourList l;
  l.skin = g.double_attribute("skin");
  l.builds = static_cast<long>(g.int64_attribute("builds"));
  l.row_start = g.open_dataset("row_start").read_uint32();
  l.partner = g.open_dataset("partner").read_uint32();
  l.slab_start = g.open_dataset("slab_start").read_uint32();
  l.position_at_build = g.open_dataset("position_at_build").read_vec3();
  l.history = read_history(g.open_group("history"));
  return l;
}

std::vector<std::vector<ContactHistory>> read_wall_history(const h5::File& f) {
  h5::Group g = f.open_group("wall_history");
  const std::int64_t slots = g.int64_attribute("slots");
  if (slots < 0 || slots > 1'000'000)
    g.fail("attribute 'slots' = " + std::to_string(slots) + " is out of range");
  std::vector<std::vector<ContactHistory>> wall_history;
  for (std::int64_t w = 0; w < slots; ++w)
    wall_history.push_back(read_history(g.open_group("slot_" + std::to_string(w))));
  return wall_history;
}

// ---- consistency ------------------------------------------------------------------------------------------
// Array lengths and CSR indices, so that a restored simulation cannot index out of bounds. `fail` throws.

template <class Fail>
void validate_particles(const Particles& p, const Fail& fail) {
  const std::size_t n = p.size();
  p.for_each_field([&](const char* name, const char*, const auto& values) {
    if (values.size() != n)
      fail(std::string("/particles/") + name + " has " + std::to_string(values.size()) +
           " entries, /particles/position has " + std::to_string(n));
  });
  if (n > std::numeric_limits<std::uint32_t>::max()) fail("too many particles");
}

template <class Fail>
void validate_rows(const NeighbourList& l, std::size_t n, const Fail& fail) {
  if (l.row_start.empty()) {
    if (!l.partner.empty()) fail("/neighbour_list/partner is not empty but row_start is");
    return;
  }
  if (l.row_start.size() != n + 1)
    fail("/neighbour_list/row_start has " + std::to_string(l.row_start.size()) + " entries for " +
         std::to_string(n) + " particles");
  if (l.row_start[0] != 0 || l.row_start.back() != l.partner.size())
    fail("/neighbour_list/row_start does not span /neighbour_list/partner");
  for (std::size_t i = 0; i < n; ++i)
    if (l.row_start[i + 1] < l.row_start[i])
      fail("/neighbour_list/row_start decreases at " + std::to_string(i));
}

template <class Fail>
void validate_neighbour_list(const NeighbourList& l, std::size_t n, const Fail& fail) {
  validate_rows(l, n, fail);
  for (std::size_t k = 0; k < l.partner.size(); ++k)
    if (l.partner[k] >= n)
      fail("/neighbour_list/partner[" + std::to_string(k) + "] = " + std::to_string(l.partner[k]) +
           " >= " + std::to_string(n));
  if (l.history.size() != l.partner.size())
    fail("/neighbour_list/history has " + std::to_string(l.history.size()) + " entries, partner has " +
         std::to_string(l.partner.size()));
  if (!l.slab_start.empty()) {
    if (l.slab_start.size() < 2 || l.slab_start.front() != 0 || l.slab_start.back() != n)
      fail("/neighbour_list/slab_start does not span the particles");
    for (std::size_t k = 1; k < l.slab_start.size(); ++k)
      if (l.slab_start[k] < l.slab_start[k - 1])
        fail("/neighbour_list/slab_start decreases at " + std::to_string(k));
  }
  if (!l.position_at_build.empty() && l.position_at_build.size() != n)
    fail("/neighbour_list/position_at_build has " + std::to_string(l.position_at_build.size()) +
         " entries for " + std::to_string(n) + " particles");
  if (l.builds < 0) fail("/neighbour_list: negative builds");
}

void validate_state(const Simulation::State& s, const std::string& file) {
  auto fail = [&](const std::string& what) { throw InputError(file + ": inconsistent state file: " + what); };
  const std::size_t n = s.particles.size();
  validate_particles(s.particles, fail);
  validate_neighbour_list(s.list, n, fail);
  for (std::size_t w = 0; w < s.wall_history.size(); ++w)
    if (s.wall_history[w].size() != n)
      fail("/wall_history/slot_" + std::to_string(w) + " has " + std::to_string(s.wall_history[w].size()) +
           " entries for " + std::to_string(n) + " particles");
  if (s.steps < 0) fail("negative step count");
}

template <class S>
void write_state_file(const std::filesystem::path& path, S& s,
                      const std::map<std::string, std::string>& text_attributes,
                      const std::map<std::string, double>& number_attributes, const StateFileExtra& extra) {
  detail::check_attribute_names(text_attributes, number_attributes, state_reserved, path);
  write_hdf5_atomically(path, [&](h5::File& f) {
    detail::write_root_attributes(f, "dosator-state", state_format_version, text_attributes,
                                  number_attributes);
    f.set_double_attribute("time", s.time);
    f.set_int64_attribute("steps", static_cast<std::int64_t>(s.steps));
    write_particles(f, s.particles);
    write_neighbour_list(f, s.list);
    write_wall_history(f, s.wall_history);
    if (extra) extra(f);
  });
}

} // namespace

void write_state(const std::filesystem::path& path, const Simulation::State& s,
                 const std::map<std::string, std::string>& text_attributes,
                 const std::map<std::string, double>& number_attributes, const StateFileExtra& extra) {
  write_state_file(path, s, text_attributes, number_attributes, extra);
}

void write_state(const std::filesystem::path& path, Simulation::State&& s,
                 const std::map<std::string, std::string>& text_attributes,
                 const std::map<std::string, double>& number_attributes, const StateFileExtra& extra) {
  Simulation::State own = std::move(s); // consumed, whatever happens
  write_state_file(path, own, text_attributes, number_attributes, extra);
}

void write_state(const std::filesystem::path& path, const Simulation& sim,
                 const std::map<std::string, std::string>& text_attributes,
                 const std::map<std::string, double>& number_attributes, const StateFileExtra& extra) {
  const SimulationView view{sim.particles(), sim.neighbour_list(), {sim}, sim.time(), sim.step_count()};
  write_state_file(path, view, text_attributes, number_attributes, extra);
}

Simulation::State read_state(const std::filesystem::path& path, std::map<std::string, std::string>* text_out,
                             std::map<std::string, double>* numbers_out, const StateFileExtra& extra) {
  h5::File f = detail::open_dosator_file(path, "dosator-state", state_format_version,
                                         "dosator state (bed/checkpoint) file");
  Simulation::State s;
  std::map<std::string, std::string> text;
  std::map<std::string, double> numbers;
  try {
    detail::read_root_attributes(f, state_reserved, text, numbers);
    s.time = f.double_attribute("time");
    s.steps = static_cast<long>(f.int64_attribute("steps"));
    s.particles = read_particles(f);
    s.list = read_neighbour_list(f);
    s.wall_history = read_wall_history(f);
    h5::release_free_memory(); // the file's caches and chunk buffers: not resident beside the state
    h5::release_free_memory(); // the chunk buffers and the file's caches: not resident beside the state
  } catch (const h5::Error& e) {
    throw InputError(e.what());
  }
  validate_state(s, path.string());
  if (extra) extra(f);
  if (text_out != nullptr) *text_out = std::move(text);
  if (numbers_out != nullptr) *numbers_out = std::move(numbers);
  return s;
}

} // namespace dosator
