#include "dosator/error.hpp"
#include "dosator/io/liggghts_io.hpp"
#include "dosator/io/state_file.hpp"
#include "dosator/process/bed.hpp"
#include "dosator/process/bed_file.hpp"
#include "dosator/process/liggghts_bed.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <map>
#include <numbers>
#include <sstream>

namespace fs = std::filesystem;
using namespace dosator;

namespace {

class LiggghtsIo : public test::ScratchDirTest {};

using test::no_temp_files;
using test::spit;

using test::small_bed;
using test::thrown;

const char* const good_header = "LIGGGHTS data file\n"
                                "\n"
                                "2 atoms\n"
                                "1 atom types\n"
                                "0 1.5e-3 xlo xhi\n"
                                "0 1.5e-3 ylo yhi\n"
                                "0 2e-3 zlo zhi\n"
                                "\n";

} // namespace

TEST_F(LiggghtsIo, RoundTripIsExact) {
  const Simulation sim = small_bed();
  const Simulation::State s = sim.state();
  const LiggghtsData d = bed_to_liggghts(s, 1.5e-3, 1.5e-3, 1539.0, "round trip");
  const fs::path data = dir / "bed.data";
  write_liggghts_data(data, d);
  EXPECT_TRUE(no_temp_files(dir));
  const LiggghtsData back = read_liggghts_data(data);
  EXPECT_EQ(back.title, "round trip");
  EXPECT_TRUE(back.has_velocities);
  ASSERT_EQ(back.atoms.size(), d.atoms.size());
  for (int a = 0; a < 3; ++a) {
    EXPECT_EQ(back.lo[a], d.lo[a]);
    EXPECT_EQ(back.hi[a], d.hi[a]);
  }
  for (std::size_t k = 0; k < d.atoms.size(); ++k) {
    EXPECT_EQ(back.atoms[k].id, d.atoms[k].id);
    EXPECT_EQ(back.atoms[k].diameter, d.atoms[k].diameter);
    EXPECT_EQ(back.atoms[k].density, d.atoms[k].density);
    EXPECT_TRUE(back.atoms[k].position == d.atoms[k].position);
    EXPECT_TRUE(back.atoms[k].velocity == d.atoms[k].velocity);
    EXPECT_TRUE(back.atoms[k].angular_velocity == d.atoms[k].angular_velocity);
  }

  // Data file -> bed: the same particles (by id), bit for bit, and a bed file the rest of the program reads.
  ImportOptions o;
  o.source = data.string();
  const ImportedBed b = liggghts_to_bed(back, o);
  const fs::path h5 = dir / "bed.h5";
  write_bed_file(h5, b.bed);
  const BedFile read = read_bed_file(h5);
  const Simulation::State& r = read.state;
  EXPECT_EQ(read.box_x, 1.5e-3);
  EXPECT_EQ(read.box_y, 1.5e-3);
  EXPECT_EQ(read.density, 1539.0);
  EXPECT_GT(read.bed_height, 0.0);
  EXPECT_EQ(read.kind, "bed");
  EXPECT_EQ(read.source, fs::absolute(data).string());
  ASSERT_TRUE(read.solid_fraction.has_value());
  EXPECT_GT(*read.solid_fraction, 0.0);
  ASSERT_EQ(r.particles.size(), s.particles.size());
  EXPECT_EQ(r.wall_history.size(), 1U);
  std::map<std::uint64_t, std::size_t> by_id;
  for (std::size_t i = 0; i < s.particles.size(); ++i)
    by_id[s.particles.id[i]] = i;
  for (std::size_t k = 0; k < r.particles.size(); ++k) {
    const std::size_t i = by_id.at(r.particles.id[k]);
    EXPECT_TRUE(r.particles.position[k] == s.particles.position[i]) << "id " << r.particles.id[k];
    EXPECT_EQ(r.particles.radius[k], s.particles.radius[i]);
    EXPECT_EQ(r.particles.mass[k], s.particles.mass[i]);
    EXPECT_TRUE(r.particles.velocity[k] == s.particles.velocity[i]);
    EXPECT_TRUE(r.particles.angular_velocity[k] == s.particles.angular_velocity[i]);
  }
  EXPECT_EQ(r.particles.next_id, s.particles.next_id);

  // And back out again: the same data file.
  const LiggghtsData again = bed_to_liggghts(read, "round trip");
  const fs::path data2 = dir / "bed2.data";
  write_liggghts_data(data2, again);
  std::ifstream a(data), c(data2);
  std::stringstream sa, sc;
  sa << a.rdbuf();
  sc << c.rdbuf();
  EXPECT_EQ(sa.str(), sc.str());
}

