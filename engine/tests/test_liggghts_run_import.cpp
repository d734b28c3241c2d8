// import_liggghts_trace (process/liggghts_run.hpp) on a small hand-written deck output.
#include "dosator/process/liggghts_run.hpp"
#include "test_support.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace dosator {
namespace {

using test::spit;
using test::thrown;

const char* const columns = "# dosator-liggghts-output 1 columns: t z mass particles_in_chamber piston_force "
                            "inner_wall_force_z outer_wall_force_z rim_force_z tube_force_x tube_force_y "
                            "kinetic_energy\n";

class LiggghtsImport : public test::ScratchDirTest {
protected:
  void SetUp() override {
    ScratchDirTest::SetUp();
    // d = 2 mm, cl = 1 mm: chamber volume pi 1e-9 m^3, piston area pi 1e-6 m^2; h = 1 mm, z_e = 0.5 mm.
    spit(dir / "run.info",
         "# manifest\nmodel luding\ndt 1e-06\nsteps 500\noutput_every 200\nbed_height 0.001\n"
         "gap 0.0005\nz0 0.002\nmachine_speed 2500\ninner_diameter 0.002\nchamber_length 0.001\n"
         "wall_thickness 0.0003\ntheta 6\nv_hat 0.5\nomega 8.7\nparticle_density 1000\n"
         "particles 348\nbox_x 0.004\nbox_y 0.004\nmesh_sides 82\nmesh_area_error 0.00098\n"
         "bed_digest 0123456789abcdef0123456789abcdef\nbed /beds/bed.h5\n");
    spit(dir / "run.toml", "model = \"luding\"\n");
    spit(dir / "log.liggghts", "LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0, compiled 2022-01-26)\n"
                               "  2 by 2 by 1 MPI processor grid\n");
  }
  // Samples at steps 0, 200, 400 and the end 500 (not a multiple of 200: sampled too, as dosator does).
  std::string rows() const {
    return "0 0.002 0 0 0 0 0 0 0 0 1e-9\n"
           "0.0002 0.0015 1e-7 3 0 0.001 0.002 0.003 0.3 0.4 2e-9\n"
           "0.0004 0.001 2e-7 5 1e-3 0.001 0.002 0.003 0 0 3e-9\n"
           "0.0005 0.0009 1e-6 9 2e-3 0.004 0.005 0.006 -0.6 0.8 4e-9\n";
  }
};

TEST_F(LiggghtsImport, OutputBecomesATraceInOurLayout) {
  spit(dir / "dose.txt", columns + rows() + "# end steps 500\n");
  const Trace t = import_liggghts_trace(dir);
  ASSERT_EQ(t.column("t").size(), 4u);
  EXPECT_EQ(t.names.front(), "t");
  EXPECT_EQ(t.column("mass")[3], 1e-6);
  // rho_rel = m / (pi d^2/4 cl rho) (Eq. 25): 1e-6 kg / (pi 1e-9 m^3 x 1000 kg/m^3) = 1/pi.
  EXPECT_NEAR(t.column("rho_rel")[3], 1.0 / std::numbers::pi, 1e-15);
  // z_rel = (z - z_e)/(h - z_e) (Eq. 24): (0.9 - 0.5)/(1 - 0.5) = 0.8.
  EXPECT_NEAR(t.column("z_rel")[3], 0.8, 1e-15);
  // pressure = piston force / (pi d^2/4): 2e-3 N / (pi 1e-6 m^2).
  EXPECT_NEAR(t.column("pressure")[3], 2e3 / std::numbers::pi, 1e-9);
  EXPECT_NEAR(t.column("tube_force_z")[3], 0.017, 1e-15);    // the four surfaces
  EXPECT_NEAR(t.column("tube_force_radial")[3], 1.0, 1e-15); // hypot(-0.6, 0.8)
  EXPECT_EQ(t.column("particles_in_chamber")[2], 5.0);
  EXPECT_EQ(t.units.at("pressure"), "Pa");
  EXPECT_EQ(t.text_attributes.at("engine"), "LIGGGHTS");
  EXPECT_EQ(t.text_attributes.at("engine_version"), "LIGGGHTS-PUBLIC 3.8.0");
  EXPECT_EQ(t.number_attributes.at("processes"), 4.0);
  EXPECT_EQ(t.number_attributes.at("steps"), 500.0);
  EXPECT_EQ(t.number_attributes.at("inner_diameter"), 0.002);
  EXPECT_EQ(t.text_attributes.at("config"), "model = \"luding\"\n");
  // Written through the trace writer (sealed, atomic) and read back as any trace.
  write_trace(dir / "trace.h5", t);
  EXPECT_EQ(read_trace(dir / "trace.h5").column("rho_rel"), t.column("rho_rel"));
}

TEST_F(LiggghtsImport, TruncatedOrMalformedOutputIsRefusedNamingTheLine) {
  spit(dir / "dose.txt", columns + rows());
  EXPECT_NE(thrown([&] { import_liggghts_trace(dir); }).find("dose.txt:5: truncated: no '# end steps' line"),
            std::string::npos);
  spit(dir / "dose.txt", columns + std::string("0 0.002 0 0 0 0 0 0 0 0 1e-9\n0.0002 0.0015 1e-7"));
  EXPECT_NE(thrown([&] { import_liggghts_trace(dir); }).find("dose.txt: truncated: the last line has no end"),
            std::string::npos);
  spit(dir / "dose.txt",
       columns + std::string("0 0.002 0 0 0 0 0 0 0 0 1e-9\n0 0.002 0 x 0 0 0 0 0 0 1e-9\n"));
  EXPECT_NE(thrown([&] { import_liggghts_trace(dir); }).find("dose.txt:3: 'x' is not a finite number"),
            std::string::npos);
  spit(dir / "dose.txt", columns + std::string("0 0.002 0 0\n"));
  EXPECT_NE(thrown([&] { import_liggghts_trace(dir); }).find("dose.txt:2: 4 values, expected 11"),
            std::string::npos);
  spit(dir / "dose.txt", columns + std::string("0 0.002 0 0 0 0 0 0 0 0 1e-9\n# end steps 500\n"));
  EXPECT_NE(
      thrown([&] { import_liggghts_trace(dir); }).find("1 samples, but 500 steps sampled every 200 give 4"),
      std::string::npos);
  spit(dir / "dose.txt", "t z\n");
  EXPECT_NE(
      thrown([&] { import_liggghts_trace(dir); }).find("dose.txt:1: not the output of an exported deck"),
      std::string::npos);
  spit(dir / "dose.txt", columns + rows() + "# end steps 500\n");
  spit(dir / "log.liggghts", "LAMMPS\n");
  EXPECT_NE(thrown([&] { import_liggghts_trace(dir); }).find("log.liggghts: not a LIGGGHTS log"),
            std::string::npos);
  std::filesystem::remove(dir / "run.info");
  EXPECT_NE(thrown([&] { import_liggghts_trace(dir); }).find("run.info: cannot be read"), std::string::npos);
}

} // namespace
} // namespace dosator
