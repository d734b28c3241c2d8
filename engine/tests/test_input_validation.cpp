// Invalid input is rejected with dosator::InputError naming the parameter, its value and the allowed
// range: every check of parameters.cpp validate(), of ContactCase validation, of load_contact_case (unknown
// keys, wrong types, bad choices, malformed --set) and the engine's own construction checks.
#include "dosator/contact/laws.hpp"
#include "dosator/core/neighbour_list.hpp"
#include "dosator/core/simulation.hpp"
#include "dosator/core/timestep.hpp"
#include "dosator/error.hpp"
#include "dosator/io/config.hpp"
#include "dosator/io/paths.hpp"
#include "dosator/process/contact_case.hpp"
#include "dosator/process/contact_runner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <string>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

using namespace dosator;
namespace fs = std::filesystem;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// Runs `f`, requires an InputError whose message contains every one of `parts`.
void expect_input_error(const std::function<void()>& f, const std::vector<std::string>& parts,
                        const std::string& label) {
  try {
    f();
  } catch (const InputError& e) {
    const std::string msg = e.what();
    for (const std::string& part : parts)
      EXPECT_NE(msg.find(part), std::string::npos)
          << label << ": message \"" << msg << "\" lacks \"" << part << "\"";
    return;
  } catch (const std::exception& e) {
    ADD_FAILURE() << label << ": threw a non-InputError: " << e.what();
    return;
  }
  ADD_FAILURE() << label << ": no InputError thrown";
}

// The message of the InputError `f` throws, or "(no InputError)".
std::string input_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

// Per-test temporary folder, removed at the end.
class TempDir {
public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() /
            ("dosator_test_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path p = path_ / name;
    std::ofstream(p) << text;
    return p;
  }

private:
  fs::path path_;
};

template <class P>
struct ParamCase {
  const char* label;
  std::function<void(P&)> set;
  std::vector<std::string> parts; // name = value, range
};

} // namespace

// Protects every Hertz parameter check: name, printed value and range in the message, with the context.
TEST(Validation, HertzParametersRejected) {
  const std::vector<ParamCase<HertzParameters>> cases = {
      {"Y = 0",
       [](HertzParameters& p) { p.youngs_modulus = 0.0; },
       {"youngs_modulus = 0", "must be > 0 and finite"}},
      {"Y < 0",
       [](HertzParameters& p) { p.youngs_modulus = -5.0; },
       {"youngs_modulus = -5", "> 0 and finite"}},
      {"Y inf",
       [](HertzParameters& p) { p.youngs_modulus = kInf; },
       {"youngs_modulus = inf", "> 0 and finite"}},
      {"Y nan",
       [](HertzParameters& p) { p.youngs_modulus = kNaN; },
       {"youngs_modulus = nan", "> 0 and finite"}},
      {"nu = 0.5",
       [](HertzParameters& p) { p.poisson_ratio = 0.5; },
       {"poisson_ratio = 0.5", "must be in (-1, 0.5)"}},
      {"nu = -1", [](HertzParameters& p) { p.poisson_ratio = -1.0; }, {"poisson_ratio = -1", "in (-1, 0.5)"}},
      {"e = 0", [](HertzParameters& p) { p.restitution = 0.0; }, {"restitution = 0", "must be in (0, 1]"}},
      {"e > 1", [](HertzParameters& p) { p.restitution = 1.5; }, {"restitution = 1.5", "in (0, 1]"}},
      {"mu < 0", [](HertzParameters& p) { p.friction = -0.25; }, {"friction = -0.25", ">= 0 and finite"}},
      {"mu nan", [](HertzParameters& p) { p.friction = kNaN; }, {"friction = nan", ">= 0 and finite"}},
      {"Bo < 0", [](HertzParameters& p) { p.bond_number = -1.0; }, {"bond_number = -1", ">= 0 and finite"}},
      {"s_c < 0",
       [](HertzParameters& p) { p.cohesion_range = -0.5; },
       {"cohesion_range = -0.5", ">= 0 and finite"}},
      {"s_c inf",
       [](HertzParameters& p) { p.cohesion_range = kInf; },
       {"cohesion_range = inf", ">= 0 and finite"}},
  };
  for (const auto& c : cases) {
    HertzParameters p;
    c.set(p);
    std::vector<std::string> parts = c.parts;
    parts.push_back("case.toml: [hertz]: ");
    parts.push_back("is out of range");
    expect_input_error([&] { validate(p, "case.toml: [hertz]"); }, parts, c.label);
  }
  EXPECT_NO_THROW(validate(HertzParameters{}, "defaults"));
  HertzParameters edge; // inclusive bounds are accepted
  edge.restitution = 1.0;
  edge.friction = 0.0;
  edge.bond_number = 0.0;
  EXPECT_NO_THROW(validate(edge, "edges"));
}