TEST_F(LiggghtsIo, ReadsCommentsImageFlagsAndNoVelocities) {
  const fs::path p = dir / "a.data";
  spit(p, "title line: 5 atoms (ignored)\n"
          "# a comment\n"
          "2 atoms   # two\n"
          "0 bonds\n"
          "3 atom types\n"
          "-1e-3 0.5e-3 xlo xhi\n"
          "0 1.5e-3 ylo yhi\n"
          "0 2e-3 zlo zhi\n"
          "\n"
          "Atoms # granular\n"
          "\n"
          "7 2 2e-4 1539 -0.5e-3 0.1e-3 0.1e-3 0 0 0\n"
          "\t3 1 1.6e-4 1539 +0.4e-3 0.7e-3 1e-3 -1 2 0  \r\n");
  const LiggghtsData d = read_liggghts_data(p);
  ASSERT_EQ(d.atoms.size(), 2U);
  EXPECT_EQ(d.atom_types, 3);
  EXPECT_FALSE(d.has_velocities);
  EXPECT_EQ(d.atoms[0].id, 7);
  EXPECT_EQ(d.atoms[0].type, 2);
  EXPECT_EQ(d.atoms[1].position.x, 0.4e-3);
  EXPECT_EQ(d.atoms[1].line, 13);
  // The box is shifted to start at 0; positions wrap into it.
  ImportOptions o;
  o.source = p.string();
  o.bed_height = 1.2e-3;
  const ImportedBed b = liggghts_to_bed(d, o);
  EXPECT_EQ(b.bed.box_x, 1.5e-3);
  EXPECT_EQ(b.bed.bed_height, 1.2e-3);
  EXPECT_FALSE(b.notes.empty()); // several types, no velocities
  const Particles& imported = b.bed.state.particles;
  for (std::size_t i = 0; i < imported.size(); ++i) {
    EXPECT_GE(imported.position[i].x, 0.0);
    EXPECT_LT(imported.position[i].x, 1.5e-3);
    if (imported.id[i] == 6) {
      EXPECT_NEAR(imported.position[i].x, 0.5e-3, 1e-15);
    }
  }
}

TEST_F(LiggghtsIo, MalformedInputNamesFileAndLine) {
  struct Case {
    std::string text, expected;
  };
  const std::string h = good_header;
  const std::string atoms = "Atoms\n\n1 1 2e-4 1539 1e-4 1e-4 1e-4\n2 1 2e-4 1539 5e-4 5e-4 1e-4\n";
  const std::vector<Case> cases = {
      {"", "the file is empty"},
      {"title\n\n", "no 'N atoms' header line"},
      {"title\n2 atoms\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n", "no Atoms section"},
      {"title\nfive atoms\n", ":2: the atom count 'five' is not an integer"},
      {"title\n0 atoms\n", ":2: the atom count must be at least 1"},
      {"title\n2 atoms\n1 0 xlo xhi\n", ":3: xhi must be greater than xlo"},
      {"title\n2 atoms\n0 1 0 0 0 0 xy xz yz\n", "unrecognised header line"},
      {"title\n2 atoms\n0 1 0 xy xz yz\n", ":3: triclinic boxes"},
      {"title\n2 atoms\n4 bonds\n", ":3: 'bonds' are not supported"},
      {"title\n2 atoms\nhello world\n", ":3: unrecognised header line 'hello world'"},
      {"title\n2 atoms\n0 1 xlo xhi\n0 1 ylo yhi\nAtoms\n", ":5: the header has no 'zlo zhi' line"},
      {h + "Masses\n\n1 1.0\n", ":9: section 'Masses' is not supported"},
      {h + "Velocities\n\n1 0 0 0 0 0 0\n", ":9: the Velocities section must come after the Atoms section"},
      {h + "Atoms\n\n1 1 2e-4 1539 1e-4 1e-4 1e-4\n", ":9: Atoms section has 1 of 2 lines (the file ends)"},
      {h + "Atoms\n\n1 1 2e-4 1539 1e-4 1e-4 1e-4\nVelocities\n",
       ":12: Atoms section ends after 1 of 2 lines"},
      {h + "Atoms\n\n1 1 2e-4 1539 1e-4 1e-4\n", ":11: Atoms: expected 7 values"},
      {h + "Atoms\n\n1 1 abc 1539 1e-4 1e-4 1e-4\n", ":11: diameter 'abc' is not a number"},
      {h + "Atoms\n\n1 1 -2e-4 1539 1e-4 1e-4 1e-4\n", ":11: diameter -2e-4 must be positive"},
      {h + "Atoms\n\n1 1 2e-4 0 1e-4 1e-4 1e-4\n", ":11: density 0 must be positive"},
      {h + "Atoms\n\n1 1 2e-4 1539 nan 1e-4 1e-4\n", ":11: x 'nan' is not finite"},
      {h + "Atoms\n\n1 1 2e-4 1539 1e-4 1e-4 1e-4x\n", ":11: z '1e-4x' is not a number"},
      {h + "Atoms\n\n1.5 1 2e-4 1539 1e-4 1e-4 1e-4\n", ":11: atom id '1.5' is not an integer"},
      {h + "Atoms\n\n0 1 2e-4 1539 1e-4 1e-4 1e-4\n", ":11: atom id 0 must be positive"},
      {h + "Atoms\n\n1 2 2e-4 1539 1e-4 1e-4 1e-4\n", ":11: atom type 2 is outside 1 .. 1"},
      {h + "Atoms\n\n1 1 2e-4 1539 1e-4 1e-4 1e-4 0 0\n", ":11: Atoms: expected 7 values"},
      {h + "Atoms\n\n1 1 2e-4 1539 1e-4 1e-4 1e-4 0 0 z\n", ":11: image flag 'z' is not an integer"},
      {h + "Atoms\n\n1 1 2e-4 1539 1e-4 1e-4 1e-4\n1 1 2e-4 1539 5e-4 5e-4 1e-4\n",
       ":12: atom id 1 appears twice (first on line 11)"},
      {h + atoms + "Atoms\n", ":13: a second Atoms section"},
      {h + atoms + "\n1 2 3\n", ":14: expected a section name"},
      {h + atoms + "Velocities\n\n1 0 0 0 0 0 0\n3 0 0 0 0 0 0\n",
       ":16: atom id 3 is not in the Atoms section"},
      {h + atoms + "Velocities\n\n1 0 0 0 0 0 0\n1 0 0 0 0 0 0\n",
       ":16: atom id 1 has a second velocity (first on line 15)"},
      {h + atoms + "Velocities\n\n1 0 0 0 0 0\n", ":15: Velocities: expected 7 values"},
      {h + atoms + "Velocities\n\n1 0 0 0 0 0 inf\n", ":15: wz 'inf' is not finite"},
  };
  const fs::path p = dir / "bad.data";
  for (const Case& c : cases) {
    spit(p, c.text);
    const std::string msg = thrown([&] { (void)read_liggghts_data(p); });
    EXPECT_NE(msg.find(p.string()), std::string::npos) << "names the file: " << msg;
    EXPECT_NE(msg.find(c.expected), std::string::npos) << "expected '" << c.expected << "' in: " << msg;
  }
  EXPECT_NE(thrown([&] { (void)read_liggghts_data(dir / "missing.data"); }).find("cannot open"),
            std::string::npos);
}

