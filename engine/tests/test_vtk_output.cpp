#include "dosator/io/vtk_output.hpp"

#include "test_support.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>

namespace fs = std::filesystem;
using namespace dosator;

namespace {

class VtkOutput : public test::ScratchDirTest {};

using test::slurp;

// Minimal XML check: one root, every element closed in order, attribute quotes balanced, nothing after the
// root. Returns "" when well formed, else a description.
std::string xml_problem(const std::string& s, std::string& root) {
  std::vector<std::string> open;
  std::size_t i = 0;
  bool seen_root = false;
  while ((i = s.find('<', i)) != std::string::npos) {
    const std::size_t end = s.find('>', i);
    if (end == std::string::npos) return "unterminated tag at " + std::to_string(i);
    const std::string tag = s.substr(i + 1, end - i - 1);
    if (std::count(tag.begin(), tag.end(), '"') % 2 != 0) return "unbalanced quotes in <" + tag + ">";
    if (tag.front() == '?') {
      if (tag.back() != '?') return "bad declaration";
    } else if (tag.front() == '/') {
      if (open.empty() || open.back() != tag.substr(1)) return "unexpected </" + tag.substr(1) + ">";
      open.pop_back();
    } else {
      const std::string name = tag.substr(0, tag.find_first_of(" /"));
      if (open.empty()) {
        if (seen_root) return "second root element <" + name + ">";
        seen_root = true;
        root = name;
      }
      if (tag.back() != '/') open.push_back(name);
    }
    i = end + 1;
  }
  if (!open.empty()) return "<" + open.back() + "> not closed";
  return seen_root ? "" : "no root element";
}

// The whitespace-separated values of the DataArray named `name`.
std::vector<std::string> array_values(const std::string& s, const std::string& name) {
  const std::size_t at = s.find("Name=\"" + name + "\"");
  if (at == std::string::npos) return {};
  const std::size_t begin = s.find('>', at) + 1, end = s.find("</DataArray>", begin);
  std::istringstream in(s.substr(begin, end - begin));
  std::vector<std::string> values;
  for (std::string v; in >> v;)
    values.push_back(v);
  return values;
}

} // namespace

TEST_F(VtkOutput, ParticlesFileIsWellFormedAndComplete) {
  Particles p;
  p.add({0, 0, 0}, 1.234567891e-4, 1500.0, 0, {1, 2, 3});
  p.add({1e-3, 0, 0}, 5e-5, 1500.0, 2, {}, {0, 0, 7});
  p.add({0, 2e-3, -1e-3}, 1e-4, 1500.0, 1);
  const fs::path path = dir / "particles_000001.vtu";
  write_particles_vtu(path, p);
  const std::string text = slurp(path);
  std::string root;
  EXPECT_EQ(xml_problem(text, root), "");
  EXPECT_EQ(root, "VTKFile");
  EXPECT_NE(text.find("type=\"UnstructuredGrid\""), std::string::npos);
  EXPECT_NE(text.find("NumberOfPoints=\"3\""), std::string::npos);
  EXPECT_NE(text.find("NumberOfCells=\"3\""), std::string::npos);
  EXPECT_EQ(array_values(text, "radius"), (std::vector<std::string>{"0.000123456789", "5e-05", "0.0001"}));
  EXPECT_EQ(array_values(text, "diameter").at(0), "0.000246913578");
  EXPECT_EQ(array_values(text, "velocity"),
            (std::vector<std::string>{"1", "2", "3", "0", "0", "0", "0", "0", "0"}));
  EXPECT_EQ(array_values(text, "angular_velocity").at(5), "7");
  EXPECT_EQ(array_values(text, "id"), (std::vector<std::string>{"0", "1", "2"}));
  EXPECT_EQ(array_values(text, "material"), (std::vector<std::string>{"0", "2", "1"}));
  EXPECT_EQ(array_values(text, "Points"),
            (std::vector<std::string>{"0", "0", "0", "0.001", "0", "0", "0", "0.002", "-0.001"}));
  EXPECT_EQ(array_values(text, "types"), (std::vector<std::string>{"1", "1", "1"}));
  EXPECT_EQ(array_values(text, "offsets"), (std::vector<std::string>{"1", "2", "3"}));

  write_particles_vtu(dir / "empty.vtu", Particles{});
  const std::string empty = slurp(dir / "empty.vtu");
  EXPECT_EQ(xml_problem(empty, root), "");
  EXPECT_NE(empty.find("NumberOfPoints=\"0\""), std::string::npos);
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos);
}

