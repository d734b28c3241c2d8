#include "dosator/io/state_file.hpp"

#include "dosator/error.hpp"
#include "dosator/io/hdf5.hpp"
#include "dosator_file.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>
#include <stdexcept>
#include <type_traits>

namespace dosator {

namespace {

constexpr std::int64_t state_format_version = 1;
const std::set<std::string> state_reserved{"format", "format_version", "time", "steps"};

// ---- writing ----------------------------------------------------------------------------------------------

// The three columns of a history group, in the file's order: f(name, member of ContactHistory).
template <class F>
void for_each_history_column(const F& f) {
  f("spring", &ContactHistory::spring);
  f("delta_max", &ContactHistory::delta_max);
  f("sliding", &ContactHistory::sliding);
}

template <class M>
using MemberType = std::decay_t<decltype(std::declval<ContactHistory>().*std::declval<M>())>;

// Column by column, each written block by block (h5::Group::write_blocks): the temporary beside the
// histories is one block (h5::Dataset::block_bytes), not a column (24 B per entry for the spring): a state is
// written while the simulation holds its own copy, at the run's memory peak. `visit(first, count, f)` calls
// f(i, h) for the rows first <= i < first + count that hold a history; the block is zero elsewhere.
template <class Visit>
void write_history_rows(const h5::Group& g, std::size_t rows, const Visit& visit) {
  for_each_history_column([&](const char* name, auto member) {
    using T = MemberType<decltype(member)>;
    g.write_blocks<T>(name, rows, [&](std::size_t first, std::vector<T>& block) {
      std::fill(block.begin(), block.end(), T{});
      visit(first, block.size(),
            [&](std::size_t i, const ContactHistory& h) { block[i - first] = h.*member; });
    });
  });
}

// A neighbour list's histories: every row, in the columns of ContactHistory (the file does not depend on
// the list's packed form, core/packed_history.hpp).
void write_history(const h5::Group& g, const std::vector<PackedHistory>& h) {
  write_history_rows(g, h.size(), [&](std::size_t first, std::size_t count, const auto& f) {
    for (std::size_t i = first; i < first + count; ++i)
      f(i, unpack(h[i]));
  });
}

// A wall slot's: the held entries (core/slot_histories.hpp), zero rows between them; never a dense slot.
void write_history(const h5::Group& g, const SlotHistories& h) {
  write_history_rows(g, h.size(), [&](std::size_t first, std::size_t count, const auto& f) {
    h.for_each_in(first, count, f);
  });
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
void release(const SlotHistories&) {}
void release(SlotHistories& h) {
  h = SlotHistories{};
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
  // Written only for a list with a cohesion range, so that files of the contact-only laws keep their bytes.
  if (l.reach > 0.0) g.set_double_attribute("reach", l.reach);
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
    auto&& h = wall_history[w]; // a reference into a State, or one slot of the simulation (SimulationView)
    write_history(slot, h);
    release(h);
  }
}

// A simulation's state read in place, as write_state_file reads a State: the wall histories, which the
// simulation holds sparse (core/wall_history.hpp), taken one slot at a time as a State holds them (sparse
// too: 44 B per particle touching the slot, not 40 B per particle).
struct WallSlots {
  const Simulation& sim;
  std::size_t size() const { return sim.wall_slot_count(); }
  SlotHistories operator[](std::size_t slot) const { return sim.wall_slot_history(slot); }
};
struct SimulationView {
  const Particles& particles;
  const NeighbourList& list;
  WallSlots wall_history;
  double time;
  long steps;
};

// ---- reading ----------------------------------------------------------------------------------------------

// The rows of a history group: the spring's (N x 3; any other shape is refused by its read_blocks).
std::size_t history_rows(const h5::Group& g) {
  const std::vector<std::uint64_t> rows = g.open_dataset("spring").shape();
  return rows.size() == 2 ? rows[0] : 0;
}

// Column `name` of a history group of `rows` rows, block by block (h5::Dataset::read_blocks): beside what
// it is read into only one block (a chunk), never a whole column (the spring's is 24 B per entry).
template <class T, class Each>
void read_history_column(const h5::Group& g, const char* name, std::size_t rows, const Each& each) {
  const h5::Dataset d = g.open_dataset(name);
  const std::vector<std::uint64_t> shape = d.shape();
  if (!shape.empty() && shape[0] != rows)
    g.fail(std::string(name) + " has " + std::to_string(shape[0]) + " entries, spring has " +
           std::to_string(rows));
  d.read_blocks<T>(each);
}

// The columns' values the list's packed form (core/packed_history.hpp) cannot hold: a delta_max with its
// sign bit set (below zero, or -0.0), no state the laws write, refused naming the row. Other columns: any.
template <class T>
void check_column(const h5::Group&, std::size_t, const T&) {}
void check_column(const h5::Group& g, std::size_t row, double delta_max) {
  if (!std::signbit(delta_max)) return;
  std::ostringstream msg;
  msg.precision(17);
  msg << "delta_max[" << row << "] = " << delta_max << " is negative (the largest overlap so far is >= 0)";
  g.fail(msg.str());
}

// A neighbour list's histories, column by column into their packed form (exact: packed_history.hpp).
// Read into storage with a rebuild's room (list_capacity), so that the first rebuild after a restore does not
// grow the array, holding the old beside the new (bench/RESULTS.md, "A restored list's room").
std::vector<PackedHistory> read_history(const h5::Group& g) {
  const std::size_t rows = history_rows(g);
  std::vector<PackedHistory> h;
  h.reserve(list_capacity(rows));
  h.resize(rows);
  for_each_history_column([&](const char* name, auto member) {
    using T = MemberType<decltype(member)>;
    read_history_column<T>(g, name, h.size(), [&](std::size_t first, const std::vector<T>& block) {
      for (std::size_t k = 0; k < block.size(); ++k) {
        check_column(g, first + k, block[k]);
        ContactHistory u = unpack(h[first + k]);
        u.*member = block[k];
        h[first + k] = pack(u);
      }
    });
  });
  h5::release_free_memory(); // HDF5's chunk buffers of these reads: not resident beside the next ones
  return h;
}

// True when every bit of a column's value is zero (a -0.0 is not: it is held, the file written back the
// same).
bool zero_value_bits(double v) {
  return std::bit_cast<std::uint64_t>(v) == 0;
}
bool zero_value_bits(const Vec3& v) {
  return zero_value_bits(v.x) && zero_value_bits(v.y) && zero_value_bits(v.z);
}
bool zero_value_bits(std::uint8_t v) {
  return v == 0;
}

// `slot` with `member` of each particle set from `column` (its non-zero rows, ascending): a merge by
// particle, so that a slot is never dense, not even while its columns are read one after the other.
template <class M, class T>
SlotHistories with_column(const SlotHistories& slot, M member,
                          const std::vector<std::pair<std::uint32_t, T>>& column) {
  SlotHistories out(slot.size());
  const std::vector<std::uint32_t>& held = slot.particles();
  std::size_t a = 0, b = 0;
  while (a < held.size() || b < column.size()) {
    const std::uint32_t i =
        std::min(a < held.size() ? held[a] : UINT32_MAX, b < column.size() ? column[b].first : UINT32_MAX);
    ContactHistory h = a < held.size() && held[a] == i ? slot.histories()[a++] : ContactHistory{};
    if (b < column.size() && column[b].first == i) h.*member = column[b++].second;
    out.push_back(i, h);
  }
  return out;
}

// A wall slot's histories, held sparse (core/slot_histories.hpp): only the rows whose bits are not zero
// (~2 % of a bed's particles touch its floor), never a dense slot of 40 B per particle.
SlotHistories read_slot_history(const h5::Group& g) {
  const std::size_t rows = history_rows(g);
  if (rows > std::numeric_limits<std::uint32_t>::max()) // a particle index of the held entries is 32 bits
    g.fail("spring has " + std::to_string(rows) + " entries, more than a state's particles can be");
  SlotHistories slot(rows);
  for_each_history_column([&](const char* name, auto member) {
    using T = MemberType<decltype(member)>;
    std::vector<std::pair<std::uint32_t, T>> column; // the non-zero rows
    read_history_column<T>(g, name, slot.size(), [&](std::size_t first, const std::vector<T>& block) {
      for (std::size_t k = 0; k < block.size(); ++k)
        if (!zero_value_bits(block[k])) column.emplace_back(static_cast<std::uint32_t>(first + k), block[k]);
    });
    slot = with_column(slot, member, column);
  });
  h5::release_free_memory(); // HDF5's chunk buffers of these reads: not resident beside the next ones
  return slot;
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
  l.reach = g.has_attribute("reach") ? g.double_attribute("reach") : 0.0;
  l.builds = static_cast<long>(g.int64_attribute("builds"));
  l.row_start = g.open_dataset("row_start").read_uint32();
  l.partner = g.open_dataset("partner").read_uint32();
  l.slab_start = g.open_dataset("slab_start").read_uint32();
  l.position_at_build = g.open_dataset("position_at_build").read_vec3();
  l.history = read_history(g.open_group("history"));
  return l;
}

std::vector<SlotHistories> read_wall_history(const h5::File& f) {
  h5::Group g = f.open_group("wall_history");
  const std::int64_t slots = g.int64_attribute("slots");
  if (slots < 0 || slots > 1'000'000)
    g.fail("attribute 'slots' = " + std::to_string(slots) + " is out of range");
  std::vector<SlotHistories> wall_history;
  for (std::int64_t w = 0; w < slots; ++w)
    wall_history.push_back(read_slot_history(g.open_group("slot_" + std::to_string(w))));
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
                      const std::map<std::string, double>& number_attributes, const StateFileExtra& extra,
                      h5::Storage storage) {
  detail::check_attribute_names(text_attributes, number_attributes, state_reserved, path);
  write_hdf5_atomically(
      path,
      [&](h5::File& f) {
        detail::write_root_attributes(f, "dosator-state", state_format_version, text_attributes,
                                      number_attributes);
        f.set_double_attribute("time", s.time);
        f.set_int64_attribute("steps", static_cast<std::int64_t>(s.steps));
        write_particles(f, s.particles);
        write_neighbour_list(f, s.list);
        write_wall_history(f, s.wall_history);
        if (extra) extra(f);
      },
      storage);
}

} // namespace

void write_state(const std::filesystem::path& path, const Simulation::State& s,
                 const std::map<std::string, std::string>& text_attributes,
                 const std::map<std::string, double>& number_attributes, const StateFileExtra& extra,
                 h5::Storage storage) {
  write_state_file(path, s, text_attributes, number_attributes, extra, storage);
}

void write_state(const std::filesystem::path& path, Simulation::State&& s,
                 const std::map<std::string, std::string>& text_attributes,
                 const std::map<std::string, double>& number_attributes, const StateFileExtra& extra,
                 h5::Storage storage) {
  Simulation::State own = std::move(s); // consumed, whatever happens
  write_state_file(path, own, text_attributes, number_attributes, extra, storage);
}

void write_state(const std::filesystem::path& path, const Simulation& sim,
                 const std::map<std::string, std::string>& text_attributes,
                 const std::map<std::string, double>& number_attributes, const StateFileExtra& extra,
                 h5::Storage storage) {
  const SimulationView view{sim.particles(), sim.neighbour_list(), {sim}, sim.time(), sim.step_count()};
  write_state_file(path, view, text_attributes, number_attributes, extra, storage);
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
