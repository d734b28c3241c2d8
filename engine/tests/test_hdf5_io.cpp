#include "dosator/core/simulation.hpp"
#include "dosator/core/walls.hpp"
#include "dosator/error.hpp"
#include "dosator/io/hdf5.hpp"
#include "dosator/io/seal.hpp"
#include "dosator/io/state_file.hpp"
#include "dosator/io/trace_file.hpp"
#include "dosator/version.hpp"

#include "hdf5_test_support.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

namespace fs = std::filesystem;
using namespace dosator;

// libhdf5 1.10 itself leaks a few small blocks on some error paths while rejecting corrupt files (no
// identifier of ours stays open: every test checks h5::open_object_count() == 0). Suppress only allocations
// made inside libhdf5 when this executable runs under LeakSanitizer (ci/test.sh); a no-op otherwise.
extern "C" const char* __lsan_default_suppressions() {
  return "leak:libhdf5\n";
}

namespace {

class Hdf5Io : public test::Hdf5ScratchDirTest {};

using test::slurp;

using test::no_temp_files;
using test::spit;

template <class T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

// ContactHistory has padding: compare field by field.
bool same_bits(const std::vector<ContactHistory>& a, const std::vector<ContactHistory>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (std::memcmp(&a[k].spring, &b[k].spring, sizeof(Vec3)) != 0 ||
        std::memcmp(&a[k].delta_max, &b[k].delta_max, sizeof(double)) != 0 || a[k].sliding != b[k].sliding)
      return false;
  return true;
}

// Every per-particle array as raw bytes, by its file name (a new array is compared without a change here).
std::map<std::string, std::string> field_bytes(const Particles& p) {
  std::map<std::string, std::string> bytes;
  p.for_each_field([&](const char* name, const char*, const auto& values) {
    bytes[name].assign(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(values[0]));
  });
  return bytes;
}

void expect_same_state(const Simulation::State& a, const Simulation::State& b) {
  EXPECT_EQ(field_bytes(a.particles), field_bytes(b.particles));
  EXPECT_EQ(a.particles.next_id, b.particles.next_id);
  const NeighbourList &l = a.list, &m = b.list;
  EXPECT_TRUE(same_bits(l.row_start, m.row_start));
  EXPECT_TRUE(same_bits(l.partner, m.partner));
  EXPECT_TRUE(same_bits(l.history, m.history));
  EXPECT_TRUE(same_bits(l.slab_start, m.slab_start));
  EXPECT_TRUE(same_bits(l.position_at_build, m.position_at_build));
  EXPECT_EQ(std::memcmp(&l.skin, &m.skin, sizeof(double)), 0);
  EXPECT_EQ(l.builds, m.builds);
  ASSERT_EQ(a.wall_history.size(), b.wall_history.size());
  for (std::size_t w = 0; w < a.wall_history.size(); ++w)
    EXPECT_TRUE(a.wall_history[w] == b.wall_history[w]); // bit for bit (SlotHistories::operator==)
  EXPECT_EQ(std::memcmp(&a.time, &b.time, sizeof(double)), 0);
  EXPECT_EQ(a.steps, b.steps);
}

// ~320 cohesive Luding particles in a periodic column, packed slightly overlapping and falling at 0.2 m/s on
// a plane floor: pair and wall contacts with non-zero springs and delta_max within a few hundred steps.
Simulation make_simulation() {
  const double r = 80e-6, spacing = 0.99 * 2 * r;
  const int per_side = 8, layers = 5;
  Box box;
  box.lo = {0, 0, 0};
  box.hi = {per_side * spacing, per_side * spacing, 1e-2};
  box.periodic = {true, true, false};
  SimulationSettings settings;
  settings.model = ContactModelKind::luding;
  settings.dt = 2e-7;
  settings.threads = 1;
  Material material;
  Simulation sim(box, settings, {material});
  std::uint64_t state = 12345;
  auto uniform = [&] { // splitmix64-style, deterministic
    state += 0x9E3779B97F4A7C15ull;
    std::uint64_t z = state;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return static_cast<double>((z ^ (z >> 31)) >> 11) * 0x1.0p-53;
  };
  for (int k = 0; k < layers; ++k)
    for (int i = 0; i < per_side; ++i)
      for (int j = 0; j < per_side; ++j) {
        const double radius = r * (0.95 + 0.05 * uniform());
        const Vec3 x{(i + 0.5) * spacing, (j + 0.5) * spacing, r + 1e-6 + k * spacing};
        const Vec3 v{0.02 * (uniform() - 0.5), 0.02 * (uniform() - 0.5), -0.2};
        const Vec3 w{100 * (uniform() - 0.5), 100 * (uniform() - 0.5), 0};
        sim.particles().add(x, radius, material.density, 0, v, w);
      }
  sim.add_wall(std::make_unique<PlaneWall>(Vec3{0, 0, 0}, Vec3{0, 0, 1}));
  sim.prepare();
  return sim;
}

} // namespace