TEST_F(LiggghtsIo, ImportRefusesWhatABedCannotHold) {
  const fs::path p = dir / "b.data";
  const std::string h = good_header;
  ImportOptions o;
  o.source = p.string();
  // Mixed densities: refused, with the way out; accepted with one density for all.
  spit(p, h + "Atoms\n\n1 1 2e-4 1539 1e-4 1e-4 1e-4\n2 1 2e-4 1600 5e-4 5e-4 1e-4\n");
  const LiggghtsData mixed = read_liggghts_data(p);
  const std::string msg = thrown([&] { (void)liggghts_to_bed(mixed, o); });
  EXPECT_NE(msg.find(":12: atom 2 has density 1600"), std::string::npos) << msg;
  EXPECT_NE(msg.find("--density"), std::string::npos) << msg;
  ImportOptions with_density = o;
  with_density.density = 1500.0;
  const ImportedBed b = liggghts_to_bed(mixed, with_density);
  EXPECT_EQ(b.bed.density, 1500.0);
  EXPECT_DOUBLE_EQ(b.bed.state.particles.mass[0], 1500.0 * 4.0 / 3.0 * std::numbers::pi * 1e-12);
  with_density.density = -1.0;
  EXPECT_NE(thrown([&] { (void)liggghts_to_bed(mixed, with_density); }).find("--density"), std::string::npos);
  // A centre at or below the floor.
  spit(p, h + "Atoms\n\n1 1 2e-4 1539 1e-4 1e-4 1e-4\n2 1 2e-4 1539 5e-4 5e-4 -1e-5\n");
  EXPECT_NE(thrown([&] {
              (void)liggghts_to_bed(read_liggghts_data(p), o);
            }).find(":12: atom 2 has its centre at z"),
            std::string::npos);
  // A box too small for the periodic neighbour search: the engine's message, prefixed with the file.
  spit(p,
       "t\n2 atoms\n0 4e-4 xlo xhi\n0 1.5e-3 ylo yhi\n0 2e-3 zlo zhi\nAtoms\n\n1 1 2e-4 1539 1e-4 1e-4 1e-4\n"
       "2 1 2e-4 1539 3e-4 5e-4 1e-4\n");
  const std::string small = thrown([&] { (void)liggghts_to_bed(read_liggghts_data(p), o); });
  EXPECT_EQ(small.rfind(p.string() + ": box: periodic axis x", 0), 0U) << small;
  // Beds with what a data file cannot say.
  Simulation sim = small_bed();
  Simulation::State s = sim.state();
  s.particles.material[3] = 1;
  EXPECT_NE(thrown([&] { (void)bed_to_liggghts(s, 1.5e-3, 1.5e-3, 1539, "t"); }).find("has material 1"),
            std::string::npos);
  s.particles.material[3] = 0;
  s.particles.inverse_mass[5] = 0;
  EXPECT_NE(thrown([&] { (void)bed_to_liggghts(s, 1.5e-3, 1.5e-3, 1539, "t"); }).find("fixed in space"),
            std::string::npos);
}