// Protects every Luding parameter check, including the coupled ones (k2max >= k1, mu_d <= mu_s).
TEST(Validation, LudingParametersRejected) {
  const std::vector<ParamCase<LudingParameters>> cases = {
      {"k1 = 0", [](LudingParameters& p) { p.k1 = 0.0; }, {"k1 = 0", "must be > 0 and finite"}},
      {"k1 nan", [](LudingParameters& p) { p.k1 = kNaN; }, {"k1 = nan", "> 0 and finite"}},
      {"k2max < k1",
       [](LudingParameters& p) { p.k2max = 50.0; },
       {"k2max = 50", "must be >= k1 = 100 (0 < k1 <= k2max)"}},
      {"k2max inf", [](LudingParameters& p) { p.k2max = kInf; }, {"k2max = inf", ">= k1 = 100"}},
      {"kc < 0", [](LudingParameters& p) { p.kc = -1.0; }, {"kc = -1", ">= 0 and finite"}},
      {"phi_f > 1", [](LudingParameters& p) { p.phi_f = 1.5; }, {"phi_f = 1.5", "must be in [0, 1]"}},
      {"phi_f < 0", [](LudingParameters& p) { p.phi_f = -0.25; }, {"phi_f = -0.25", "in [0, 1]"}},
      {"f0 > 0",
       [](LudingParameters& p) { p.f0 = 0.5; },
       {"f0 = 0.5", "must be <= 0 (a pull-off force is attractive)"}},
      {"f0 nan", [](LudingParameters& p) { p.f0 = kNaN; }, {"f0 = nan", "<= 0"}},
      {"e = 0", [](LudingParameters& p) { p.restitution = 0.0; }, {"restitution = 0", "in (0, 1]"}},
      {"e > 1", [](LudingParameters& p) { p.restitution = 2.0; }, {"restitution = 2", "in (0, 1]"}},
      {"mu_s < 0", [](LudingParameters& p) { p.mu_s = -0.5; }, {"mu_s = -0.5", ">= 0 and finite"}},
      {"mu_d > mu_s",
       [](LudingParameters& p) {
         p.mu_s = 0.5;
         p.mu_d = 0.75;
       },
       {"mu_d = 0.75", "must be in [0, mu_s] with mu_s = 0.5"}},
      {"mu_d < 0", [](LudingParameters& p) { p.mu_d = -0.25; }, {"mu_d = -0.25", "in [0, mu_s]"}},
      {"f_k = 0", [](LudingParameters& p) { p.f_k = 0.0; }, {"f_k = 0", "> 0 and finite"}},
      {"f_gamma < 0", [](LudingParameters& p) { p.f_gamma = -0.25; }, {"f_gamma = -0.25", ">= 0 and finite"}},
  };
  for (const auto& c : cases) {
    LudingParameters p;
    c.set(p);
    std::vector<std::string> parts = c.parts;
    parts.push_back("bed.toml: [luding]: ");
    expect_input_error([&] { validate(p, "bed.toml: [luding]"); }, parts, c.label);
  }
  EXPECT_NO_THROW(validate(LudingParameters{}, "defaults"));
  LudingParameters edge; // inclusive bounds: k2max = k1, phi_f = 0 and 1, f0 = 0, mu_d = mu_s, e = 1
  edge.k2max = edge.k1;
  edge.phi_f = 1.0;
  edge.f0 = 0.0;
  edge.mu_d = edge.mu_s;
  edge.restitution = 1.0;
  EXPECT_NO_THROW(validate(edge, "edges"));
}