TEST_F(Hdf5Io, LayerRoundTripsEveryTypeAndCompressesLargeDatasets) {
  const fs::path path = dir / "layer.h5";
  std::vector<double> big(100000, 0.25);
  std::vector<double> small{1.5, -0.0, 1e-300, std::numeric_limits<double>::infinity()};
  std::vector<std::int64_t> i64{-1, 0, std::numeric_limits<std::int64_t>::max()};
  std::vector<std::uint64_t> u64{0, std::numeric_limits<std::uint64_t>::max()};
  std::vector<std::uint32_t> u32{7, 4000000000u};
  std::vector<std::uint16_t> u16(1000, 65535);
  std::vector<std::uint8_t> u8{0, 1, 255};
  std::vector<Vec3> vec(700, Vec3{1, 2, 3});
  vec[5] = {-1e-9, 3.5, 7};
  write_hdf5_atomically(path, [&](h5::File& f) {
    f.set_string_attribute("text", "h\u00e9llo\nworld");
    f.set_string_attribute("empty", "");
    f.set_double_attribute("real", 0.1);
    f.set_int64_attribute("int", -42);
    f.set_uint64_attribute("uint", 18446744073709551615ull);
    h5::Group g = f.create_group("g", true);
    g.write("z_big", big).set_string_attribute("units", "m");
    g.write("small", small);
    g.write("i64", i64);
    g.write("u64", u64);
    g.write("u32", u32);
    g.write("u16", u16);
    g.write("u8", u8);
    g.write("vec", vec);
    g.write("empty", std::vector<double>{});
    g.write("empty_vec", std::vector<Vec3>{});
  });
  EXPECT_TRUE(no_temp_files(dir));
  EXPECT_LT(fs::file_size(path), 100000u) << "100000 equal doubles must compress";
  h5::File f = h5::File::open(path);
  EXPECT_EQ(f.string_attribute("text"), "h\u00e9llo\nworld");
  EXPECT_EQ(f.string_attribute("empty"), "");
  EXPECT_EQ(f.double_attribute("real"), 0.1);
  EXPECT_EQ(f.int64_attribute("int"), -42);
  EXPECT_EQ(f.double_attribute("int"), -42.0);
  EXPECT_EQ(f.uint64_attribute("uint"), 18446744073709551615ull);
  EXPECT_THROW(f.double_attribute("uint"), h5::Error); // 2^64 - 1 is not a double
  EXPECT_EQ(f.attribute_kind("text"), h5::AttributeKind::text);
  EXPECT_EQ(f.attribute_kind("real"), h5::AttributeKind::real);
  EXPECT_EQ(f.attribute_kind("int"), h5::AttributeKind::integer);
  const h5::Group g = f.open_group("g");
  EXPECT_EQ(g.link_names(), (std::vector<std::string>{"z_big", "small", "i64", "u64", "u32", "u16", "u8",
                                                      "vec", "empty", "empty_vec"}));
  EXPECT_TRUE(same_bits(g.open_dataset("z_big").read_double(), big));
  EXPECT_EQ(g.open_dataset("z_big").string_attribute("units"), "m");
  EXPECT_TRUE(same_bits(g.open_dataset("small").read_double(), small));
  EXPECT_TRUE(same_bits(g.open_dataset("i64").read_int64(), i64));
  EXPECT_TRUE(same_bits(g.open_dataset("u64").read_uint64(), u64));
  EXPECT_TRUE(same_bits(g.open_dataset("u32").read_uint32(), u32));
  EXPECT_TRUE(same_bits(g.open_dataset("u16").read_uint16(), u16));
  EXPECT_TRUE(same_bits(g.open_dataset("u8").read_uint8(), u8));
  EXPECT_TRUE(same_bits(g.open_dataset("vec").read_vec3(), vec));
  EXPECT_EQ(g.open_dataset("vec").shape(), (std::vector<std::uint64_t>{700, 3}));
  EXPECT_TRUE(g.open_dataset("empty").read_double().empty());
  EXPECT_TRUE(g.open_dataset("empty_vec").read_vec3().empty());
  // No silent conversions; messages name the file and the object.
  try {
    (void)g.open_dataset("u16").read_uint8();
    FAIL() << "expected h5::Error";
  } catch (const h5::Error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path.string()), std::string::npos) << what;
    EXPECT_NE(what.find("/g/u16"), std::string::npos) << what;
    EXPECT_NE(what.find("expected uint8"), std::string::npos) << what;
  }
  EXPECT_THROW((void)g.open_dataset("vec").read_double(), h5::Error);
  EXPECT_THROW((void)g.open_dataset("small").read_vec3(), h5::Error);
  EXPECT_THROW((void)g.open_dataset("missing"), h5::Error);
  EXPECT_THROW((void)f.string_attribute("real"), h5::Error);
  EXPECT_THROW((void)f.string_attribute("missing"), h5::Error);
}

