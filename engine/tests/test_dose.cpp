// Dosing-process tests (issue 4): mass accounting, the three filling stages, 1 vs 2 threads, checkpoint and
// resume, bed round trip. They run on a reduced bed (coarse particles, small box) so each takes seconds.
#include "dosator/error.hpp"
#include "dosator/io/state_file.hpp"
#include "dosator/io/trace_file.hpp"
#include "dosator/process/bed.hpp"
#include "dosator/process/bed_file.hpp"
#include "dosator/process/dose.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <string>
#include <vector>

using namespace dosator;
namespace fs = std::filesystem;

namespace {

fs::path temp_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("dosator_test_dose_" + name + "_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

void write_text(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

// Coarse (2x thesis PSD) Luding bed, 3 x 3 mm, h = 2 mm: ~500 particles.
const char* kBed = R"(
model = "luding"
seed = 3
dt = 2.5e-7
[box]
size_x = 3.0e-3
size_y = 3.0e-3
[particles]
diameters = [200e-6, 260e-6, 320e-6, 380e-6, 440e-6]
number_fractions = [0.1, 0.2, 0.4, 0.2, 0.1]
[bed]
height = 2.0e-3
settling_velocity = 0.8
insertion_solid_fraction = 0.34
settle_rms_speed = 5e-3
)";

// d = 1.6 mm, cl = 1 mm, z_e = 0.3 mm, 5000 cph: the dip and withdrawal take ~33 ms.
const char* kRun = R"(
model = "luding"
dt = 2.5e-7
[process]
machine_speed = 5000
gap = 0.3e-3
[tube]
inner_diameter = 1.6e-3
chamber_length = 1.0e-3
wall_thickness = 0.3e-3
[output]
every = 200
)";

fs::path make_bed(const fs::path& dir, int threads) {
  write_text(dir / "bed.toml", kBed);
  BedConfig c = load_bed_config(dir / "bed.toml", {"threads=" + std::to_string(threads)});
  BedReport report;
  Simulation sim = create_bed(c, report);
  const fs::path bed = dir / "bed.h5";
  write_bed_file(bed, make_bed_file(c, report, sim.state())); // as `dosator bed` writes it
  return bed;
}

DoseConfig run_config(const fs::path& dir, std::vector<std::string> sets = {}) {
  write_text(dir / "run.toml", kRun);
  return load_dose_config(dir / "run.toml", sets);
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

} // namespace

// Mass accounting: the chamber mass is the sum of the masses of the particles whose centre is inside
// r < d/2, z_b < z < z_b + cl. Hand-placed particles inside, outside radially, below the edge and above the
// piston; the t = 0 sample must equal the hand sum exactly (same masses, one addition order).
TEST(Dose, ChamberMassCountsCentresInside) {
  const fs::path dir = temp_dir("mass");
  Material m;
  SimulationSettings s;
  s.threads = 1;
  Simulation sim = make_bed_simulation(ContactModelKind::luding, m, m, 3e-3, 3e-3, s);
  const double h = 2e-3; // bed height -> z0 = 3 mm, chamber 3 .. 4 mm, radius 0.8 mm around (1.5, 1.5) mm
  const double r = 50e-6, rho = 1539.0;
  const double mass = rho * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  struct P {
    double x, y, z;
    bool inside;
  };
  const P points[] = {{1.5e-3, 1.5e-3, 3.5e-3, true},   {2.2e-3, 1.5e-3, 3.2e-3, true},
                      {2.35e-3, 1.5e-3, 3.5e-3, false}, {1.5e-3, 1.5e-3, 2.9e-3, false},
                      {1.5e-3, 1.5e-3, 4.05e-3, false}, {1.5e-3, 0.8e-3, 3.9e-3, true},
                      {0.2e-3, 0.2e-3, 0.06e-3, false}};
  double expected = 0;
  for (const P& p : points) {
    sim.particles().add({p.x, p.y, p.z}, r, rho);
    if (p.inside) expected += mass;
  }
  sim.prepare();
  write_state(dir / "bed.h5", sim.state(), {{"model", "luding"}},
              {{"bed_height", h}, {"box_x", 3e-3}, {"box_y", 3e-3}, {"density", rho}});
  DoseConfig c = run_config(dir, {"dt=2e-8", "tube.wall_thickness=0.1e-3"}); // 100 um particles here
  c.threads = 1;
  DoseOptions o;
  std::atomic<bool> stop{true}; // stop after the first 64 steps: only the t = 0 sample matters
  o.stop = &stop;
  const DoseOutcome r0 = run_dose(c, dir / "bed.h5", dir / "trace.h5", o);
  EXPECT_TRUE(r0.interrupted);
  const Trace t = read_trace(dir / "trace.h5");
  EXPECT_EQ(t.column("t")[0], 0.0);
  EXPECT_DOUBLE_EQ(t.column("z")[0], h + 1e-3);
  EXPECT_EQ(t.column("particles_in_chamber")[0], 3.0);
  EXPECT_NEAR(t.column("mass")[0], expected, 1e-15 * expected);
  // Eq. 25: rho_rel = 4 m / (d^2 pi cl rho_p)
  EXPECT_NEAR(t.column("rho_rel")[0], 4.0 * expected / (1.6e-3 * 1.6e-3 * std::numbers::pi * 1e-3 * rho),
              1e-12);
  fs::remove_all(dir);
}

// The three filling stages of the thesis' Fig. 2 (Loidolt et al. 2017): (i) the chamber fills about
// linearly while it enters the bed, (ii) the mass grows much more slowly once the whole chamber is in the bed
// (z_rel < 1 - cl/(h - z_e)), (iii) the pressure rises steeply as the tube nears the floor. Shape
// assertions on a reduced bed (d / d_particle ~ 5, so stage (ii) still compacts: at full scale its fill
// rate is ~5x smaller, here ~2x): mass gained per unit z_rel in stage (i) >= 1.5x that of stage (ii);
// the piston pressure near the bottom >= 10x its mean in stage (i); a plug is retained after withdrawal.
TEST(Dose, ThreeFillingStages) {
  const fs::path dir = temp_dir("stages");
  const fs::path bed = make_bed(dir, 2);
  DoseConfig c = run_config(dir);
  c.threads = 2;
  const DoseOutcome r = run_dose(c, bed, dir / "trace.h5", {});
  ASSERT_FALSE(r.interrupted);
  const Trace t = read_trace(dir / "trace.h5");
  const auto& z = t.column("z_rel");
  const auto& mass = t.column("mass");
  const auto& p = t.column("pressure");
  const double h = 2e-3, ze = 0.3e-3, cl = 1e-3;
  const double stage_i_end = 1.0 - cl / (h - ze); // 0.41: the chamber is fully inside the bed below this
  std::size_t bottom = 0;
  for (std::size_t k = 0; k < z.size(); ++k)
    if (z[k] < z[bottom]) bottom = k;
  auto gain = [&](double z_hi, double z_lo) { // mass gained per unit z_rel while dipping from z_hi to z_lo
    std::size_t a = 0, b = 0;
    for (std::size_t k = 0; k <= bottom; ++k) {
      if (z[k] >= z_hi) a = k;
      if (z[k] >= z_lo) b = k;
    }
    return (mass[b] - mass[a]) / (z[a] - z[b]);
  };
  const double fill_i = gain(0.95, stage_i_end + 0.15), fill_ii = gain(stage_i_end - 0.02, 0.15);
  EXPECT_GT(fill_i, 0.0);
  EXPECT_GT(fill_i, 1.5 * std::fabs(fill_ii)) << "stage (i) " << fill_i << " kg, stage (ii) " << fill_ii;
  double p_i = 0, n_i = 0, p_iii = 0;
  for (std::size_t k = 0; k <= bottom; ++k) {
    if (z[k] < 0.95 && z[k] > stage_i_end + 0.15) {
      p_i += p[k];
      n_i += 1;
    }
    if (z[k] < 0.1) p_iii = std::max(p_iii, p[k]);
  }
  p_i /= std::max(n_i, 1.0);
  EXPECT_GT(p_iii, 10.0 * std::max(p_i, 1.0)) << "pressure stage (i) " << p_i << " Pa, near bottom " << p_iii;
  EXPECT_GT(mass.back(), 0.3 * mass[bottom]) << "no plug retained";
  EXPECT_LE(t.column("rho_rel")[bottom], 0.74) << "denser than close packing of spheres";
  fs::remove_all(dir);
}

// Thread count and checkpoints: the same run with 1 and 2 threads gives bitwise identical traces; a run
// stopped half-way (checkpoint + valid partial trace) with 2 threads and resumed with 1 gives the
// uninterrupted trace bit for bit, and the checkpoint is removed at the end.
TEST(Dose, ThreadsAndResumeAreBitwiseIdentical) {
  const fs::path dir = temp_dir("resume");
  const fs::path bed = make_bed(dir, 2);
  DoseConfig c = run_config(dir, {"process.machine_speed=10000"});
  c.threads = 1;
  run_dose(c, bed, dir / "full.h5", {});
  const Trace full = read_trace(dir / "full.h5");
  c.threads = 2;
  run_dose(c, bed, dir / "full2.h5", {});
  const Trace full2 = read_trace(dir / "full2.h5");
  for (const std::string& name : full.names)
    EXPECT_TRUE(same_bits(full.column(name), full2.column(name))) << name << " differs for 1 and 2 threads";

  std::atomic<bool> stop{false};
  DoseOptions o;
  o.stop = &stop;
  o.progress_seconds = 0.0;
  const double half = 0.5 * full.column("t").back();
  o.progress = [&](const DoseProgress& p) {
    if (p.time > half) stop = true;
  };
  const DoseOutcome first = run_dose(c, bed, dir / "part.h5", o);
  ASSERT_TRUE(first.interrupted);
  ASSERT_TRUE(fs::exists(dir / "part.h5.checkpoint.h5"));
  const Trace partial = read_trace(dir / "part.h5"); // valid partial trace, marked as one
  EXPECT_EQ(partial.number_attributes.at("partial"), 1.0);
  EXPECT_EQ(full.number_attributes.count("partial"), 0u);
  EXPECT_LT(partial.column("t").size(), full.column("t").size());
  EXPECT_GT(partial.column("t").size(), 1u);
  DoseOptions again;
  again.resume = true;
  c.threads = 1; // a different thread count on resume must not matter either
  const DoseOutcome second = run_dose(c, bed, dir / "part.h5", again);
  ASSERT_FALSE(second.interrupted);
  const Trace resumed = read_trace(dir / "part.h5");
  EXPECT_EQ(resumed.number_attributes.count("partial"), 0u);
  for (const std::string& name : full.names)
    EXPECT_TRUE(same_bits(full.column(name), resumed.column(name))) << name << " differs after resume";
  EXPECT_FALSE(fs::exists(dir / "part.h5.checkpoint.h5"));
  fs::remove_all(dir);
}

// Bed round trip: what `dosator bed` writes reads back bitwise (positions, velocities, history), and the
// bed has its requested height (no centre above h) and a plausible solid fraction (0.45 .. 0.62).
TEST(Dose, BedRoundTripAndTrim) {
  const fs::path dir = temp_dir("bed");
  write_text(dir / "bed.toml", kBed);
  BedConfig c = load_bed_config(dir / "bed.toml", {"threads=1"});
  BedReport report;
  Simulation sim = create_bed(c, report);
  for (const Vec3& x : sim.particles().position)
    EXPECT_LE(x.z, c.height);
  EXPECT_GT(report.solid_fraction, 0.45);
  EXPECT_LT(report.solid_fraction, 0.62);
  EXPECT_GT(report.kept, 300u);
  write_state(dir / "bed.h5", sim.state(), {}, {{"bed_height", c.height}});
  const Simulation::State back = read_state(dir / "bed.h5");
  const Simulation::State now = sim.state();
  ASSERT_EQ(back.particles.size(), now.particles.size());
  EXPECT_EQ(0, std::memcmp(back.particles.position.data(), now.particles.position.data(),
                           now.particles.size() * sizeof(Vec3)));
  EXPECT_EQ(0, std::memcmp(back.particles.velocity.data(), now.particles.velocity.data(),
                           now.particles.size() * sizeof(Vec3)));
  ASSERT_EQ(back.list.history.size(), now.list.history.size());
  for (std::size_t k = 0; k < now.list.history.size(); ++k) {
    const ContactHistory b = unpack(back.list.history[k]), n = unpack(now.list.history[k]);
    EXPECT_EQ(b.spring, n.spring);
    EXPECT_EQ(b.delta_max, n.delta_max);
    EXPECT_EQ(b.sliding, n.sliding);
  }
  fs::remove_all(dir);
}

// Bad input is refused with the file, key and value named; nothing is written.
TEST(Dose, BadConfigurationIsRefused) {
  const fs::path dir = temp_dir("bad");
  write_text(dir / "run.toml", kRun);
  try {
    load_dose_config(dir / "run.toml", {"process.machine_speed=-5"});
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("machine_speed"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("-5"), std::string::npos) << e.what();
  }
  EXPECT_THROW(load_dose_config(dir / "run.toml", {"tube.diameter=1e-3"}), InputError); // unknown key
  write_text(dir / "bed.toml", kBed);
  EXPECT_THROW(load_bed_config(dir / "bed.toml", {"particles.number_fractions=[0.5, 0.5]"}), InputError);
  fs::remove_all(dir);
}

TEST(Dose, AGapAboveTheStartNamesTheRunFile) {
  // z_e = 1 m lies above z0 = bed height + 1 mm: the motion (Eq. 30) has no solution. The message must name
  // the run file and the keys (issue 14: it named neither).
  const fs::path dir = temp_dir("gap");
  const fs::path bed = make_bed(dir, 1);
  const DoseConfig c = run_config(dir, {"process.gap=1"});
  try {
    run_dose(c, bed, dir / "gap.h5", {});
    FAIL() << "no error";
  } catch (const InputError& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind((dir / "run.toml").string(), 0), 0u) << m;
    EXPECT_NE(m.find("gap"), std::string::npos) << m;
  }
  EXPECT_FALSE(fs::exists(dir / "gap.h5"));
  fs::remove_all(dir);
}