// Protects every ContactCase field check (and that the model's own table is validated under its name).
TEST(Validation, ContactCaseRejected) {
  const std::vector<ParamCase<ContactCase>> cases = {
      {"radius", [](ContactCase& c) { c.radius = 0.0; }, {"radius = 0", "> 0 and finite"}},
      {"partner_radius",
       [](ContactCase& c) {
         c.partner = PartnerKind::particle;
         c.partner_radius = -1.0;
       },
       {"partner_radius = -1", "> 0 and finite"}},
      {"density", [](ContactCase& c) { c.density = -2.0; }, {"density = -2", "> 0 and finite"}},
      {"dt", [](ContactCase& c) { c.dt = 0.0; }, {"dt = 0", "> 0 and finite"}},
      {"duration", [](ContactCase& c) { c.duration = -1.0; }, {"duration = -1", "> 0 and finite"}},
      {"gravity", [](ContactCase& c) { c.gravity = -2.0; }, {"gravity = -2", ">= 0 and finite"}},
      {"vz", [](ContactCase& c) { c.vz = kNaN; }, {"vz = nan", "out of range"}},
      {"vx", [](ContactCase& c) { c.vx = kInf; }, {"vx = inf", "out of range"}},
      {"omega_y", [](ContactCase& c) { c.omega_y = -kInf; }, {"omega_y = -inf", "out of range"}},
      {"gap",
       [](ContactCase& c) {
         c.radius = 0.5;
         c.gap = -0.75;
       },
       {"gap = -0.75", "must be in (-0.5, "}},
      {"gap particle",
       [](ContactCase& c) {
         c.partner = PartnerKind::particle;
         c.radius = 0.5;
         c.partner_radius = 0.25;
         c.gap = -0.25;
       },
       {"gap = -0.25", "in (-0.25, "}},
      {"output_every", [](ContactCase& c) { c.output_every = 0; }, {"output_every = 0", "must be >= 1"}},
      {"steps",
       [](ContactCase& c) {
         c.dt = 1e-9;
         c.duration = 10.0;
       },
       {"duration / dt = ", "must be <= 2e9"}},
      {"hertz table",
       [](ContactCase& c) { c.hertz.poisson_ratio = 0.5; },
       {"case [hertz]: poisson_ratio = 0.5"}},
      {"luding table",
       [](ContactCase& c) {
         c.model = ContactModelKind::luding;
         c.luding.k1 = -2.0;
       },
       {"case [luding]: k1 = -2", "> 0 and finite"}},
  };
  for (const auto& cs : cases) {
    ContactCase c;
    cs.set(c);
    std::vector<std::string> parts = cs.parts;
    parts.push_back("case");
    expect_input_error([&] { validate(c, "case"); }, parts, cs.label);
  }
  EXPECT_NO_THROW(validate(ContactCase{}, "defaults"));
  ContactCase hertz_ok; // the other model's table is not checked
  hertz_ok.luding.k1 = -1.0;
  EXPECT_NO_THROW(validate(hertz_ok, "hertz case ignores [luding]"));
}

