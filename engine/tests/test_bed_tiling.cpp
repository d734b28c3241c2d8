// Tiling a bed (process/bed_tiling.hpp): nx x ny copies of a periodic bed evolve as the bed does, copy by
// copy, because each copy meets its neighbours as the bed meets its own images; that needs every pair's
// and every floor contact's history carried, which the dynamics below would show at once (a Luding pair
// without its delta_max is on another branch, a sliding pair without its spring has no friction).
#include "dosator/error.hpp"
#include "dosator/process/bed.hpp"
#include "dosator/process/bed_file.hpp"
#include "dosator/process/bed_simulation.hpp"
#include "dosator/process/bed_tiling.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <string>
#include <unordered_map>

using namespace dosator;

namespace {

constexpr double kSide = 1.5e-3; // test::small_bed's box

// test::small_bed() after 2,000 steps of 1e-7 s (its particles fall onto the floor and into each other:
// pair and floor contacts with springs and delta_max), as a bed file.
BedFile stepped_small_bed(Simulation& sim) {
  sim.run(2000);
  BedFile b;
  b.state = sim.state();
  b.box_x = kSide;
  b.box_y = kSide;
  b.bed_height = 1e-3;
  b.density = Material{}.density;
  b.config = "model = \"luding\"\n";
  return b;
}

Simulation restored(const BedFile& b) {
  Material m;
  Simulation sim =
      make_bed_simulation(ContactModelKind::luding, m, m, b.box_x, b.box_y, SimulationSettings{});
  sim.restore(b.state);
  return sim;
}

// The largest difference over the particles of `big` (the tiled bed) from their sources in `bed`: the
// position (shift removed, modulo the bed's box), velocity and force, each relative to its scale in `bed`
// (the box side, the largest speed, the largest force).
struct Gap {
  double position = 0, velocity = 0, force = 0;
};
Gap largest_gap(const Simulation& bed, const Simulation& big, int nx) {
  const Particles& p = bed.particles();
  const Particles& q = big.particles();
  std::unordered_map<std::uint64_t, std::size_t> index; // id -> index in bed
  double v_max = 0, f_max = 0;
  for (std::size_t a = 0; a < p.size(); ++a) {
    index[p.id[a]] = a;
    v_max = std::max(v_max, norm(p.velocity[a]));
    f_max = std::max(f_max, norm(p.force[a]));
  }
  Gap g;
  for (std::size_t k = 0; k < q.size(); ++k) {
    const std::uint64_t copy = q.id[k] / p.next_id;
    const std::size_t a = index.at(q.id[k] % p.next_id);
    Vec3 d = q.position[k] - p.position[a] -
             Vec3{static_cast<double>(copy % nx) * kSide, static_cast<double>(copy / nx) * kSide, 0.0};
    d.x -= kSide * std::round(d.x / kSide);
    d.y -= kSide * std::round(d.y / kSide);
    g.position = std::max(g.position, norm(d) / kSide);
    g.velocity = std::max(g.velocity, norm(q.velocity[k] - p.velocity[a]) / v_max);
    g.force = std::max(g.force, norm(q.force[k] - p.force[a]) / f_max);
  }
  return g;
}

} // namespace

// 2 x 3 copies, then 200 more steps of both: each copy follows the bed to rounding (the pair sums run in
// another order in the larger list: ~1e-16 relative per step, grown by the collisions to well below 1e-9),
// with six times the bed's contacts at every check. Seen failing with carry_history left out (forces off
// by O(1) at the first step).
TEST(BedTiling, CopiesFollowTheBedAsItsImagesDo) {
  Simulation sim = test::small_bed();
  const BedFile b = stepped_small_bed(sim);
  const BedFile t = tile_bed(b, 2, 3, "small.h5");
  ASSERT_EQ(t.state.particles.size(), 6 * b.state.particles.size());
  Simulation big = restored(t);
  ASSERT_GT(sim.pair_contact_count(), 20u);
  for (int k = 0; k < 200; ++k) {
    sim.step();
    big.step();
    if (k == 0 || k % 50 == 49) {
      const Gap g = largest_gap(sim, big, 2);
      EXPECT_LT(g.position, 1e-12) << "step " << k + 1;
      EXPECT_LT(g.velocity, 1e-9) << "step " << k + 1;
      EXPECT_LT(g.force, 1e-9) << "step " << k + 1;
      EXPECT_EQ(big.pair_contact_count(), 6 * sim.pair_contact_count()) << "step " << k + 1;
      EXPECT_EQ(big.contact_count(), 6 * sim.contact_count()) << "step " << k + 1;
    }
  }
}