TEST_F(VtkOutput, MeshFileHasTriangles) {
  const std::vector<Vec3> v{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  const std::vector<std::array<int, 3>> t{{0, 1, 2}, {0, 2, 3}};
  write_mesh_vtu(dir / "tube.vtu", v, t);
  const std::string text = slurp(dir / "tube.vtu");
  std::string root;
  EXPECT_EQ(xml_problem(text, root), "");
  EXPECT_NE(text.find("NumberOfPoints=\"4\" NumberOfCells=\"2\""), std::string::npos);
  EXPECT_EQ(array_values(text, "connectivity"), (std::vector<std::string>{"0", "1", "2", "0", "2", "3"}));
  EXPECT_EQ(array_values(text, "offsets"), (std::vector<std::string>{"3", "6"}));
  EXPECT_EQ(array_values(text, "types"), (std::vector<std::string>{"5", "5"}));
  EXPECT_THROW(write_mesh_vtu(dir / "bad.vtu", v, {{0, 1, 4}}), std::invalid_argument);
  EXPECT_FALSE(fs::exists(dir / "bad.vtu"));
}

TEST_F(VtkOutput, PvdCollectionIsRewrittenOnEveryUpdate) {
  PvdCollection c(dir);
  c.add_particles(0.0, dir / "particles_0.vtu");
  EXPECT_TRUE(fs::exists(c.particles_pvd()));
  EXPECT_FALSE(fs::exists(c.tube_pvd()));
  c.add_particles(1e-4, dir / "snap" / "particles_1.vtu");
  c.add_tube(1e-4, "tube_1.vtu");
  c.add_tube(2e-4, "/abs/tube & 2.vtu");
  ASSERT_EQ(c.particles().size(), 2u);
  EXPECT_EQ(c.particles()[1].file, "snap/particles_1.vtu");
  const std::string pvd = slurp(c.particles_pvd());
  std::string root;
  EXPECT_EQ(xml_problem(pvd, root), "");
  EXPECT_NE(pvd.find("type=\"Collection\""), std::string::npos);
  EXPECT_NE(pvd.find("timestep=\"0\" group=\"\" part=\"0\" file=\"particles_0.vtu\""), std::string::npos)
      << pvd;
  EXPECT_NE(pvd.find("timestep=\"0.0001\" group=\"\" part=\"0\" file=\"snap/particles_1.vtu\""),
            std::string::npos);
  const std::string tube = slurp(c.tube_pvd());
  EXPECT_EQ(xml_problem(tube, root), "");
  EXPECT_NE(tube.find("file=\"tube_1.vtu\""), std::string::npos);
  EXPECT_NE(tube.find("file=\"/abs/tube &amp; 2.vtu\""), std::string::npos);
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().string().find(".tmp."), std::string::npos);
}

// A resumed run takes over the entries up to its checkpoint's time: exactly those, with times bitwise as
// written (%.17g round-trips) and names with XML's special characters unescaped; a collection that is
// damaged or absent gives none, and the next add writes a complete one.
TEST_F(VtkOutput, PvdCollectionContinuesUpToATime) {
  const double t1 = 0.1 + 0.2, t2 = 1.0 / 3.0;
  {
    PvdCollection c(dir);
    c.add_particles(0.0, "p0.vtu");
    c.add_particles(t1, "a \"quoted\" <name> & 'more'.vtu");
    c.add_particles(t2, "p2.vtu");
    c.add_tube(t1, "t1.vtu");
  }
  PvdCollection resumed(dir);
  resumed.continue_until(t1);
  ASSERT_EQ(resumed.particles().size(), 2u);
  EXPECT_EQ(resumed.particles()[1].file, "a \"quoted\" <name> & 'more'.vtu");
  EXPECT_EQ(resumed.particles()[1].time, t1); // exact: the same double
  ASSERT_EQ(resumed.tube().size(), 1u);
  resumed.add_particles(t2, "p2.vtu");
  EXPECT_EQ(pvd_entries(slurp(resumed.particles_pvd())).size(), 3u);

  test::spit(dir / "tube.pvd", "<VTKFile><Collection><DataSet timestep=\"x\" file=\"t.vtu\"/>"); // damaged
  PvdCollection damaged(dir);
  damaged.continue_until(1.0);
  EXPECT_TRUE(damaged.tube().empty());
  EXPECT_EQ(damaged.particles().size(), 3u);
  fs::remove(dir / "particles.pvd");
  PvdCollection absent(dir);
  absent.continue_until(1.0);
  EXPECT_TRUE(absent.particles().empty());
}