// Protects load_contact_case: unknown keys (top level, in a table, the other model's table), wrong
// types, bad choices, syntax errors, out-of-range values from the file, with the file named.
TEST(Validation, ContactCaseFileRejected) {
  const TempDir dir;
  struct FileCase {
    const char* label;
    const char* text;
    std::vector<std::string> parts;
  };
  const std::vector<FileCase> cases = {
      {"unknown key", "model = \"hertz\"\nradus = 1e-4\n", {"unknown key(s) 'radus'"}},
      {"unknown table key", "[hertz]\nyoungs = 1e6\n", {"unknown key(s) 'hertz.youngs'"}},
      {"other model's table", "model = \"hertz\"\n[luding]\nk1 = 100.0\n", {"unknown key(s) 'luding.k1'"}},
      {"two unknown keys", "foo = 1\nbar = 2\n", {"'bar'", "'foo'"}},
      {"number as string", "radius = \"big\"\n", {"radius = ", "big", "must be a number"}},
      {"number as bool", "dt = true\n", {"dt = true", "must be a number"}},
      {"integer as float", "output_every = 1.5\n", {"output_every = 1.5", "must be an integer"}},
      {"bool as integer", "partner_fixed = 1\n", {"partner_fixed = 1", "must be true or false"}},
      {"model choice", "model = \"hooke\"\n", {"model = ", "hooke", "must be one of \"hertz\", \"luding\""}},
      {"partner choice",
       "partner = \"floor\"\n",
       {"partner = ", "floor", "must be one of \"wall\", \"particle\""}},
      {"slip variant choice",
       "model = \"luding\"\n[luding]\nslip_variant = \"sticky\"\n",
       {"luding.slip_variant = ", "sticky", "must be one of \"liggghts\", \"hold\""}},
      {"choice as number", "model = 3\n", {"model = 3", "must be a string"}},
      {"syntax error", "radius = \n", {":1:"}},
      {"range from file", "[hertz]\npoisson_ratio = 0.5\n", {"[hertz]: poisson_ratio = 0.5", "in (-1, 0.5)"}},
      {"range top level", "dt = -1.0\n", {"dt = -1", "> 0 and finite"}},
      {"integer range", "output_every = 0\n", {"output_every = 0", ">= 1"}},
      {"nan in file", "vz = nan\n", {"vz = nan", "out of range"}},
  };
  int k = 0;
  for (const FileCase& c : cases) {
    const fs::path file = dir.write("case" + std::to_string(k++) + ".toml", c.text);
    std::vector<std::string> parts = c.parts;
    parts.push_back(file.string());
    expect_input_error([&] { load_contact_case(file, {}); }, parts, c.label);
  }
  expect_input_error([&] { load_contact_case(dir.write("x", "").parent_path() / "missing.toml", {}); },
                     {"missing.toml", "cannot open the file"}, "missing file");
  // a valid file loads, with its values
  const ContactCase ok = load_contact_case(
      dir.write(
          "ok.toml",
          "model = \"luding\"\nvz = -0.5\noutput_every = 3\n[luding]\nk1 = 200.0\nslip_variant = \"hold\"\n"),
      {});
  EXPECT_EQ(ok.model, ContactModelKind::luding);
  EXPECT_EQ(ok.vz, -0.5);
  EXPECT_EQ(ok.output_every, 3);
  EXPECT_EQ(ok.luding.k1, 200.0);
  EXPECT_EQ(ok.luding.slip_variant, SlipVariant::hold);
}

// Protects the --set overrides: applied on top of the file (numbers, bare words as strings, dotted keys),
// and rejected when malformed, replacing a table, descending into a non-table, unknown or out of range.
TEST(Validation, OverridesRejectedWhenMalformed) {
  const TempDir dir;
  const fs::path file = dir.write("case.toml", "model = \"hertz\"\nradius = 1e-4\n[hertz]\nfriction = 0.5\n");
  const ContactCase c = load_contact_case(file, {"dt=2e-9", "hertz.friction=0.25", "vz=-1"});
  EXPECT_EQ(c.dt, 2e-9);
  EXPECT_EQ(c.hertz.friction, 0.25);
  EXPECT_EQ(c.vz, -1.0);
  const fs::path plain = dir.write("plain.toml", "radius = 1e-4\n");
  const ContactCase l = load_contact_case(plain, {"model=luding", "luding.k1=300"}); // bare word, new table
  EXPECT_EQ(l.model, ContactModelKind::luding);
  EXPECT_EQ(l.luding.k1, 300.0);
  // switching the model of a file with a [hertz] table leaves that table unknown
  expect_input_error([&] { load_contact_case(file, {"model=luding"}); }, {"unknown key(s) 'hertz.friction'"},
                     "model switched by --set");

  const std::string src = file.string();
  struct SetCase {
    const char* label;
    std::vector<std::string> overrides;
    std::vector<std::string> parts;
  };
  const std::vector<SetCase> cases = {
      {"no '='", {"vz"}, {"--set 'vz' must have the form key=value"}},
      {"empty key", {"=3"}, {"--set '=3' must have the form key=value"}},
      {"empty part", {"hertz..friction=1"}, {"--set key 'hertz..friction' is malformed"}},
      {"trailing dot", {"hertz.=1"}, {"--set key 'hertz.' is malformed"}},
      {"replaces a table", {"hertz=3"}, {"--set hertz would replace a table"}},
      {"through a value", {"radius.x=1"}, {"--set key 'radius.x': 'radius' is not a table"}},
      {"unknown key", {"radiuss=1e-4"}, {"unknown key(s) 'radiuss'"}},
      {"out of range", {"hertz.friction=-1"}, {"[hertz]: friction = -1", ">= 0 and finite"}},
      {"wrong type", {"dt=fast"}, {"dt = ", "fast", "must be a number"}},
  };
  for (const SetCase& sc : cases) {
    std::vector<std::string> parts = sc.parts;
    parts.push_back(src);
    expect_input_error([&] { load_contact_case(file, sc.overrides); }, parts, sc.label);
  }
}