// What the tiled file says: the box multiplied, the source and the copies named, the configuration marked,
// distinct ids (copy t: id + t next_id), every other attribute the bed's; written and read back intact.
class BedTilingFile : public test::ScratchDirTest {};
TEST_F(BedTilingFile, AttributesIdsAndRoundTrip) {
  Simulation sim = test::small_bed();
  BedFile b = stepped_small_bed(sim);
  b.bulk_density = 812.5;
  b.seed = 7;
  const BedFile t = tile_bed(b, 3, 2, "beds/small.h5");
  EXPECT_EQ(t.box_x, 3 * kSide);
  EXPECT_EQ(t.box_y, 2 * kSide);
  EXPECT_EQ(t.bed_height, b.bed_height);
  EXPECT_EQ(t.bulk_density, b.bulk_density);
  EXPECT_EQ(t.seed, b.seed);
  const Particles& q = t.state.particles;
  const std::set<std::uint64_t> ids(q.id.begin(), q.id.end());
  EXPECT_EQ(ids.size(), q.size());
  EXPECT_EQ(q.next_id, 6 * b.state.particles.next_id);
  EXPECT_LT(*ids.rbegin(), q.next_id);
  write_bed_file(dir / "tiled.h5", t);
  const BedFile r = read_bed_file(dir / "tiled.h5");
  EXPECT_EQ(r.box_x, t.box_x);
  EXPECT_EQ(r.other_text.at("tiled_from"), "beds/small.h5");
  EXPECT_EQ(r.other_numbers.at("tiles_x"), 3.0);
  EXPECT_EQ(r.other_numbers.at("tiles_y"), 2.0);
  ASSERT_TRUE(r.config.has_value());
  EXPECT_NE(r.config->find("# tiled 3 x 2 by dosator tile-bed from beds/small.h5"), std::string::npos);
  EXPECT_EQ(r.state.particles.size(), q.size());
}

TEST(BedTiling, CopiesOutOfRangeAreRefused) {
  Simulation sim = test::small_bed();
  const BedFile b = stepped_small_bed(sim);
  for (const auto& [nx, ny] : {std::pair{0, 1}, std::pair{1, 0}, std::pair{65, 1}, std::pair{-2, 2}}) {
    const std::string what = test::thrown([&] { (void)tile_bed(b, nx, ny, "b.h5"); });
    EXPECT_NE(what.find("tile-bed: copies " + std::to_string(nx) + " x " + std::to_string(ny)),
              std::string::npos)
        << what;
  }
}

// Tiles in the configuration (box.tiles_x, tiles_y; bed.hpp): `dosator bed` settles one cell of the box
// divided by the tiles and writes its copies. By that definition the bed is, bit for bit, the cell's bed
// settled from the cell's own configuration (same seed) and tiled afterwards; the box is the configured one,
// and what is per area (bulk density, solid fraction) is the cell's.
class BedTilesConfig : public test::ScratchDirTest {
protected:
  BedConfig config(const std::string& box) {
    const std::filesystem::path toml = dir / "bed.toml";
    test::spit(toml, "model = \"luding\"\nseed = 5\ndt = 1e-6\nthreads = 1\n[box]\n" + box +
                         "\n[particles]\ndiameters = [300e-6, 400e-6]\nnumber_fractions = [0.5, 0.5]\n"
                         "[bed]\nheight = 1.0e-3\nsettle_rms_speed = 2e-2\ncheck_every = 500\n");
    return load_bed_config(toml, {});
  }
};