// output.snapshot_at_bottom (the plug at the end of dipping, thesis Fig. 21): one snapshot at the first step
// at or after the motion's turning point, named in the trace (relative to the trace's folder); with
// snapshot_every as well, an interrupted and resumed run's collections list the same snapshots as an
// uninterrupted run's (the resumed segment takes over the entries written before its checkpoint).
TEST(Dose, SnapshotAtTheEndOfDippingAndCollectionsAcrossAResume) {
  const fs::path dir = temp_dir("bottom");
  const fs::path bed = make_bed(dir, 2);
  DoseConfig c = run_config(dir, {"process.machine_speed=20000", "output.snapshot_at_bottom=true"});
  c.threads = 1;
  const DoseOutcome full = run_dose(c, bed, dir / "one.h5", {});
  const long bottom = static_cast<long>(std::ceil(full.motion.bottom_time() / c.dt - 1e-9));
  std::vector<fs::path> written;
  for (const auto& e : fs::directory_iterator(dir / "one.h5.snapshots"))
    if (e.path().extension() == ".vtu") written.push_back(e.path().filename());
  std::sort(written.begin(), written.end());
  char particles[64], tube[64];
  std::snprintf(particles, sizeof particles, "particles_%09ld.vtu", bottom);
  std::snprintf(tube, sizeof tube, "tube_%09ld.vtu", bottom);
  EXPECT_EQ(written, (std::vector<fs::path>{particles, tube}));
  const Trace t = read_trace(dir / "one.h5");
  EXPECT_EQ(t.text_attributes.at("bottom_snapshot"), std::string("one.h5.snapshots/") + particles);
  EXPECT_EQ(t.number_attributes.at("bottom_snapshot_step"), static_cast<double>(bottom));
  EXPECT_GE(static_cast<double>(bottom) * c.dt, full.motion.bottom_time());
  EXPECT_LT(static_cast<double>(bottom - 1) * c.dt, full.motion.bottom_time());

  c.snapshot_every = 1000;
  run_dose(c, bed, dir / "whole.h5", {});
  std::atomic<bool> stop{false};
  DoseOptions o;
  o.stop = &stop;
  o.progress_seconds = 0.0;
  const double three_quarters = 1.5 * full.motion.bottom_time(); // after the bottom and some snapshots
  o.progress = [&](const DoseProgress& p) {
    if (p.time > three_quarters) stop = true;
  };
  ASSERT_TRUE(run_dose(c, bed, dir / "part.h5", o).interrupted);
  DoseOptions again;
  again.resume = true;
  ASSERT_FALSE(run_dose(c, bed, dir / "part.h5", again).interrupted);
  const auto text = [](const fs::path& p) {
    std::ifstream in(p);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  for (const char* pvd : {"particles.pvd", "tube.pvd"}) {
    const std::string whole = text(dir / "whole.h5.snapshots" / pvd);
    EXPECT_GT(std::count(whole.begin(), whole.end(), '\n'), 8) << pvd; // several snapshots and the bottom
    EXPECT_EQ(text(dir / "part.h5.snapshots" / pvd), whole) << pvd;
  }
  fs::remove_all(dir);
}