// Protects the engine's construction checks: simulation settings, box, particles, walls, materials, a
// periodic axis shorter than 3 cutoffs and an unsafe time step.
TEST(Validation, EngineConstructionRejected) {
  const Material mat;
  Box open;
  open.periodic = {false, false, false};
  auto settings = [] {
    SimulationSettings s;
    s.threads = 1;
    return s;
  };
  expect_input_error(
      [&] {
        SimulationSettings s = settings();
        s.dt = 0.0;
        Simulation sim(open, s, {mat});
      },
      {"simulation: dt = 0", "> 0 and finite"}, "dt");
  expect_input_error(
      [&] {
        SimulationSettings s = settings();
        s.drag_rate = -1.0;
        Simulation sim(open, s, {mat});
      },
      {"drag_rate = -1", ">= 0 and finite"}, "drag_rate");
  expect_input_error(
      [&] {
        SimulationSettings s = settings();
        s.skin = -1.0;
        Simulation sim(open, s, {mat});
      },
      {"skin = -1", ">= 0"}, "skin");
  expect_input_error([&] { Simulation sim(open, settings(), {}); }, {"at least one material"}, "materials");
  expect_input_error(
      [&] {
        Box b;
        b.lo = {0, 0, 0};
        b.hi = {0, 1, 1};
        Simulation sim(b, settings(), {mat});
      },
      {"periodic axis x needs hi > lo"}, "box");
  Particles p;
  expect_input_error([&] { p.add({0, 0, 0}, 0.0, 1539.0); }, {"radius = 0", "> 0"}, "particle radius");
  expect_input_error([&] { p.add({0, 0, 0}, 1e-4, -1.0); }, {"density = -1", "> 0"}, "particle density");
  expect_input_error([&] { p.add({kNaN, 0, 0}, 1e-4, 1539.0); }, {"must be finite"}, "particle position");
  expect_input_error(
      [&] {
        PlaneWall w({0, 0, 0}, {0, 0, 0});
      },
      {"normal must be a non-zero finite vector"}, "wall");
  expect_input_error(
      [&] {
        Simulation sim(open, settings(), {mat});
        auto w = std::make_unique<PlaneWall>(Vec3{0, 0, 0}, Vec3{0, 0, 1});
        w->material = 3;
        sim.add_wall(std::move(w));
      },
      {"material index 3 is not defined"}, "wall material");
  expect_input_error(
      [&] {
        Material bad;
        bad.luding.k1 = -1.0;
        Simulation sim(open, settings(), {bad});
        sim.particles().add({0, 0, 0}, 1e-4, 1539.0);
        sim.prepare();
      },
      {"material 0 [luding]: k1 = -1"}, "material parameters");
  expect_input_error(
      [&] {
        Material bad;
        bad.density = 0.0;
        Simulation sim(open, settings(), {bad});
        sim.prepare();
      },
      {"material 0: density = 0"}, "material density");
  expect_input_error(
      [&] {
        Simulation sim(open, settings(), {mat});
        sim.particles().add({0, 0, 0}, 1e-4, 1539.0, 2);
        sim.prepare();
      },
      {"material index 2 is not defined"}, "particle material");
  expect_input_error(
      [&] {
        Box b;
        b.lo = {0, 0, 0};
        b.hi = {5e-4, 1e-2, 1.0}; // x holds only 2 cutoffs of 2.5e-4
        Particles q;
        q.add({1e-4, 1e-3, 0}, 1e-4, 1539.0);
        NeighbourList list;
        std::vector<std::uint32_t> n2o;
        rebuild_neighbour_list(q, b, 5e-5, list, n2o);
      },
      {"periodic axis x has length 0.0005", "shorter than 3 cutoffs"}, "short periodic axis");
  expect_input_error(
      [&] {
        ContactCase c;
        c.model = ContactModelKind::luding;
        c.dt = 1e-6; // collision time pi sqrt(m/2 / k2max) = 6.3e-6 s: dt must be <= 6.3e-7 s
        run_contact_case(c, false);
      },
      {"dt = 1e-06 is unsafe", "--force-dt"}, "unsafe dt");
  ContactCase forced;
  forced.model = ContactModelKind::luding;
  forced.dt = 1e-6;
  forced.duration = 1e-5;
  EXPECT_NO_THROW(run_contact_case(forced, true)); // --force-dt runs anyway
}