TEST_F(Hdf5Io, TraceRoundTripKeepsOrderUnitsAndAttributes) {
  Trace t;
  t.add("time", {0.0, 1e-7, 2e-7}, "s");
  t.add("F_z", {1.0 / 3.0, -2.5e-12, 0.0}, "N");
  t.add("contacts", {0, 10, 12});
  t.text_attributes["config"] = "[run]\ndt = 1e-7 # comment\n";
  t.number_attributes["dt"] = 1e-7;
  t.number_attributes["seed"] = 42;
  const fs::path path = dir / "trace.h5";
  write_trace(path, t);
  const Trace r = read_trace(path);
  EXPECT_EQ(r.names, t.names);
  ASSERT_EQ(r.columns.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k)
    EXPECT_TRUE(same_bits(r.columns[k], t.columns[k]));
  EXPECT_EQ(r.units, t.units);
  EXPECT_EQ(r.text_attributes.at("config"), t.text_attributes.at("config"));
  EXPECT_EQ(r.text_attributes.at("program_version"), std::string(dosator::version));
  EXPECT_EQ(r.number_attributes, t.number_attributes);
  EXPECT_EQ(r.column("F_z")[0], 1.0 / 3.0);

  write_trace_csv(dir / "trace.csv", t);
  EXPECT_EQ(slurp(dir / "trace.csv"), "time,F_z,contacts\n"
                                      "0,0.33333333333333331,0\n"
                                      "9.9999999999999995e-08,-2.4999999999999998e-12,10\n"
                                      "1.9999999999999999e-07,0,12\n");
  EXPECT_TRUE(no_temp_files(dir));
}

TEST_F(Hdf5Io, TraceRejectsBadInputAndForeignFiles) {
  Trace bad;
  bad.add("a,b", {1.0});
  EXPECT_THROW(write_trace(dir / "x.h5", bad), std::invalid_argument);
  Trace ragged;
  ragged.add("a", {1.0, 2.0});
  ragged.add("b", {1.0});
  EXPECT_THROW(write_trace(dir / "x.h5", ragged), std::invalid_argument);
  EXPECT_THROW(write_trace_csv(dir / "x.csv", ragged), std::invalid_argument);
  Trace reserved;
  reserved.text_attributes["format"] = "mine";
  EXPECT_THROW(write_trace(dir / "x.h5", reserved), std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir / "x.h5"));

  EXPECT_THROW(read_trace(dir / "missing.h5"), InputError);
  spit(dir / "text.h5", "not an HDF5 file\n");
  try {
    read_trace(dir / "text.h5");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "text.h5").string()), std::string::npos) << e.what();
  }
  write_hdf5_atomically(dir / "foreign.h5", [](h5::File& f) { f.create_group("trace"); });
  EXPECT_THROW(read_trace(dir / "foreign.h5"), InputError);
  Simulation::State empty;
  write_state(dir / "state.h5", empty);
  EXPECT_THROW(read_trace(dir / "state.h5"), InputError); // a state file is not a trace
}