TEST_F(BedTilesConfig, TheBedIsItsSettledCellTiled) {
  const BedConfig whole = config("size_x = 8e-3\nsize_y = 4e-3\ntiles_x = 2\n");
  EXPECT_EQ(whole.tiles_x, 2);
  EXPECT_EQ(whole.tiles_y, 1);
  BedReport report;
  const Simulation settled = create_bed(whole, report);
  const BedFile tiled = make_bed_file(whole, report, settled.state());

  const BedConfig cell = config("size_x = 4e-3\nsize_y = 4e-3\n");
  BedReport cell_report;
  const Simulation cell_bed = create_bed(cell, cell_report);
  const BedFile copied = tile_bed(make_bed_file(cell, cell_report, cell_bed.state()), 2, 1, "cell.h5");

  ASSERT_GT(cell_report.kept, 100u);
  EXPECT_EQ(report.kept, cell_report.kept);
  EXPECT_EQ(tiled.box_x, 8e-3);
  EXPECT_EQ(tiled.box_y, 4e-3);
  const Particles& p = tiled.state.particles;
  const Particles& q = copied.state.particles;
  ASSERT_EQ(p.size(), 2 * cell_report.kept);
  ASSERT_EQ(q.size(), p.size());
  for (std::size_t k = 0; k < p.size(); ++k) {
    ASSERT_EQ(p.position[k], q.position[k]) << k;
    ASSERT_EQ(p.velocity[k], q.velocity[k]) << k;
    ASSERT_EQ(p.id[k], q.id[k]) << k;
  }
  EXPECT_EQ(tiled.state.list.history.size(), copied.state.list.history.size());
  EXPECT_EQ(tiled.bulk_density, cell_report.bulk_density);
  EXPECT_EQ(tiled.solid_fraction, cell_report.solid_fraction);
  EXPECT_EQ(tiled.other_numbers.at("tiles_x"), 2.0);
  EXPECT_EQ(tiled.other_numbers.at("tiles_y"), 1.0);
  ASSERT_TRUE(tiled.config.has_value());
  EXPECT_EQ(*tiled.config, whole.toml_text); // the configuration, with its tiles, is what made it

  write_bed_file(dir / "tiled.h5", tiled);
  EXPECT_EQ(read_bed_file(dir / "tiled.h5").state.particles.size(), p.size());
}

TEST_F(BedTilesConfig, CellDividesTheBoxAndTheCount) {
  BedConfig c = config("size_x = 12e-3\nsize_y = 8e-3\ntiles_x = 3\ntiles_y = 2\n");
  c.count = 10;
  const BedConfig cell = settling_cell(c);
  EXPECT_DOUBLE_EQ(cell.box_x, 4e-3);
  EXPECT_EQ(cell.box_y, 4e-3);
  EXPECT_EQ(cell.count, 2); // 10 / 6, rounded up
  EXPECT_EQ(cell.tiles_x, 1);
  EXPECT_EQ(cell.tiles_y, 1);
  c.count = 0; // estimated from the height: stays so
  EXPECT_EQ(settling_cell(c).count, 0);
}

TEST_F(BedTilesConfig, BadTilesAreNamed) {
  for (const std::string bad : {"tiles_x = 0", "tiles_y = 65", "tiles_x = -1"}) {
    const std::string what = test::thrown([&] { (void)config("size_x = 8e-3\nsize_y = 8e-3\n" + bad); });
    EXPECT_NE(what.find("box." + bad + ": must be 1 to 64"), std::string::npos) << what;
    EXPECT_NE(what.find("bed.toml"), std::string::npos) << what;
  }
  const std::string fraction =
      test::thrown([&] { (void)config("size_x = 8e-3\nsize_y = 8e-3\ntiles_x = 1.5"); });
  EXPECT_NE(fraction.find("box.tiles_x"), std::string::npos) << fraction;
  // 8 mm / 3 = 2.67 mm, below 10 diameters of 0.4 mm
  const std::string small = test::thrown([&] { (void)config("size_x = 8e-3\nsize_y = 8e-3\ntiles_x = 3"); });
  EXPECT_NE(
      small.find("box.tiles_x = 3: gives a settling cell of 0.00266667 m, less than 10 largest particle "
                 "diameters (0.004 m): use fewer tiles"),
      std::string::npos)
      << small;
  (void)config("size_x = 8e-3\nsize_y = 8e-3\ntiles_x = 2\ntiles_y = 2"); // 4 mm: accepted
}

// A tiled bed tiled again: the attributes count the copies of the settled bed.
TEST(BedTiling, TilingATiledBedMultipliesTheCopies) {
  Simulation sim = test::small_bed();
  const BedFile b = stepped_small_bed(sim);
  const BedFile t = tile_bed(tile_bed(b, 2, 1, "a.h5"), 3, 2, "b.h5");
  EXPECT_EQ(t.other_numbers.at("tiles_x"), 6.0);
  EXPECT_EQ(t.other_numbers.at("tiles_y"), 2.0);
  EXPECT_EQ(t.other_text.at("tiled_from"), "b.h5");
  EXPECT_EQ(t.state.particles.size(), 12 * b.state.particles.size());
}