// Reuse of beds and traces by `dosator validate` keys on the meaning of the configuration, not its layout:
// the table the run reads, overrides applied.
TEST(SameConfiguration, IgnoresCommentsAndNumberLayoutButNotValues) {
  const std::string a =
      "# run 8\nmodel = \"luding\"\ndt = 1e-7\n[process]\nmachine_speed = 2500\ngap = 0.6e-3\n"
      "[particles]\ndiameters = [100e-6, 130e-6]\n";
  const std::string b =
      "# GENERATED\nmodel = \"luding\"\ndt = 1e-07 # s\n\n[process]\nmachine_speed = 2500.0\n"
      "gap = 6e-4\n[particles]\ndiameters = [1.0e-4, 1.3e-4]\n";
  EXPECT_TRUE(dosator::same_configuration(a, b));
  EXPECT_TRUE(dosator::same_configuration(a + "\n# --set dt=2e-7", b + "\n# --set dt=2e-7"));
  EXPECT_FALSE(dosator::same_configuration(a + "\n# --set dt=2e-7", b));
  EXPECT_FALSE(dosator::same_configuration(a + "\n# --set dt=2e-7", b + "\n# --set dt=3e-7"));
  std::string c = b;
  c.replace(c.find("2500.0"), 6, "2501.0");
  EXPECT_FALSE(dosator::same_configuration(a, c));
  EXPECT_FALSE(dosator::same_configuration(a, b + "seed = 1\n")); // extra key
  EXPECT_FALSE(dosator::same_configuration(a, "model = \"hertz\"\n" + b.substr(b.find("dt"))));
  EXPECT_FALSE(dosator::same_configuration("model = \"luding\"\n", "model = 1\n")); // type differs
  EXPECT_FALSE(dosator::same_configuration("x = [", "x = [ "));                     // not TOML: verbatim only
  EXPECT_TRUE(dosator::same_configuration("x = [", "x = ["));
}

// An override is compared by what it does: a file and another file with an override that makes it the
// first are the same run (a study point that is a Table 4 run); an override that changes a value is not.
TEST(SameConfiguration, ComparesTheConfigurationTheOverridesMake) {
  const std::string run8 = "model = \"luding\"\n[process]\nmachine_speed = 2500.0\ngap = 0.6e-3\n";
  const std::string run7 = "model = \"luding\"\n[process]\nmachine_speed = 500.0\ngap = 0.6e-3\n";
  EXPECT_TRUE(dosator::same_configuration(run7, run8 + "\n# --set process.machine_speed=500.0"));
  EXPECT_TRUE(dosator::same_configuration(run8 + "\n# --set process.gap=6e-04", run8));
  EXPECT_FALSE(dosator::same_configuration(run8 + "\n# --set process.gap=8e-04", run8));
  // In order, the last of one key wins.
  EXPECT_TRUE(
      dosator::same_configuration(run8 + "\n# --set process.gap=8e-04\n# --set process.gap=6e-4", run8));
  EXPECT_FALSE(
      dosator::same_configuration(run8 + "\n# --set process.gap=6e-4\n# --set process.gap=8e-04", run8));
  // A new key, a new table, a bare word (a string, as the reader takes it).
  EXPECT_TRUE(dosator::same_configuration("seed = 3\n" + run8, run8 + "\n# --set seed=3"));
  EXPECT_TRUE(
      dosator::same_configuration(run8 + "[bed]\nheight = 5e-3\n", run8 + "\n# --set bed.height=0.005"));
  EXPECT_TRUE(dosator::same_configuration("model = \"hertz\"\n", "model = \"luding\"\n# --set model=hertz"));
  EXPECT_FALSE(dosator::same_configuration(run8 + "\n# --set process=1",
                                           run8 + "\n# --set process=1 ")); // cannot apply
}