TEST_F(Hdf5Io, StateRoundTripContinuesBitwiseIdentically) {
  Simulation a = make_simulation();
  a.run(600);
  // The saved state must exercise everything: rebuilds, pair and wall contacts with history.
  const Simulation::State saved = a.state();
  EXPECT_GT(saved.list.builds, 1);
  std::size_t springs = 0, plastic = 0, wall_springs = 0;
  for (const auto& h : saved.list.history) {
    springs += norm(h.spring) > 0;
    plastic += unpack(h).delta_max > 0;
  }
  for (const auto& h : saved.wall_history.at(0))
    wall_springs += norm(h.spring) > 0;
  EXPECT_GT(springs, 20u);
  EXPECT_GT(plastic, 20u);
  EXPECT_GT(wall_springs, 5u);

  const fs::path path = dir / "checkpoint.h5";
  write_state(path, saved, {{"config", "[bed]\nparticles = 320\n"}}, {{"seed", 12345}});
  EXPECT_TRUE(no_temp_files(dir));
  std::map<std::string, std::string> text;
  std::map<std::string, double> numbers;
  const Simulation::State loaded = read_state(path, &text, &numbers);
  expect_same_state(saved, loaded);
  EXPECT_EQ(text.at("config"), "[bed]\nparticles = 320\n");
  EXPECT_EQ(text.at("program_version"), std::string(dosator::version));
  EXPECT_EQ(numbers.at("seed"), 12345.0);
  EXPECT_EQ(numbers.count("time"), 0u); // reserved, part of the state

  Simulation b = make_simulation();
  b.restore(read_state(path));
  a.run(200);
  b.run(200);
  expect_same_state(a.state(), b.state());
  EXPECT_EQ(b.step_count(), 800);
}

namespace {
// The stored layout of one dataset, through HDF5's C API: H5D_CHUNKED or H5D_CONTIGUOUS, its filter count,
// and its chunk's rows (0 when not chunked).
struct StoredLayout {
  H5D_layout_t layout = H5D_LAYOUT_ERROR;
  int filters = -1;
  hsize_t chunk_rows = 0;
};
StoredLayout stored_layout(const fs::path& path, const char* dataset) {
  StoredLayout out;
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t d = H5Dopen2(f, dataset, H5P_DEFAULT);
  const hid_t dcpl = H5Dget_create_plist(d);
  out.layout = H5Pget_layout(dcpl);
  out.filters = H5Pget_nfilters(dcpl);
  hsize_t chunk[2] = {0, 0};
  if (out.layout == H5D_CHUNKED && H5Pget_chunk(dcpl, 2, chunk) > 0) out.chunk_rows = chunk[0];
  H5Pclose(dcpl);
  H5Dclose(d);
  H5Fclose(f);
  return out;
}
} // namespace

// A checkpoint's storage (h5::Storage::plain, hdf5.hpp): every dataset contiguous and unfiltered, the
// seal its check; read_state reads it as the compressed file, both the saved state bit for bit. The kept
// files' datasets stay chunked with their filters (checksum, shuffle, deflate).
TEST_F(Hdf5Io, PlainStateFileIsContiguousUnfilteredAndReadsTheSameState) {
  Simulation a = make_simulation();
  a.run(600);
  const Simulation::State saved = a.state();
  const fs::path plain = dir / "plain.h5", compressed = dir / "compressed.h5";
  write_state(plain, a, {}, {}, {}, h5::Storage::plain);
  write_state(compressed, a);
  expect_same_state(saved, read_state(plain));
  expect_same_state(saved, read_state(compressed));
  ASSERT_GT(saved.particles.size(), 512u / 3u);
  ASSERT_LE(saved.particles.size(), 512u); // the id column below compression_threshold
  // (name, the compressed file's filters: shuffle, deflate and Fletcher-32 above 512 elements, else the
  // checksum alone)
  const std::pair<const char*, int> columns[] = {
      {"/particles/position", 3}, {"/particles/id", 1}, {"/neighbour_list/history/spring", 3}};
  for (const auto& [name, filters] : columns) {
    const StoredLayout p = stored_layout(plain, name), c = stored_layout(compressed, name);
    EXPECT_EQ(p.layout, H5D_CONTIGUOUS) << name;
    EXPECT_EQ(p.filters, 0) << name;
    EXPECT_EQ(c.layout, H5D_CHUNKED) << name;
    EXPECT_EQ(c.filters, filters) << name;
  }
}

