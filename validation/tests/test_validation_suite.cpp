// Unit tests of the validation machinery (label unit): Table 4 arithmetic against the thesis' own columns,
// the suite manifest reader (the committed manifests and synthetic ones), the run selection, and the trace
// comparison on tiny synthetic traces.
#include "dosator/error.hpp"
#include "dosator/io/config.hpp"
#include "dosator/io/trace_file.hpp"
#include "dosator/validation/validation.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

namespace fs = std::filesystem;
using namespace dosator;
using namespace dosator::validation;

namespace {

const fs::path validation_dir = DOSATOR_VALIDATION_DIR;

class TempDir {
public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path = fs::temp_directory_path() /
           ("dosator_validation_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  fs::path path;
};

void write(const fs::path& p, const std::string& text) {
  std::ofstream(p) << text;
}

double round2(double x) {
  return std::round(x * 100.0) / 100.0;
}

} // namespace

// ---- Table 4 ----------------------------------------------------------------------------------------------

TEST(Table4, ThesisMeanDeviationsAreReproduced) {
  const std::vector<Table4Row> rows = read_table4(validation_dir / "table4-validation.csv");
  ASSERT_EQ(rows.size(), 12u);
  std::vector<double> hertz, luding;
  for (const Table4Row& r : rows) {
    hertz.push_back(r.hertz_dev_pct);
    luding.push_back(r.luding_dev_pct);
  }
  // The thesis' Table 4 / Section 3.3: mean |deviation| 6.62 % (Hertz), 4.14 % (Luding).
  EXPECT_DOUBLE_EQ(round2(mean_abs(hertz)), 6.62);
  EXPECT_DOUBLE_EQ(round2(mean_abs(luding)), 4.14);
}

TEST(Table4, DeviationFromThePrintedMassesAgreesWithinTheirRounding) {
  // The printed masses are rounded to 0.1 mg, the deviations were computed from unrounded masses: our
  // deviation of the printed mass may differ by 0.05 mg / m_exp (plus the deviation's own 0.005 %).
  for (const Table4Row& r : read_table4(validation_dir / "table4-validation.csv")) {
    const double bound = 100.0 * 0.05 / r.experiment_mg + 0.005 + 1e-9;
    EXPECT_NEAR(deviation_pct(r.hertz_mg, r.experiment_mg), r.hertz_dev_pct, bound)
        << "run " << r.run << " Hertz";
    EXPECT_NEAR(deviation_pct(r.luding_mg, r.experiment_mg), r.luding_dev_pct, bound)
        << "run " << r.run << " Luding";
  }
  EXPECT_DOUBLE_EQ(deviation_pct(19.6, 19.6), 0.0);
  EXPECT_NEAR(deviation_pct(11.0, 10.0), 10.0, 1e-12);
  EXPECT_DOUBLE_EQ(mean_abs({}), 0.0);
  EXPECT_DOUBLE_EQ(mean_abs({-1.0, 3.0}), 2.0);
}

TEST(Table4, ReportTableHasTheThesisColumnsAndMeans) {
  std::vector<ReportRow> rows;
  for (const Table4Row& r : read_table4(validation_dir / "table4-validation.csv")) {
    ReportRow row;
    row.table4 = r;
    if (r.run == 8) row.luding_mg = 19.9; // on the experiment: deviation 0
    if (r.run == 1) row.luding_mg = 6.6;  // +10 %
    rows.push_back(row);
  }
  const std::string t = report_table(rows);
  EXPECT_NE(
      t.find("| 8 | 2500 | 3.4 | 2.5 | 5 | 19.9 | 19.1 | -4.07 | - | - | 19.6 | -1.70 | 19.90 | +0.00 |"),
      std::string::npos)
      << t;
  EXPECT_NE(t.find("| 5.7 | -5.03 | 6.60 | +10.00 |"), std::string::npos) << t;
  // Mean row: thesis Hertz 6.62, engine Hertz none, thesis Luding 4.14, engine Luding (10 + 0)/2 = 5.00.
  EXPECT_NE(t.find("| 6.62 | | - | | 4.14 | | 5.00 |"), std::string::npos) << t;
}

TEST(Table4, BadFilesAreInputErrors) {
  TempDir d;
  write(d.path / "a.csv", "# comment\nrun,n_cph\n1,2500\n");
  EXPECT_THROW(read_table4(d.path / "a.csv"), InputError); // missing columns
  const std::string columns = "run,n_cph,d_mm,cl_mm,h_mm,experiment_mg,hertz_mg,hertz_dev_pct,luding_mg,"
                              "luding_dev_pct\n";
  write(d.path / "b.csv", columns + "1,2500,x,2.5,5,6,5.5,-8,5.7,-5\n");
  try {
    read_table4(d.path / "b.csv");
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("b.csv:2: column d_mm"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_table4(d.path / "missing.csv"), InputError);
}

// ---- manifests --------------------------------------------------------------------------------------------

TEST(Manifest, CommittedSuitesAreComplete) {
  struct Expect {
    const char* name;
    std::size_t runs, beds;
  };
  for (const Expect& e : {Expect{"ci", 12, 3}, Expect{"ci-hertz", 12, 3}, Expect{"full", 24, 14}}) {
    const Suite s = load_suite(suite_manifest(validation_dir, e.name));
    EXPECT_EQ(s.name, e.name);
    EXPECT_EQ(s.runs.size(), e.runs) << e.name;
    EXPECT_EQ(s.beds.size(), e.beds) << e.name;
    EXPECT_TRUE(fs::exists(s.table4)) << s.table4;
    std::set<std::pair<int, std::string>> seen;
    for (const RunEntry& r : s.runs) {
      EXPECT_TRUE(seen.insert({r.table4_run, r.model}).second) << r.name;
      EXPECT_GE(r.table4_run, 1);
      EXPECT_LE(r.table4_run, 12);
      EXPECT_GT(r.estimated_cost(), 0) << r.name;
      EXPECT_NE(r.bed.find(r.model), std::string::npos) << r.name << " uses " << r.bed;
    }
    for (const BedEntry& b : s.beds)
      EXPECT_GT(b.estimated_cost(), 0) << b.name;
    EXPECT_EQ(s.reference_dir.empty(), std::string(e.name) == "full") << e.name;
    EXPECT_EQ(s.store_dir.empty(), std::string(e.name) != "full") << e.name; // only the report keeps traces
    EXPECT_EQ(s.tolerance.rel, 0.0);
    EXPECT_EQ(s.tolerance.abs, 0.0);
  }
}

// The plan's bed estimate against a measured bed (validation/report/NOTES.md; made 2026-12-23 with git
// 8799004, the same particle count as the 4.5 mm seed-8 bed of the box study, validation/sensitivity/):
// bed_luding_h5_box4p5 inserted 27,659 particles and settled after 154,000 steps of 1e-7 s, 4.26e9
// particle-steps. The estimate is the inserted column falling at v_set plus 2 ms of relaxation (its one
// constant, read off the h = 5 mm Luding and Hertz beds of 8 mm, so this guards the formula and the manifest
// in another box, not an independent prediction); 15 %: the spread of the settling times of the h = 5 mm
// Luding beds (14.0-15.4 ms) plus the fill factor's rounding of the inserted count (1.163 measured, 1.2
// taken).
TEST(Suite, BedEstimateMatchesAMeasuredBed) {
  const Suite s = load_suite(suite_manifest(validation_dir, "full"));
  const BedEntry& b = s.bed("bed_luding_h5_box4p5");
  EXPECT_NEAR(b.estimated_cost() / (27659.0 * 154000.0), 1.0, 0.15);
  EXPECT_NEAR(b.estimated_particles / 27659.0, 1.0, 0.05);
}

// The full suite's box per tube and bed height (validation/README.md, "Scales"; sensitivity/README.md,
// "Box"): every run's bed box is its outer tube diameter + 2 x margin, rounded up to 0.5 mm, square; the
// margin is 1.0 mm at h = 5 mm (runs 1 and 8 converged there against 2.75 mm) and 2.75 mm for the taller
// beds, which no box run has checked; the doses run at the dt of the dt study (2e-7 s), the beds at 1e-7 s.
TEST(Manifest, FullSuiteBoxPerTubeAndTimeSteps) {
  const Suite s = load_suite(suite_manifest(validation_dir, "full"));
  const double step = 0.5e-3;
  std::set<double> boxes;
  for (const RunEntry& r : s.runs) {
    ConfigReader run(r.config, {});
    ConfigReader bed(s.bed(r.bed).config, {});
    const double outer = run.number("tube.inner_diameter", 0) + 2 * run.number("tube.wall_thickness", 0);
    const double box_x = bed.number("box.size_x", 0), box_y = bed.number("box.size_y", 0);
    const double margin = bed.number("bed.height", 0) <= 5e-3 ? 1.0e-3 : 2.75e-3;
    EXPECT_EQ(box_x, box_y) << r.bed;
    EXPECT_GE(box_x, outer + 2 * margin - 1e-12) << r.name << " in " << r.bed;
    EXPECT_LT(box_x, outer + 2 * margin + step) << r.name << " in " << r.bed;
    EXPECT_NEAR(std::remainder(box_x, step), 0.0, 1e-12) << r.bed;
    EXPECT_EQ(run.number("dt", 0), 2e-7) << r.name;
    EXPECT_EQ(bed.number("dt", 0), 1e-7) << r.bed;
    boxes.insert(box_x);
  }
  // h = 5 mm: d = 1.9, 3.4 mm; h = 10, 12.5 mm: d = 1.9, 2.8, 3.4 mm (Table 4)
  EXPECT_EQ(boxes, (std::set<double>{4.5e-3, 6e-3, 8e-3, 9e-3, 9.5e-3}));
}

TEST(Manifest, SyntheticManifestAndErrors) {
  TempDir d;
  write(d.path / "bed.toml", "");
  write(d.path / "run.toml", "");
  const std::string head = "suite = \"t\"\ntable4 = \"../x.csv\"\nreference = \"ref\"\n";
  const std::string bed = "[[bed]]\nname = \"b\"\nconfig = \"bed.toml\"\n";
  const std::string run =
      "[[run]]\nname = \"r\"\ntable4_run = 8\nmodel = \"luding\"\nbed = \"b\"\nconfig = \"run.toml\"\n"
      "estimated_particles = 10\nestimated_steps = 20\n";
  write(d.path / "ok.toml", head + "[tolerance]\nrel = 1e-12\n" + bed + run);
  const Suite s = load_suite(d.path / "ok.toml");
  EXPECT_EQ(s.name, "t");
  EXPECT_EQ(s.reference_dir, (d.path / "ref").lexically_normal());
  EXPECT_EQ(s.table4, (d.path / ".." / "x.csv").lexically_normal());
  EXPECT_EQ(s.tolerance.rel, 1e-12);
  ASSERT_EQ(s.runs.size(), 1u);
  EXPECT_EQ(s.runs[0].table4_run, 8);
  EXPECT_EQ(s.runs[0].estimated_cost(), 200.0);
  EXPECT_EQ(s.runs[0].config, (d.path / "run.toml").lexically_normal());

  auto expect_error = [&](const std::string& text, const std::string& part) {
    write(d.path / "bad.toml", text);
    try {
      load_suite(d.path / "bad.toml");
      ADD_FAILURE() << "no error for: " << part;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  expect_error(head + "colour = 1\n" + bed + run, "unknown key \"colour\"");
  expect_error(head + bed + run + "extra = 1\n", "unknown key \"extra\"");
  expect_error(head + bed + bed + run, "used twice");
  expect_error(head + run, "no bed named \"b\"");
  expect_error(head + bed, "lists no [[run]]");
  expect_error(
      head + bed +
          "[[run]]\nname = \"r\"\ntable4_run = 8\nmodel = \"dem\"\nbed = \"b\"\nconfig = \"run.toml\"\n",
      "model must be");
  expect_error(
      head + bed +
          "[[run]]\nname = \"r\"\ntable4_run = 8\nmodel = \"luding\"\nbed = \"b\"\nconfig = \"no.toml\"\n",
      "no such file");
  expect_error(head + "[tolerance]\nrel = -1\n" + bed + run, "must be >= 0");
  expect_error("suite = \n", "bad.toml:1");
  EXPECT_THROW(load_suite(d.path / "none.toml"), InputError);
  EXPECT_THROW(suite_manifest(validation_dir, "../x"), InputError);
}

// [[scatter]]: a measured bed-to-bed scatter and the report's reading of deviations against it. The four
// masses are run 1's four beds (validation/sensitivity/README.md); mean and sample sd by numpy: 5.64875 mg,
// 1.26659 %.
TEST(Manifest, ScatterEntriesAndTheReadingOfDeviations) {
  TempDir d;
  write(d.path / "bed.toml", "");
  write(d.path / "run.toml", "");
  const std::string head = "suite = \"t\"\ntable4 = \"../x.csv\"\n";
  const std::string body = "[[bed]]\nname = \"b\"\nconfig = \"bed.toml\"\n"
                           "[[run]]\nname = \"r\"\ntable4_run = 1\nmodel = \"luding\"\nbed = \"b\"\n"
                           "config = \"run.toml\"\n";
  const std::string scatter = "[[scatter]]\nmodel = \"luding\"\nruns = [1, 2]\n"
                              "finals_mg = [5.697, 5.585, 5.723, 5.590]\nwhat = \"run 1, four seeds\"\n";
  write(d.path / "ok.toml", head + body + scatter);
  const Suite s = load_suite(d.path / "ok.toml");
  ASSERT_EQ(s.scatter.size(), 1u);
  EXPECT_NEAR(s.scatter[0].mean_mg(), 5.64875, 1e-12);
  EXPECT_NEAR(100 * s.scatter[0].relative_sd(), 1.2665918, 1e-6);
  EXPECT_EQ(s.scatter_for("luding", 2), &s.scatter[0]);
  EXPECT_EQ(s.scatter_for("luding", 8), nullptr);
  EXPECT_EQ(s.scatter_for("hertz", 1), nullptr);

  auto row = [](int run, double experiment, std::optional<double> luding) {
    ReportRow r;
    r.table4.run = run;
    r.table4.experiment_mg = experiment;
    r.luding_mg = luding;
    return r;
  };
  // run 1: -5.00 % = 3.9 sd (outside); run 2: -0.88 % = 0.7 sd (within); run 8: no yardstick; run 3 not run.
  const std::string t = scatter_section(
      s, {row(1, 6.0, 5.7), row(2, 5.7, 5.65), row(3, 6.3, std::nullopt), row(8, 19.9, 19.44)});
  EXPECT_NE(t.find("| luding | run 1, four seeds | 4 | 5.697, 5.585, 5.723, 5.590 | 5.649 | 1.27 | 1, 2 |"),
            std::string::npos)
      << t;
  EXPECT_NE(t.find("| 1 | luding | -5.00 | 1.27 | 3.9 | outside the scatter |"), std::string::npos) << t;
  EXPECT_NE(t.find("| 2 | luding | -0.88 | 1.27 | 0.7 | within the scatter |"), std::string::npos) << t;
  EXPECT_NE(t.find("| 8 | luding | -2.31 | - | - | no scatter measured for this run |"), std::string::npos)
      << t;
  EXPECT_EQ(t.find("| 3 |"), std::string::npos) << t;
  // A suite without [[scatter]] has no such section.
  write(d.path / "none.toml", head + body);
  EXPECT_EQ(scatter_section(load_suite(d.path / "none.toml"), {row(1, 6.0, 5.7)}), "");

  auto expect_error = [&](const std::string& entry, const std::string& part) {
    write(d.path / "bad.toml", head + body + entry);
    try {
      load_suite(d.path / "bad.toml");
      ADD_FAILURE() << "no error for: " << part;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  const std::string m = "[[scatter]]\nmodel = \"luding\"\nwhat = \"w\"\n";
  expect_error(m + "runs = [1]\nfinals_mg = [5.7]\n", "[[scatter]] #1: finals_mg needs two beds or more");
  expect_error(m + "runs = [1]\nfinals_mg = [5.7, -1]\n", "finals_mg must be masses > 0");
  expect_error(m + "runs = [1]\nfinals_mg = [5.7, 5.7, 5.7]\n", "finals_mg are all equal: no spread");
  expect_error(m + "runs = [1.5]\nfinals_mg = [5.7, 5.6]\n", "runs must be Table 4 run numbers >= 1");
  expect_error(m + "runs = [1]\nfinals_mg = [5.7, \"x\"]\n", "finals_mg must be an array of finite numbers");
  expect_error(m + "runs = [1]\nfinals_mg = [5.7, 5.6]\nseed = 3\n", "unknown key \"seed\"");
  expect_error(scatter + scatter, "[[scatter]] #2: run 1 (luding) has a scatter already");
  expect_error("[[scatter]]\nmodel = \"dem\"\nruns = [1]\nfinals_mg = [1, 2]\nwhat = \"w\"\n",
               "model must be");
}

TEST(Manifest, RunListAndSelection) {
  EXPECT_EQ(parse_run_list("1,8"), (std::vector<int>{1, 8}));
  EXPECT_EQ(parse_run_list("8, 1,10-12,8"), (std::vector<int>{1, 8, 10, 11, 12}));
  EXPECT_THROW(parse_run_list("x"), InputError);
  EXPECT_THROW(parse_run_list("1,,2"), InputError);
  EXPECT_THROW(parse_run_list("3-1"), InputError);
  EXPECT_THROW(parse_run_list("0"), InputError);
  const Suite full = load_suite(suite_manifest(validation_dir, "full"));
  EXPECT_EQ(select_runs(full, {1, 8}, "all").size(), 4u);
  const std::vector<RunEntry> l = select_runs(full, {1, 8}, "luding");
  ASSERT_EQ(l.size(), 2u);
  EXPECT_EQ(l[0].name, "run01_luding");
  EXPECT_EQ(l[1].name, "run08_luding");
  EXPECT_EQ(select_runs(full, {}, "hertz").size(), 12u);
  EXPECT_THROW(select_runs(full, {13}, "all"), InputError);
  EXPECT_THROW(select_runs(full, {}, "dem"), InputError);
  const Suite ci = load_suite(suite_manifest(validation_dir, "ci"));
  EXPECT_THROW(select_runs(ci, {}, "hertz"), InputError); // the ci suite has only Luding runs
}

// ---- comparison -------------------------------------------------------------------------------------------

namespace {

Trace synthetic(double perturb_mass = 0, std::size_t at = 2) {
  Trace t;
  t.add("t", {0.0, 1e-4, 2e-4, 3e-4}, "s");
  t.add("mass", {0.0, 1e-6, 2e-6, 3e-6}, "kg");
  t.add("pressure", {0.0, 10.0, 20.0, 15.0}, "Pa");
  if (perturb_mass != 0) t.columns[1][at] += perturb_mass;
  return t;
}

} // namespace

TEST(Compare, IdenticalTracesAreBitwise) {
  const TraceComparison c = compare_traces(synthetic(), synthetic(), Tolerance{});
  EXPECT_TRUE(c.passes());
  EXPECT_TRUE(c.bitwise());
  EXPECT_EQ(c.datasets.size(), 3u);
  EXPECT_DOUBLE_EQ(c.new_final_mass, 3e-6);
  EXPECT_NE(c.describe("run08").find("PASS run08: 3 datasets x 4 samples bitwise identical"),
            std::string::npos)
      << c.describe("run08");
}

TEST(Compare, OneUlpFailsExactButPassesATinyTolerance) {
  Trace b = synthetic();
  b.columns[1][2] = std::nextafter(b.columns[1][2], 1.0);
  const TraceComparison exact = compare_traces(synthetic(), b, Tolerance{});
  EXPECT_FALSE(exact.passes());
  const DatasetDiff& m = exact.datasets[1];
  EXPECT_EQ(m.name, "mass");
  ASSERT_TRUE(m.first.has_value());
  EXPECT_EQ(*m.first, 2u);
  EXPECT_EQ(m.differing, 1u);
  EXPECT_DOUBLE_EQ(m.first_time, 2e-4);
  EXPECT_GT(m.max_rel, 0.0);
  EXPECT_LT(m.max_rel, 1e-15);
  EXPECT_TRUE(exact.datasets[0].passes());
  const TraceComparison tiny = compare_traces(synthetic(), b, Tolerance{1e-12, 0});
  EXPECT_TRUE(tiny.passes());
  EXPECT_FALSE(tiny.bitwise());
  EXPECT_NE(tiny.describe("r").find("within the tolerance"), std::string::npos);
}

TEST(Compare, ReadableDiffNamesTheFirstSampleAndTheMassChange) {
  const TraceComparison c = compare_traces(synthetic(), synthetic(0.5e-6, 3), Tolerance{1e-12, 0});
  ASSERT_FALSE(c.passes());
  const std::string text = c.describe("run08_luding");
  EXPECT_NE(text.find("FAIL run08_luding: 1 of 3 datasets differ"), std::string::npos) << text;
  EXPECT_NE(text.find("final mass: 3.000000 mg (reference) -> 3.500000 mg (new), +16.67 %"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("mass"), std::string::npos);
  EXPECT_NE(text.find("#3 t = 0.3000 ms"), std::string::npos) << text;
  EXPECT_EQ(text.find("pressure"), std::string::npos) << "passing datasets are listed only with verbose";
  EXPECT_NE(c.describe("x", true).find("pressure"), std::string::npos);
  EXPECT_NEAR(c.datasets[1].max_abs, 0.5e-6, 1e-18);
  EXPECT_NEAR(c.datasets[1].max_rel, 0.5 / 3.5, 1e-12);
}

TEST(Compare, LengthAndDatasetMismatches) {
  Trace shorter = synthetic();
  for (auto& col : shorter.columns)
    col.pop_back();
  const TraceComparison c = compare_traces(synthetic(), shorter, Tolerance{1, 1});
  EXPECT_FALSE(c.passes()); // a shorter trace never passes, whatever the tolerance
  ASSERT_TRUE(c.datasets[0].first.has_value());
  EXPECT_EQ(*c.datasets[0].first, 3u);
  EXPECT_NE(c.describe("r").find("4/3"), std::string::npos) << c.describe("r");

  Trace extra = synthetic();
  extra.add("new_quantity", {1, 2, 3, 4});
  const TraceComparison e = compare_traces(synthetic(), extra, Tolerance{});
  EXPECT_FALSE(e.passes());
  EXPECT_FALSE(e.datasets.back().in_reference);
  EXPECT_NE(e.describe("r").find("new only"), std::string::npos);
  const TraceComparison m = compare_traces(extra, synthetic(), Tolerance{});
  EXPECT_FALSE(m.passes());
  EXPECT_NE(m.describe("r").find("missing"), std::string::npos);

  Trace nan = synthetic();
  nan.columns[2][1] = std::nan("");
  EXPECT_TRUE(compare_traces(nan, nan, Tolerance{}).bitwise());
  EXPECT_FALSE(compare_traces(synthetic(), nan, Tolerance{1, 1}).passes());
}

TEST(Compare, HdfRoundTripIsBitwise) {
  TempDir d;
  Trace t = synthetic();
  t.columns[2][3] = 1.0 / 3.0;
  write_trace(d.path / "a.h5", t);
  EXPECT_TRUE(compare_traces(t, read_trace(d.path / "a.h5"), Tolerance{}).bitwise());
}