// Issue 14: a configuration that is not a regular file is refused by name: a directory (read as an empty
// table, all defaults, before), a FIFO (would block in open(2): refused from stat(2), so this test would
// hang rather than fail if it were opened) and a character device (/dev/null: an empty configuration is
// never meant, so it is refused like the others).
TEST(Validation, ConfigurationThatIsNotARegularFileRejected) {
  const fs::path dir = fs::temp_directory_path() / ("dosator_config_kinds_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path fifo = dir / "case.toml";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::vector<std::pair<fs::path, std::string>> cases = {
      {dir, "is a directory"}, {fifo, "is a FIFO"}, {"/dev/null", "is a character device"}};
  for (const auto& [path, kind] : cases) {
    for (const std::function<void()>& read : std::vector<std::function<void()>>{
             [&] { ConfigReader r(path, {}); }, [&] { (void)load_contact_case(path, {}); },
             [&] { (void)configuration_text(path, {}); }}) {
      const std::string msg = input_error_of(read);
      EXPECT_NE(msg.find(path.string()), std::string::npos) << msg;
      EXPECT_NE(msg.find(kind), std::string::npos) << msg;
    }
  }
  fs::remove_all(dir);
}

// Issue 14: an output that is one of the inputs (the same path, another spelling of it, a hard link, a
// symlink) is refused naming both options and the file; so are two outputs that are one file, an existing
// output that is not a regular file, and an output whose folder does not exist. Different files pass.
TEST(Validation, OutputThatIsAnInputRejected) {
  const fs::path dir = fs::temp_directory_path() / ("dosator_same_file_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "sub");
  const fs::path in = dir / "bed.h5";
  std::ofstream(in) << "bed";
  fs::create_hard_link(in, dir / "hard.h5");
  fs::create_symlink(in, dir / "soft.h5");
  const std::vector<fs::path> same = {in, dir / "sub" / ".." / "bed.h5", dir / "hard.h5", dir / "soft.h5"};
  for (const fs::path& out : same) {
    const std::string msg = input_error_of([&] { check_files({{"--bed", in}}, {{"--out", out}}); });
    EXPECT_NE(msg.find("--out '" + out.string() + "' is the same file as the input --bed '" + in.string()),
              std::string::npos)
        << msg;
  }
  EXPECT_NE(input_error_of([&] {
              check_files({}, {{"--out", dir / "t.h5"}, {"the checkpoint", dir / "t.h5"}});
            }).find("is the same file as the output --out"),
            std::string::npos);
  EXPECT_NE(input_error_of([&] {
              check_files({}, {{"--out", dir / "sub"}});
            }).find("is a directory"),
            std::string::npos);
  EXPECT_NE(input_error_of([&] {
              check_files({}, {{"--out", dir / "missing" / "t.h5"}});
            }).find("folder"),
            std::string::npos);
  EXPECT_NE(input_error_of([&] {
              check_files({{"BED", dir / "sub"}}, {});
            }).find("the input BED is a directory"),
            std::string::npos);
  EXPECT_EQ(input_error_of([&] {
              check_files({{"--bed", in}}, {{"--out", dir / "out.h5"}, {"--csv", "rel.csv"}});
            }),
            "(no InputError)");
  EXPECT_TRUE(same_file(in, dir / "hard.h5"));
  EXPECT_FALSE(same_file(in, dir / "out.h5"));
  fs::remove_all(dir);
}
