// The bed file (process/bed_file.hpp): every attribute round-trips under its name on disk, a missing one
// is named, what is not a bed (no floor, two walls, a non-positive box) is refused, and `dosator bed`'s
// attributes are the ones it always wrote.
#include "dosator/error.hpp"
#include "dosator/io/state_file.hpp"
#include "dosator/process/bed.hpp"
#include "dosator/process/bed_file.hpp"
#include "dosator/version.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <map>
#include <string>

namespace fs = std::filesystem;
using namespace dosator;

namespace {

class BedFileTest : public test::ScratchDirTest {};

using test::small_bed;
using test::thrown;

// small_bed()'s particles made again of `density` (masses and inverses as Particles::add computes them).
Simulation::State made_of(Simulation::State s, double density) {
  const Particles& p = s.particles;
  Particles q;
  for (std::size_t i = 0; i < p.size(); ++i)
    q.add(p.position[i], p.radius[i], density, p.material[i], p.velocity[i], p.angular_velocity[i]);
  q.force = p.force;
  q.torque = p.torque;
  q.id = p.id;
  q.next_id = p.next_id;
  s.particles = std::move(q);
  return s;
}

// Every field set, numbers that a short decimal would not round-trip.
BedFile full_bed_file() {
  BedFile b;
  b.state = made_of(small_bed().state(), 1539.0 + 1.0 / 7.0);
  b.box_x = 1.5e-3 + 0x1p-60;
  b.box_y = 1.5e-3 - 0x1p-61;
  b.bed_height = 1.0e-3 / 3.0;
  b.density = 1539.0 + 1.0 / 7.0;
  b.model = "luding";
  b.kind = "bed";
  b.config = "model = \"luding\"\n[bed]\nheight = 1e-3\n";
  b.source = "/data/in.data";
  b.stepped_from = "/beds/a.h5";
  b.step_overrides = "# --set luding.mu_d=0.24\n";
  b.seed = 9007199254740991ULL; // 2^53 - 1: stored as a double, still exact
  b.settling_velocity = 0.8 + 1e-17;
  b.bulk_density = 850.0 / 3.0;
  b.solid_fraction = 0.55 + 1.0 / 3e9;
  b.dt = 1e-7 / 3.0;
  b.other_text["note"] = "kept";
  b.other_numbers["temperature"] = 293.15;
  return b;
}

bool same_bits(double a, double b) {
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// A state file with these number attributes and model = luding (write_state, not the bed-file writer).
void write_raw(const fs::path& p, const Simulation::State& s, const std::map<std::string, double>& numbers) {
  write_state(p, s, {{"model", "luding"}}, numbers);
}

const std::map<std::string, double> kRequired = {
    {"box_x", 1.5e-3}, {"box_y", 1.5e-3}, {"bed_height", 1e-3}, {"density", 1539.0}};

} // namespace

TEST_F(BedFileTest, EveryAttributeRoundTripsBitwise) {
  const BedFile b = full_bed_file();
  write_bed_file(dir / "bed.h5", b);
  const BedFile r = read_bed_file(dir / "bed.h5");
  EXPECT_TRUE(same_bits(r.box_x, b.box_x));
  EXPECT_TRUE(same_bits(r.box_y, b.box_y));
  EXPECT_TRUE(same_bits(r.bed_height, b.bed_height));
  EXPECT_TRUE(same_bits(r.density, b.density));
  EXPECT_EQ(r.model, b.model);
  EXPECT_EQ(r.kind, b.kind);
  EXPECT_EQ(r.config, b.config);
  EXPECT_EQ(r.source, b.source);
  EXPECT_EQ(r.stepped_from, b.stepped_from);
  EXPECT_EQ(r.step_overrides, b.step_overrides);
  EXPECT_EQ(r.seed, b.seed);
  EXPECT_TRUE(same_bits(*r.settling_velocity, *b.settling_velocity));
  EXPECT_TRUE(same_bits(*r.bulk_density, *b.bulk_density));
  EXPECT_TRUE(same_bits(*r.solid_fraction, *b.solid_fraction));
  EXPECT_TRUE(same_bits(*r.dt, *b.dt));
  EXPECT_EQ(r.other_text, b.other_text);
  EXPECT_EQ(r.other_numbers, b.other_numbers);
  EXPECT_EQ(r.program_version, std::string(version));
  ASSERT_EQ(r.state.particles.size(), b.state.particles.size());
  EXPECT_EQ(0, std::memcmp(r.state.particles.position.data(), b.state.particles.position.data(),
                           b.state.particles.size() * sizeof(Vec3)));
  EXPECT_EQ(r.state.wall_history.size(), 1U);

  // On disk: the names docs/file-formats.md lists, as plain state-file attributes.
  std::map<std::string, std::string> text;
  std::map<std::string, double> numbers;
  (void)read_state(dir / "bed.h5", &text, &numbers);
  EXPECT_EQ(text, (std::map<std::string, std::string>{{"config", *b.config},
                                                      {"kind", "bed"},
                                                      {"model", "luding"},
                                                      {"note", "kept"},
                                                      {"program_version", std::string(version)},
                                                      {"source", *b.source},
                                                      {"step_overrides", *b.step_overrides},
                                                      {"stepped_from", *b.stepped_from}}));
  EXPECT_EQ(numbers, (std::map<std::string, double>{{"bed_height", b.bed_height},
                                                    {"box_x", b.box_x},
                                                    {"box_y", b.box_y},
                                                    {"bulk_density", *b.bulk_density},
                                                    {"density", b.density},
                                                    {"dt", *b.dt},
                                                    {"seed", 9007199254740991.0},
                                                    {"settling_velocity", *b.settling_velocity},
                                                    {"solid_fraction", *b.solid_fraction},
                                                    {"temperature", 293.15}}));
}

TEST_F(BedFileTest, OptionalAttributesStayAbsent) {
  write_raw(dir / "bed.h5", small_bed().state(), kRequired);
  const BedFile r = read_bed_file(dir / "bed.h5");
  EXPECT_EQ(r.box_x, 1.5e-3);
  EXPECT_EQ(r.bed_height, 1e-3);
  EXPECT_EQ(r.model, "luding");
  EXPECT_FALSE(r.kind || r.config || r.source || r.stepped_from || r.step_overrides);
  EXPECT_FALSE(r.seed || r.settling_velocity || r.bulk_density || r.solid_fraction || r.dt);
  EXPECT_TRUE(r.other_text.empty());
  EXPECT_TRUE(r.other_numbers.empty());
  write_bed_file(dir / "again.h5", r);
  std::map<std::string, std::string> text;
  std::map<std::string, double> numbers;
  (void)read_state(dir / "again.h5", &text, &numbers);
  EXPECT_EQ(numbers, kRequired);
  EXPECT_EQ(text.size(), 2U); // model, program_version
}

// The attributes `dosator bed` has always written (names and values), so that old beds and new ones agree.
TEST_F(BedFileTest, MakeBedFileHasTheBedCommandsAttributes) {
  BedConfig c;
  c.toml_text = "seed = 7\n";
  c.seed = 7;
  c.material.density = 1500.0;
  BedReport report;
  report.bulk_density = 800.0;
  report.solid_fraction = 0.53;
  write_bed_file(dir / "bed.h5", make_bed_file(c, report, small_bed().state()));
  std::map<std::string, std::string> text;
  std::map<std::string, double> numbers;
  (void)read_state(dir / "bed.h5", &text, &numbers);
  EXPECT_EQ(text, (std::map<std::string, std::string>{{"config", "seed = 7\n"},
                                                      {"kind", "bed"},
                                                      {"model", "luding"},
                                                      {"program_version", std::string(version)}}));
  EXPECT_EQ(numbers, (std::map<std::string, double>{{"bed_height", c.height},
                                                    {"box_x", c.box_x},
                                                    {"box_y", c.box_y},
                                                    {"bulk_density", 800.0},
                                                    {"density", 1500.0},
                                                    {"dt", c.dt},
                                                    {"seed", 7.0},
                                                    {"settling_velocity", c.settling_velocity},
                                                    {"solid_fraction", 0.53}}));
}

TEST_F(BedFileTest, MissingAttributeIsNamedWithTheFile) {
  for (const auto& [name, value] : kRequired) {
    std::map<std::string, double> numbers = kRequired;
    numbers.erase(name);
    const fs::path p = dir / ("no_" + name + ".h5");
    write_raw(p, small_bed().state(), numbers);
    const std::string msg = thrown([&] { (void)read_bed_file(p); });
    EXPECT_EQ(msg, p.string() + ": not a dosator bed (attribute '" + name + "' is missing)");
  }
}

TEST_F(BedFileTest, TwoWallsAreRefused) {
  Simulation::State s = small_bed().state();
  s.wall_history.push_back(s.wall_history.front()); // e.g. a dosing checkpoint: floor and tube
  write_raw(dir / "two.h5", s, kRequired);
  const std::string msg = thrown([&] { (void)read_bed_file(dir / "two.h5"); });
  EXPECT_NE(msg.find((dir / "two.h5").string() + ": a bed has exactly one wall (the floor); this file has 2"),
            std::string::npos)
      << msg;
  BedFile b = full_bed_file();
  b.state = s;
  EXPECT_NE(thrown([&] { write_bed_file(dir / "out.h5", b); }).find("exactly one wall"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir / "out.h5"));
}

TEST_F(BedFileTest, BadValuesAreNamed) {
  std::map<std::string, double> numbers = kRequired;
  numbers["box_y"] = -1.5e-3;
  write_raw(dir / "neg.h5", small_bed().state(), numbers);
  EXPECT_EQ(thrown([&] { (void)read_bed_file(dir / "neg.h5"); }),
            (dir / "neg.h5").string() + ": attribute 'box_y' = -0.0015 must be positive");
  numbers = kRequired;
  numbers["seed"] = 2.5;
  write_raw(dir / "seed.h5", small_bed().state(), numbers);
  EXPECT_EQ(thrown([&] { (void)read_bed_file(dir / "seed.h5"); }),
            (dir / "seed.h5").string() + ": attribute 'seed' = 2.5 is not a non-negative integer");
  // Not a state file at all: read_state's own message.
  test::spit(dir / "text.h5", "not hdf5");
  EXPECT_NE(thrown([&] { (void)read_bed_file(dir / "text.h5"); }).find((dir / "text.h5").string()),
            std::string::npos);
}

// Semantic checks (io/state_checks.hpp) after the seal: a bed whose particles no simulation could have made
// is refused, naming the file, the field, the index, the id and the value. Each case changes one particle
// of a consistent bed (small_bed: 147 particles of the default density 1539 kg/m^3 in a 1.5 mm box).
TEST_F(BedFileTest, ImpossibleParticlesAreRefusedByName) {
  const Simulation::State good = small_bed().state();
  const std::size_t k = 17; // any particle
  const std::string id = std::to_string(good.particles.id[k]);
  const std::map<std::string, double> numbers = kRequired;
  auto refused = [&](const std::function<void(Particles&)>& change,
                     std::map<std::string, std::string> text = {}) {
    Simulation::State s = good;
    change(s.particles);
    text["model"] = "luding";
    write_state(dir / "bad.h5", s, text, numbers);
    return thrown([&] { (void)read_bed_file(dir / "bad.h5"); });
  };
  const std::string at = (dir / "bad.h5").string() + ": /particles/";
  auto expect_named = [&](const std::string& msg, const std::string& field, const std::string& why) {
    EXPECT_EQ(msg.rfind(at + field + "[" + std::to_string(k) + "] (id " + id + ") = ", 0), 0u) << msg;
    EXPECT_NE(msg.find(why), std::string::npos) << msg;
  };
  EXPECT_EQ(refused([](Particles&) {}), "(no InputError)"); // the unchanged bed is fine
  expect_named(refused([&](Particles& p) { p.position[k].x = std::nan(""); }), "position", "not finite");
  expect_named(refused([&](Particles& p) { p.position[k].y = 2.0; }), "position", "outside the periodic box");
  expect_named(refused([&](Particles& p) { p.position[k].x = -0.5e-3; }), "position",
               "outside the periodic box");
  expect_named(refused([&](Particles& p) { p.position[k].z = 0.0; }), "position", "at or below the floor");
  // A bed of `dosator bed` (kind "bed", a config, not imported or stepped) was trimmed at its height ...
  const std::map<std::string, std::string> made = {{"kind", "bed"}, {"config", "seed = 1\n"}};
  expect_named(refused([&](Particles& p) { p.position[k].z = 1.01e-3; }, made), "position",
               "above the bed height");
  // ... an imported one need not be.
  EXPECT_EQ(
      refused([&](Particles& p) { p.position[k].z = 1.01e-3; }, {{"kind", "bed"}, {"source", "/a.data"}}),
      "(no InputError)");
  expect_named(refused([&](Particles& p) { p.radius[k] = -p.radius[k]; }), "radius", "not positive");
  expect_named(refused([&](Particles& p) { p.mass[k] = 0.0; }), "mass", "not positive");
  // A mass of another density: 1e-9 relative is far outside 1e-12.
  expect_named(refused([&](Particles& p) { p.mass[k] *= 1.0 + 1e-9; }), "mass",
               "not density x 4/3 pi radius^3");
  expect_named(refused([&](Particles& p) { p.inverse_mass[k] *= 2.0; }), "inverse_mass", "1 / mass");
  expect_named(refused([&](Particles& p) { p.inverse_inertia[k] = 0.0; }), "inverse_inertia", "2/5");
  expect_named(refused([&](Particles& p) { p.material[k] = 1; }), "material", "undefined");
  expect_named(refused([&](Particles& p) { p.velocity[k].z = INFINITY; }), "velocity", "not finite");
  const std::string next = std::to_string(good.particles.next_id);
  EXPECT_EQ(refused([&](Particles& p) { p.id[k] = p.next_id; }), at + "id[" + std::to_string(k) + "] (id " +
                                                                     next + ") = " + next +
                                                                     ": not below next_id = " + next);
  // Two particles of one id: the later index is named.
  Simulation::State twice = good;
  twice.particles.id[k] = twice.particles.id[3];
  write_state(dir / "twice.h5", twice, {{"model", "luding"}}, numbers);
  EXPECT_EQ(thrown([&] { (void)read_bed_file(dir / "twice.h5"); }),
            (dir / "twice.h5").string() + ": /particles/id[" + std::to_string(k) + "] (id " +
                std::to_string(good.particles.id[3]) + ") = " + std::to_string(good.particles.id[3]) +
                ": repeated (also particle 3)");
}

// A fixed particle (inverse mass and inertia 0, Particles::add) is a valid particle of a bed.
TEST_F(BedFileTest, FixedParticlesPassTheChecks) {
  Simulation::State s = small_bed().state();
  s.particles.inverse_mass[5] = 0.0;
  s.particles.inverse_inertia[5] = 0.0;
  write_state(dir / "fixed.h5", s, {{"model", "luding"}}, kRequired);
  EXPECT_EQ(thrown([&] { (void)read_bed_file(dir / "fixed.h5"); }), "(no InputError)");
  s.particles.inverse_inertia[5] = 1.0; // but not half fixed
  write_state(dir / "fixed.h5", s, {{"model", "luding"}}, kRequired);
  EXPECT_NE(thrown([&] { (void)read_bed_file(dir / "fixed.h5"); }).find("inverse_inertia[5]"),
            std::string::npos);
}
