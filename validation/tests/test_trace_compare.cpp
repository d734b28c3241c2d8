// `dosator compare` (trace_compare.hpp): the position matching against analytic profiles, the difference
// statistics of synthetic traces with a known offset, the scatter and its verdict, the refusals, and two of
// the committed ci references (a trace against itself; run 1 against run 2).
#include "dosator/validation/trace_compare.hpp"

#include "dosator/error.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <unistd.h>

#ifndef DOSATOR_VALIDATION_DIR
#define DOSATOR_VALIDATION_DIR "validation"
#endif

namespace fs = std::filesystem;

namespace dosator::validation {
namespace {

constexpr double z0 = 3.5e-3, z_e = 0.6e-3; // start height and gap of the ci runs [m]

// One dip of the sinusoidal profile (Eq. 26-27 in shape): z0 at t = 0 and t = 1, z_e at t = 1/2, n samples.
std::vector<double> dip(std::size_t n) {
  std::vector<double> z(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / static_cast<double>(n - 1);
    z[i] = z_e + (z0 - z_e) * 0.5 * (1 + std::cos(2 * std::numbers::pi * t));
  }
  z.front() = z.back() = z0;
  return z;
}

// A trace of one dip with the quantity q = f(z) while dipping and g(z) while withdrawing.
template <class F, class G>
Trace trace_of(const std::vector<double>& z, F f, G g) {
  Trace t;
  std::vector<double> time(z.size()), q(z.size());
  const std::size_t bottom = bottom_sample(z);
  for (std::size_t i = 0; i < z.size(); ++i) {
    time[i] = 1e-4 * static_cast<double>(i);
    q[i] = i <= bottom ? f(z[i]) : g(z[i]);
  }
  t.add("t", time, "s");
  t.add("z", z, "m");
  t.add("mass", q, "kg");
  return t;
}

const QuantityDiff& quantity(const PositionComparison& c, const std::string& name) {
  for (const QuantityDiff& q : c.quantities)
    if (q.name == name) return q;
  throw std::out_of_range(name);
}

TEST(TraceCompare, InterpolationOfAQuadraticProfileIsWithinTheLinearInterpolationBound) {
  // B (coarse) holds z^2 while dipping and 2 z^2 - z_e^2 while withdrawing (one value at the bottom, as a
  // trace has; elsewhere the phases differ by up to z0^2 - z_e^2 ~ 1e-5, so a comparison that mixed them
  // would show it). Linear interpolation of f between samples h apart errs by at most h^2 / 8 max|f''| (f'' =
  // 2 and 4), so A (fine, the exact profile) and B differ by at most that.
  const std::vector<double> za = dip(401), zb = dip(37);
  auto f = [](double z) { return z * z; };
  auto g = [](double z) { return 2 * z * z - z_e * z_e; };
  const PositionComparison c = compare_by_position(trace_of(za, f, g), trace_of(zb, f, g), "A", "B");
  double h = 0;
  for (std::size_t i = 0; i + 1 < zb.size(); ++i)
    h = std::max(h, std::fabs(zb[i + 1] - zb[i]));
  const QuantityDiff& q = quantity(c, "mass");
  EXPECT_EQ(c.outside, 0u); // both start and end at z0 and reach z_e
  EXPECT_EQ(q.compared, za.size());
  EXPECT_GT(q.max_abs, 0.0);                        // the coarse trace is not exact between its samples...
  EXPECT_LE(q.max_abs, h * h / 8 * 4 * (1 + 1e-9)); // ...but within the bound
  // A linear profile is interpolated exactly, up to rounding (a few ulps of values ~1e-3).
  auto lin = [](double z) { return 3 * z + 1e-3; };
  const PositionComparison l = compare_by_position(trace_of(za, lin, lin), trace_of(zb, lin, lin), "A", "B");
  EXPECT_LE(quantity(l, "mass").max_abs, 1e-17);
}

TEST(TraceCompare, ATraceAgainstItselfMeetsItsOwnSamplesExactly) {
  // With a dwell at the bottom (three samples at z_e) and at the end (settle_after: four at z0): the k-th
  // sample of a dwell meets the k-th, so every value is its own, bitwise.
  std::vector<double> z = dip(41);
  z.insert(z.begin() + 20, 2, z[20]);
  z.insert(z.end(), 3, z0);
  auto f = [](double x) { return std::sin(1e3 * x); };
  auto g = [](double x) { return std::cos(1e3 * x); };
  Trace t = trace_of(z, f, g);
  for (std::size_t i = 0; i < z.size(); ++i) // a value that changes during the dwells too
    t.columns[2][i] += 1e-3 * static_cast<double>(i);
  const PositionComparison c = compare_by_position(t, t, "A", "A");
  const QuantityDiff& q = quantity(c, "mass");
  EXPECT_EQ(q.compared, z.size());
  EXPECT_EQ(q.max_abs, 0.0);
  EXPECT_EQ(q.final_difference(), 0.0);
  for (std::size_t i = 0; i < z.size(); ++i) {
    EXPECT_EQ(c.matches[i].lower, i);
    EXPECT_EQ(c.matches[i].upper, i);
  }
}

TEST(TraceCompare, AKnownOffsetGivesItsDifferencesAndWhere) {
  // B = A's profile + 2e-7 everywhere, sampled differently; A also has a bump of 5e-7 at one sample of the
  // withdrawal: the largest |A - B| is 3e-7 there, the final difference -2e-7.
  const std::vector<double> za = dip(201), zb = dip(150);
  auto lin = [](double z) { return 1e-3 * z; };
  Trace a = trace_of(za, lin, lin);
  const Trace b = trace_of(
      zb, [&](double z) { return lin(z) + 2e-7; }, [&](double z) { return lin(z) + 2e-7; });
  const std::size_t bump = 150;
  a.columns[2][bump] += 5e-7;
  const PositionComparison c = compare_by_position(a, b, "A", "B");
  const QuantityDiff& q = quantity(c, "mass");
  EXPECT_NEAR(q.max_abs, 3e-7, 1e-18); // values ~3.5e-6: rounding ~1e-21
  EXPECT_EQ(q.max_at, bump);
  EXPECT_FALSE(c.matches[bump].dipping);
  EXPECT_NEAR(q.final_difference(), -2e-7, 1e-18);
  EXPECT_NEAR(q.max_rel, 3e-7 / q.scale, 1e-15);
  EXPECT_NEAR(q.scale, lin(z0) + 2e-7, 1e-18); // the largest magnitude: B at the start height
}

TEST(TraceCompare, PositionsOutsideTheOtherTraceAreNotCompared) {
  // B starts 1 mm lower than A: A's first and last samples above B's start are outside in both phases.
  std::vector<double> zb = dip(51);
  for (double& z : zb)
    z = std::min(z, z0 - 1e-3);
  const std::vector<double> za = dip(51);
  auto f = [](double) { return 1.0; };
  const PositionComparison c = compare_by_position(trace_of(za, f, f), trace_of(zb, f, f), "A", "B");
  std::size_t above = 0;
  for (double z : za)
    above += z > z0 - 1e-3 ? 1 : 0;
  EXPECT_GT(above, 2u);
  EXPECT_EQ(c.outside, above);
  EXPECT_EQ(quantity(c, "mass").compared, za.size() - above);
}

TEST(TraceCompare, RefusesWhatIsNotOneDip) {
  auto f = [](double) { return 0.0; };
  std::vector<double> z = dip(21);
  z[3] = z[2] + 1e-6; // rises while dipping
  EXPECT_THROW(compare_by_position(trace_of(z, f, f), trace_of(dip(21), f, f), "A", "B"), InputError);
  z = dip(21);
  z[15] = std::nan("");
  EXPECT_THROW(check_one_dip(z, "A"), InputError);
  Trace no_z;
  no_z.add("t", {0.0, 1.0});
  no_z.add("mass", {0.0, 1.0});
  EXPECT_THROW(compare_by_position(no_z, trace_of(dip(21), f, f), "A", "B"), InputError);
  Trace grams = trace_of(dip(21), f, f);
  grams.units["mass"] = "g";
  EXPECT_THROW(compare_by_position(grams, trace_of(dip(21), f, f), "A", "B"), InputError);
}

TEST(TraceCompare, APartialTraceIsRefusedUnlessAllowed) {
  Trace t = trace_of(
      dip(11), [](double) { return 0.0; }, [](double) { return 0.0; });
  EXPECT_FALSE(check_finished(t, "A", false));
  t.number_attributes["partial"] = 1;
  try {
    check_finished(t, "run.h5", false);
    FAIL() << "a partial trace was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("run.h5: a partial trace"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(check_finished(t, "A", true));
}

TEST(TraceCompare, NamesQuantitiesOnlyOneHoldsAndAttributesThatDiffer) {
  auto f = [](double) { return 0.0; };
  Trace a = trace_of(dip(11), f, f), b = trace_of(dip(11), f, f);
  a.add("contacts", std::vector<double>(11, 0.0));
  b.add("piston_force", std::vector<double>(11, 0.0));
  a.number_attributes = {{"inner_diameter", 1.9e-3}, {"machine_speed", 2500}, {"steps", 10}, {"gap", 6e-4}};
  b.number_attributes = {{"inner_diameter", 3.4e-3}, {"machine_speed", 500}, {"steps", 50}, {"gap", 6e-4}};
  const PositionComparison c = compare_by_position(a, b, "A", "B");
  EXPECT_EQ(c.only_a, std::vector<std::string>{"contacts"});
  EXPECT_EQ(c.only_b, std::vector<std::string>{"piston_force"});
  EXPECT_EQ(c.geometry_differs, std::vector<std::string>{"inner_diameter"});
  EXPECT_EQ(c.others_differ, std::vector<std::string>{"machine_speed"}); // steps: bookkeeping
}

TEST(TraceCompare, FinalMassAgainstTheScatter) {
  // A - B = 0.3 mg. sd 0.1 mg each: sigma = 0.1 sqrt 2 = 0.141 mg, 2.12 sigma: outside; sd 0.2 mg: within.
  PositionComparison c;
  c.quantities.push_back(
      {.name = "mass", .unit = "kg", .compared = 10, .final_a = 2.5e-6, .final_b = 2.2e-6});
  const MassVerdict none = judge_final_mass(c, std::nullopt);
  EXPECT_FALSE(none.scatter_given);
  EXPECT_NE(none.line.find("no scatter given"), std::string::npos) << none.line;
  const MassVerdict narrow = judge_final_mass(c, scatter_from_mg(0.1));
  EXPECT_NEAR(narrow.sigma, 0.1e-6 * std::sqrt(2.0), 1e-20);
  EXPECT_FALSE(narrow.within);
  EXPECT_NE(narrow.line.find("OUTSIDE"), std::string::npos) << narrow.line;
  EXPECT_TRUE(judge_final_mass(c, scatter_from_mg(0.2)).within);
  EXPECT_THROW(scatter_from_mg(0), InputError);
  EXPECT_THROW(scatter_from_mg(-1), InputError);
  EXPECT_THROW(scatter_from_mg(INFINITY), InputError);
}

TEST(TraceCompare, ReadsTheSpreadOfAnEnsembleReport) {
  // The table as validation/src/ensemble_run.cpp writes it (its function `table`).
  const fs::path dir = fs::temp_directory_path() / ("dosator_trace_compare_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const fs::path report = dir / "report.md";
  std::ofstream(report)
      << "# Ensemble consistency test, suite ci\n\ntext\n\n"
         "| run | quantity | old: mean +- sd [mg] | new: mean +- sd [mg] | p (mean) | p (spread) | verdict "
         "|\n"
         "|---|---|---:|---:|---:|---:|---|\n"
         "| run01_luding | final mass | 2.3869 +- 0.1200 | 2.4000 +- 0.1600 | 0.5 | 0.7 | consistent |\n"
         "| run01_luding | mass at the bottom | 3.0 +- 0.3 | 3.1 +- 0.2 | 0.5 | 0.7 | consistent |\n"
         "| run08_luding | final mass | 8.0572 +- 0.3000 | 8.1000 +- 0.4000 | 0.5 | 0.7 | consistent |\n";
  const MassScatter s = scatter_from_ensemble_report(report, "run08_luding");
  EXPECT_DOUBLE_EQ(s.sd_a, 0.3e-6);
  EXPECT_DOUBLE_EQ(s.sd_b, 0.4e-6);
  const MassScatter by_stem = scatter_from_ensemble_report(report, "", {"x", "run01_luding"});
  EXPECT_DOUBLE_EQ(by_stem.sd_a, 0.12e-6);
  EXPECT_DOUBLE_EQ(by_stem.sd_b, 0.16e-6);
  EXPECT_THROW(scatter_from_ensemble_report(report, ""), InputError); // two runs, none named
  EXPECT_THROW(scatter_from_ensemble_report(report, "run05_luding"), InputError);
  EXPECT_THROW(scatter_from_ensemble_report(dir / "missing.md", ""), InputError);
  std::ofstream(dir / "other.md") << "# something else\n| a | b |\n";
  EXPECT_THROW(scatter_from_ensemble_report(dir / "other.md", ""), InputError);
  fs::remove_all(dir);
}

const fs::path reference_dir = fs::path(DOSATOR_VALIDATION_DIR) / "reference" / "ci";

TEST(TraceCompare, CiReferenceAgainstItselfDiffersNowhere) {
  const Trace t = read_trace(reference_dir / "run01_luding.h5");
  const PositionComparison c = compare_by_position(t, t, "A", "A");
  EXPECT_EQ(c.outside, 0u);
  EXPECT_TRUE(c.only_a.empty() && c.only_b.empty() && c.geometry_differs.empty());
  EXPECT_EQ(c.quantities.size(), t.names.size() - 3); // all but t, z, z_rel
  for (const QuantityDiff& q : c.quantities) {
    EXPECT_EQ(q.max_abs, 0.0) << q.name;
    EXPECT_EQ(q.final_difference(), 0.0) << q.name;
  }
}

TEST(TraceCompare, CiRunsOneAndTwoFinalMassIsTheirStoredDifference) {
  // Run 2 is run 1 at 500 instead of 2500 cph: the same bed and geometry, five times the samples.
  const Trace a = read_trace(reference_dir / "run01_luding.h5"),
              b = read_trace(reference_dir / "run02_luding.h5");
  const PositionComparison c = compare_by_position(a, b, "A", "B");
  EXPECT_TRUE(c.geometry_differs.empty());
  EXPECT_NE(std::find(c.others_differ.begin(), c.others_differ.end(), "machine_speed"),
            c.others_differ.end());
  const MassVerdict v = judge_final_mass(c, std::nullopt);
  EXPECT_NEAR(v.difference, a.column("mass").back() - b.column("mass").back(), 1e-12);
  EXPECT_EQ(c.outside, 0u); // both start at z0 and reach their lowest sample within ulps of z_e
}

} // namespace
} // namespace dosator::validation