TEST_F(LiggghtsIo, ExportWrapsPositionsIntoTheBox) {
  Simulation sim = small_bed();
  Simulation::State s = sim.state();
  s.particles.position[0].x = -1e-5;
  s.particles.position[1].y = 1.5e-3 + 2e-5;
  const LiggghtsData d = bed_to_liggghts(s, 1.5e-3, 1.5e-3, 1539, "t");
  for (const LiggghtsAtom& a : d.atoms) {
    EXPECT_GE(a.position.x, 0.0);
    EXPECT_LT(a.position.x, 1.5e-3);
    EXPECT_GE(a.position.y, 0.0);
    EXPECT_LT(a.position.y, 1.5e-3);
    EXPECT_GT(d.hi.z, a.position.z + 0.5 * a.diameter);
  }
  EXPECT_EQ(d.lo.z, 0.0);
}

// Issue 14: an atom count the file cannot hold is refused with the file and the count before memory for it
// is reserved (std::bad_alloc without a file name before).
TEST_F(LiggghtsIo, AtomCountBeyondTheFileSizeIsRefused) {
  const fs::path p = dir / "huge.data";
  spit(p, "title\n\n4000000000 atoms\n1 atom types\n0 1 xlo xhi\n0 1 ylo yhi\n0 1 zlo zhi\n\nAtoms\n\n"
          "1 1 2e-4 1539 1e-4 1e-4 1e-4\n");
  const std::string msg = thrown([&] { (void)read_liggghts_data(p); });
  EXPECT_NE(msg.find(p.string() + ":3:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("4000000000 atoms"), std::string::npos) << msg;
  // The bound is the file's size: 2 atoms in a file of that size are still read.
  spit(p, std::string(good_header) + "Atoms\n\n1 1 2e-4 1539 1e-4 1e-4 1e-4\n2 1 2e-4 1539 5e-4 5e-4 1e-4\n");
  EXPECT_EQ(read_liggghts_data(p).atoms.size(), 2U);
}

// Issue 14: a directory or a FIFO given as the data file is refused by name, without blocking on the FIFO.
TEST_F(LiggghtsIo, ADataFileThatIsNotARegularFileIsRefused) {
  EXPECT_NE(thrown([&] { (void)read_liggghts_data(dir); }).find("is a directory"), std::string::npos);
  const fs::path fifo = dir / "pipe.data";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string msg = thrown([&] { (void)read_liggghts_data(fifo); });
  EXPECT_NE(msg.find(fifo.string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("FIFO"), std::string::npos) << msg;
}

// Issue 14: LIGGGHTS writes densities computed from mass and volume, 1539 and 1539.0000000000002 for one
// material (1 ulp apart). Within 1e-12 relative they are one density, the first atom's; a real difference
// (1539 vs 1539.001, 6.5e-7 relative) is still refused.
TEST_F(LiggghtsIo, DensitiesEqualWithin1e12RelativeAreOneDensity) {
  const fs::path p = dir / "ulp.data";
  ImportOptions o;
  o.source = p.string();
  spit(p, std::string(good_header) +
              "Atoms\n\n1 1 2e-4 1539 1e-4 1e-4 1e-4\n2 1 2e-4 1539.0000000000002 5e-4 5e-4 1e-4\n");
  const LiggghtsData d = read_liggghts_data(p);
  ASSERT_NE(d.atoms[0].density, d.atoms[1].density); // the file's two values are different doubles
  const ImportedBed b = liggghts_to_bed(d, o);
  EXPECT_EQ(b.bed.density, 1539.0);
  spit(p, std::string(good_header) +
              "Atoms\n\n1 1 2e-4 1539 1e-4 1e-4 1e-4\n2 1 2e-4 1539.001 5e-4 5e-4 1e-4\n");
  EXPECT_NE(
      thrown([&] { (void)liggghts_to_bed(read_liggghts_data(p), o); }).find("atom 2 has density 1539.001"),
      std::string::npos);
}