// Chunks of Dataset::block_bytes / 8 elements when written (128 KiB of doubles, a Vec3 column 5461 rows),
// and read_blocks reads a file's own chunks: a column written with HDF5's C API in 65536-row chunks (the
// 512 KiB of files written before 2026-12-25) comes in blocks of 65536 rows, each chunk decompressed once.
TEST_F(Hdf5Io, ChunksAre128KiBWhenWrittenAndReadInTheFilesOwnChunks) {
  const fs::path ours = dir / "ours.h5";
  write_hdf5_atomically(ours, [&](h5::File& f) {
    f.write("column", std::vector<double>(100000, 0.5));
    f.write("vectors", std::vector<Vec3>(20000, Vec3{1, 2, 3}));
  });
  EXPECT_EQ(stored_layout(ours, "/column").chunk_rows, 16384u);
  EXPECT_EQ(stored_layout(ours, "/vectors").chunk_rows, 5461u);

  const fs::path old = dir / "old.h5";
  {
    const hid_t f = H5Fcreate(old.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    const hsize_t rows = 150000, chunk = 65536;
    const hid_t space = H5Screate_simple(1, &rows, nullptr);
    const hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(dcpl, 1, &chunk);
    H5Pset_deflate(dcpl, 6);
    const hid_t d = H5Dcreate2(f, "column", H5T_IEEE_F64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
    std::vector<double> values(rows);
    for (std::size_t i = 0; i < values.size(); ++i)
      values[i] = static_cast<double>(i);
    EXPECT_GE(H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data()), 0);
    H5Dclose(d);
    H5Pclose(dcpl);
    H5Sclose(space);
    H5Fclose(f);
  }
  ASSERT_TRUE(seal_hdf5_file(old));
  ASSERT_EQ(stored_layout(old, "/column").chunk_rows, 65536u); // the seal's copy keeps the chunking
  const h5::File f = h5::File::open(old);
  std::vector<std::size_t> firsts, sizes;
  double sum = 0;
  f.open_dataset("column").read_blocks<double>([&](std::size_t first, const std::vector<double>& block) {
    firsts.push_back(first);
    sizes.push_back(block.size());
    for (double v : block)
      sum += v;
  });
  EXPECT_EQ(firsts, (std::vector<std::size_t>{0, 65536, 131072}));
  EXPECT_EQ(sizes, (std::vector<std::size_t>{65536, 65536, 18928}));
  EXPECT_EQ(sum, 149999.0 * 150000.0 / 2.0); // every value once, in its block (exact: integers < 2^53)
}

// A list read from a file has the room a rebuild gives its arrays (list_capacity), so that its first rebuild,
// which usually lists a few pairs more (a dosing run adds a cohesion range to its bed's list), carries the
// histories where they are: growing would hold the old array beside the new one, the run's memory peak
// (bench/RESULTS.md, "A restored list's room").
TEST_F(Hdf5Io, ARestoredListsFirstRebuildKeepsItsHistoryStorage) {
  Simulation a = make_simulation();
  a.run(600);
  const fs::path path = dir / "state.h5";
  write_state(path, a.state());
  Simulation::State s = read_state(path);
  const std::size_t entries = s.list.history.size();
  ASSERT_GT(entries, 100u);
  EXPECT_GE(s.list.history.capacity(), list_capacity(entries));
  const PackedHistory* storage = s.list.history.data();
  std::vector<std::uint32_t> order;
  // 35 um of reach beyond the saved list's (the packing's diagonal neighbours lie ~44 um beyond the skin)
  // lists a few pairs more, well within the room.
  rebuild_neighbour_list(s.particles, a.box(), s.list.skin, s.list, order, s.list.reach + 35e-6);
  EXPECT_GT(s.list.history.size(), entries);
  EXPECT_LE(s.list.history.size(), list_capacity(entries));
  EXPECT_EQ(s.list.history.data(), storage);
}

// A checkpoint is written from the simulation's own arrays (no copy of the state at the run's peak; the
// wall histories, sparse in the simulation, taken a slot at a time, sparse too): the file must hold exactly
// the state a copy would write, the same on both walls of a two-wall run (slots counted over the walls).
TEST_F(Hdf5Io, StateWrittenInPlaceIsTheStateOfACopy) {
  Simulation a = make_simulation();
  a.add_wall(std::make_unique<PlaneWall>(Vec3{0.3e-3, 0, 0}, Vec3{1, 0, 0})); // a side wall: 2 walls
  a.run(600);
  const Simulation::State copy = a.state();
  ASSERT_EQ(copy.wall_history.size(), 2u);
  std::size_t side = 0;
  for (const auto& h : copy.wall_history[1])
    side += norm(h.spring) > 0;
  EXPECT_GT(side, 5u); // the second wall's histories are exercised too
  write_state(dir / "in_place.h5", a, {{"config", "x"}});
  write_state(dir / "copy.h5", copy, {{"config", "x"}});
  expect_same_state(read_state(dir / "in_place.h5"), copy);
  expect_same_state(read_state(dir / "in_place.h5"), read_state(dir / "copy.h5"));
}

// A wall slot is read sparse (core/slot_histories.hpp): only the rows whose bits are not zero are held, each
// column's rows merged into the others' (a row non-zero in one column only is held too), and bit for bit: a
// -0.0 spring alone (numerically zero) and a NaN with a payload come back, and the state read and written
// again is the same file, byte for byte.
TEST_F(Hdf5Io, WallSlotsAreReadSparseAndWrittenBackBitForBit) {
  Simulation a = make_simulation();
  a.run(600); // on the floor by then
  Simulation::State s = a.state();
  const std::size_t n = s.particles.size();
  std::vector<ContactHistory> floor = s.wall_history.at(0).dense();
  const std::size_t touching = s.wall_history[0].particles().size();
  ASSERT_GT(touching, 5u);
  ASSERT_LT(touching + 4, n / 2);
  std::vector<std::size_t> untouched; // four rows of zero history, one made non-zero in each column
  for (std::size_t i = 0; i < n && untouched.size() < 4; ++i)
    if (zero_bits(floor[i])) untouched.push_back(i);
  ASSERT_EQ(untouched.size(), 4u);
  floor[untouched[0]].spring.y = -0.0;
  std::uint64_t nan_bits = 0x7FF8'0000'DEAD'BEEFull;
  std::memcpy(&floor[untouched[1]].spring.z, &nan_bits, sizeof nan_bits);
  floor[untouched[2]].delta_max = 5e-324;
  floor[untouched[3]].sliding = 1;
  s.wall_history[0] = SlotHistories::from_dense(floor);
  EXPECT_EQ(s.wall_history[0].particles().size(), touching + 4);

  write_state(dir / "a.h5", s, {{"config", "x"}});
  const Simulation::State r = read_state(dir / "a.h5");
  ASSERT_EQ(r.wall_history.size(), 1u);
  EXPECT_EQ(r.wall_history[0].size(), n);
  EXPECT_EQ(r.wall_history[0].particles(), s.wall_history[0].particles());
  EXPECT_TRUE(r.wall_history[0] == s.wall_history[0]);
  const std::vector<ContactHistory> back = r.wall_history[0].dense();
  EXPECT_TRUE(same_bits(back, floor));
  EXPECT_TRUE(std::signbit(back[untouched[0]].spring.y));
  EXPECT_LE(r.wall_history[0].bytes(), 2 * (touching + 4) * (sizeof(ContactHistory) + 4)); // not 40 B/p
  write_state(dir / "b.h5", r, {{"config", "x"}});
  // The content, not the bytes: HDF5 stores each object's modification time in seconds, so two writes on
  // either side of a second boundary differ there (seen in CI). The bytes were compared with the clock
  // fixed by an LD_PRELOAD shim (bench/RESULTS.md, "Memory at peak, session 11").
  const Simulation::State b = read_state(dir / "b.h5");
  expect_same_state(b, r);
  EXPECT_TRUE(same_bits(b.wall_history.at(0).dense(), floor));
  EXPECT_EQ(std::filesystem::file_size(dir / "a.h5"), std::filesystem::file_size(dir / "b.h5"));
}

// Every per-particle array (Particles::for_each_field) is a dataset /particles/<name> with its unit, nothing
// else is there, and values that decimal or a conversion would change come back bit for bit.
TEST_F(Hdf5Io, StateStoresEveryParticleFieldUnderItsNameBitwise) {
  Simulation::State s = make_simulation().state();
  Particles& p = s.particles;
  ASSERT_GE(p.size(), 3u);
  p.velocity[0] = {-0.0, 5e-324, std::numeric_limits<double>::max()}; // negative zero, smallest subnormal
  p.torque[1].x = std::numeric_limits<double>::quiet_NaN();
  std::uint64_t nan_bits = 0x7FF8'0000'DEAD'BEEFull; // a NaN with a payload
  std::memcpy(&p.radius[2], &nan_bits, sizeof nan_bits);
  p.material[1] = 65535;
  p.id[2] = std::numeric_limits<std::uint64_t>::max();
  const fs::path path = dir / "fields.h5";
  write_state(path, s);
  EXPECT_EQ(field_bytes(read_state(path).particles), field_bytes(p));

  const h5::File f = h5::File::open(path);
  const h5::Group g = f.open_group("particles");
  std::vector<std::string> visited;
  p.for_each_field([&](const char* name, const char* unit, const auto& values) {
    visited.emplace_back(name);
    const h5::Dataset d = g.open_dataset(name);
    EXPECT_EQ(d.shape().at(0), values.size()) << name;
    if (*unit != '\0')
      EXPECT_EQ(d.string_attribute("units"), unit) << name;
    else
      EXPECT_FALSE(d.has_attribute("units")) << name;
  });
  std::vector<std::string> stored = g.link_names(); // name order
  std::sort(visited.begin(), visited.end());
  EXPECT_EQ(stored, visited);
  EXPECT_EQ(stored.size(), Particles::field_count);
}

TEST_F(Hdf5Io, StateRejectsForeignTruncatedCorruptAndInconsistentFiles) {
  Simulation sim = make_simulation();
  sim.run(300);
  const Simulation::State s = sim.state();
  const fs::path path = dir / "state.h5";
  write_state(path, s);
  const std::string bytes = slurp(path);

  // Not a dosator state: plain text, a trace, an HDF5 file of someone else's.
  spit(dir / "text.h5", "hello");
  EXPECT_THROW(read_state(dir / "text.h5"), InputError);
  Trace t;
  t.add("time", {0.0});
  write_trace(dir / "trace.h5", t);
  EXPECT_THROW(read_state(dir / "trace.h5"), InputError);
  write_hdf5_atomically(dir / "foreign.h5", [](h5::File& f) { f.set_string_attribute("format", "netcdf"); });
  EXPECT_THROW(read_state(dir / "foreign.h5"), InputError);

  // Truncated at several lengths: always an exception naming the file, never a crash.
  for (double fraction : {0.0, 0.01, 0.3, 0.5, 0.9, 0.999}) {
    spit(dir / "cut.h5",
         bytes.substr(0, static_cast<std::size_t>(fraction * static_cast<double>(bytes.size()))));
    try {
      (void)read_state(dir / "cut.h5");
      ADD_FAILURE() << "truncated to " << fraction << " was accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("cut.h5"), std::string::npos) << e.what();
    }
  }
  // Corrupted blocks: the seal (io/seal.hpp) covers every byte of the file, unused space included, so each
  // one is refused before HDF5 reads it. Never a crash or a silently different state.
  int detected = 0;
  const std::size_t blocks = 40;
  for (std::size_t k = 0; k < blocks; ++k) {
    std::string damaged = bytes;
    const std::size_t at = k * (bytes.size() - 32) / blocks;
    for (std::size_t b = 0; b < 32; ++b)
      damaged[at + b] = static_cast<char>(damaged[at + b] ^ 0x5A);
    spit(dir / "bad.h5", damaged);
    try {
      expect_same_state(s, read_state(dir / "bad.h5"));
    } catch (const InputError&) {
      ++detected;
    }
  }
  EXPECT_EQ(detected, static_cast<int>(blocks));

  // Structurally valid HDF5 but inconsistent contents: rejected before it can reach restore().
  Simulation::State broken = s;
  broken.list.partner.at(0) = static_cast<std::uint32_t>(s.particles.size());
  write_state(dir / "broken.h5", broken);
  EXPECT_THROW(read_state(dir / "broken.h5"), InputError);
  broken = s;
  broken.particles.mass.pop_back();
  write_state(dir / "broken.h5", broken);
  EXPECT_THROW(read_state(dir / "broken.h5"), InputError);
  broken = s;
  broken.wall_history.at(0).resize(s.particles.size() - 1);
  write_state(dir / "broken.h5", broken);
  EXPECT_THROW(read_state(dir / "broken.h5"), InputError);
}

// A sealed state whose list history holds a delta_max below zero (a writer's logic error: no law writes
// one) is refused naming the row: the list stores the sliding flag in that sign bit
// (core/packed_history.hpp), so reading it would turn it into a sliding contact. The file is made with the
// HDF5 library itself (one element rewritten in place) and sealed again, so only the new check can refuse it.
TEST_F(Hdf5Io, StateWithANegativeDeltaMaxIsRefusedNamingTheRow) {
  Simulation sim = make_simulation();
  sim.run(300);
  const fs::path path = dir / "state.h5";
  write_state(path, sim.state());
  ASSERT_GT(sim.state().list.history.size(), 8u);
  const hid_t f = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(f, 0);
  const hid_t d = H5Dopen2(f, "/neighbour_list/history/delta_max", H5P_DEFAULT);
  ASSERT_GE(d, 0);
  const hid_t space = H5Dget_space(d);
  const hsize_t row = 7, one = 1;
  H5Sselect_hyperslab(space, H5S_SELECT_SET, &row, nullptr, &one, nullptr);
  const hid_t mem = H5Screate_simple(1, &one, nullptr);
  const double negative = -2.5e-9;
  EXPECT_GE(H5Dwrite(d, H5T_NATIVE_DOUBLE, mem, space, H5P_DEFAULT, &negative), 0);
  H5Sclose(mem);
  H5Sclose(space);
  H5Dclose(d);
  H5Fclose(f);
  { // the old seal no longer matches: clear the user block and seal the changed content
    std::fstream block(path, std::ios::in | std::ios::out | std::ios::binary);
    const std::string zeros(seal::block_size, '\0');
    block.write(zeros.data(), static_cast<std::streamsize>(zeros.size()));
  }
  seal::seal_file(path, "state.h5");
  try {
    (void)read_state(path);
    ADD_FAILURE() << "a negative delta_max was accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("state.h5"), std::string::npos) << what;
    EXPECT_NE(what.find("delta_max[7] = -2.5000000000000001e-09 is negative"), std::string::npos) << what;
  }
}

TEST_F(Hdf5Io, WritesAreAtomic) {
  Simulation::State s;
  s.time = 1.0;
  // Into a directory that does not exist: an exception, nothing left behind.
  const fs::path missing = dir / "no_such_dir" / "state.h5";
  EXPECT_ANY_THROW(write_state(missing, s));
  EXPECT_FALSE(fs::exists(dir / "no_such_dir"));
  EXPECT_TRUE(no_temp_files(dir));

  // A failure half-way through the content: the previous file stays as it was, the temporary file is gone.
  const fs::path path = dir / "state.h5";
  write_state(path, s);
  const std::string before = slurp(path);
  EXPECT_THROW(
      write_hdf5_atomically(path,
                            [](h5::File& f) {
                              f.set_string_attribute("format", "dosator-state");
                              f.create_group("particles").write("radius", std::vector<double>(1000, 1.0));
                              throw std::runtime_error("disk full (simulated)");
                            }),
      std::runtime_error);
  EXPECT_EQ(slurp(path), before);
  EXPECT_TRUE(no_temp_files(dir));
  EXPECT_EQ(read_state(path).time, 1.0);

  // An HDF5-level failure (writing a dataset twice) also leaves the destination untouched.
  EXPECT_THROW(write_hdf5_atomically(path,
                                     [](h5::File& f) {
                                       f.write("x", std::vector<double>{1.0});
                                       f.write("x", std::vector<double>{2.0});
                                     }),
               h5::Error);
  EXPECT_EQ(slurp(path), before);
  EXPECT_TRUE(no_temp_files(dir));
}

// The neighbour list's reach (a Hertz cohesion range) is stored exactly, and only when it is not 0, so that
// the files of runs without a range keep their layout; a file without it reads as 0.
TEST_F(Hdf5Io, ListReachIsStoredOnlyWhenSet) {
  Simulation::State s = make_simulation().state();
  write_state(dir / "plain.h5", s);
  s.list.reach = 2.5e-6;
  write_state(dir / "ranged.h5", s);
  EXPECT_EQ(read_state(dir / "plain.h5").list.reach, 0.0);
  EXPECT_EQ(read_state(dir / "ranged.h5").list.reach, 2.5e-6);
  EXPECT_FALSE(h5::File::open(dir / "plain.h5").open_group("neighbour_list").has_attribute("reach"));
  EXPECT_TRUE(h5::File::open(dir / "ranged.h5").open_group("neighbour_list").has_attribute("reach"));
}
