// The final-mass difference of two traces against a stated scatter (trace_compare.hpp): from --scatter, or
// from the table of a `dosator validate --ensemble` report (ensemble_run.cpp writes it).
#include "dosator/error.hpp"
#include "dosator/validation/trace_compare.hpp"
#include "text.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>

namespace dosator::validation {

namespace {

// The report's table header (ensemble_run.cpp, `table`): the columns this reader relies on.
constexpr const char* ensemble_header = "| run | quantity | old: mean +- sd [mg] | new: mean +- sd [mg] |";

struct EnsembleRow {
  std::string run;
  double sd_old_mg = 0, sd_new_mg = 0;
};

// "2.3869 +- 0.1234" -> 0.1234.
double sd_of(const std::string& cell, const std::string& where) {
  const std::size_t pm = cell.find("+-");
  if (pm == std::string::npos) throw InputError(where + ": \"" + cell + "\" is not 'mean +- sd'");
  return parse_number(trim(cell.substr(pm + 2)), where);
}

std::vector<EnsembleRow> final_mass_rows(const std::filesystem::path& report) {
  std::ifstream in(report);
  if (!in)
    throw InputError(report.string() +
                     ": cannot be read (--ensemble: a report.md of dosator validate --ensemble)");
  std::vector<EnsembleRow> rows;
  bool header = false;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.rfind(ensemble_header, 0) == 0) header = true;
    if (!header || line.rfind("| ", 0) != 0) continue;
    const std::vector<std::string> cells = split(line, '|'); // "", run, quantity, old, new, p, p, verdict, ""
    if (cells.size() < 5 || cells[2] != "final mass") continue;
    const std::string where = cat({report.string(), ":", std::to_string(number)});
    rows.push_back({cells[1], sd_of(cells[3], where), sd_of(cells[4], where)});
  }
  if (!header)
    throw InputError(report.string() + ": not a report of dosator validate --ensemble (no table '" +
                     ensemble_header + " ...')");
  return rows;
}

std::string run_names(const std::vector<EnsembleRow>& rows) {
  std::string s;
  for (const EnsembleRow& r : rows)
    s += (s.empty() ? "" : ", ") + r.run;
  return s;
}

} // namespace

MassScatter scatter_from_mg(double sd_mg) {
  if (!std::isfinite(sd_mg) || sd_mg <= 0)
    throw InputError(strprintf("--scatter %g: a standard deviation in mg, finite and > 0", sd_mg));
  return {sd_mg * 1e-6, sd_mg * 1e-6, strprintf("--scatter %g mg", sd_mg)};
}

MassScatter scatter_from_ensemble_report(const std::filesystem::path& report, const std::string& run,
                                         const std::vector<std::string>& defaults) {
  const std::vector<EnsembleRow> rows = final_mass_rows(report);
  if (rows.empty()) throw InputError(report.string() + ": no 'final mass' row in the ensemble table");
  auto row_of = [&](const std::string& name) {
    return std::find_if(rows.begin(), rows.end(), [&](const EnsembleRow& r) { return r.run == name; });
  };
  auto it = row_of(run);
  for (std::size_t k = 0; run.empty() && it == rows.end() && k < defaults.size(); ++k)
    it = row_of(defaults[k]);
  if (it == rows.end() && (!run.empty() || rows.size() > 1))
    throw InputError(cat({report.string(), ": ", run.empty() ? "several runs" : "no run '" + run + "'",
                          " in the ensemble table (", run_names(rows), "): name one with --ensemble-run"}));
  const EnsembleRow& r = it == rows.end() ? rows.front() : *it;
  if (!(r.sd_old_mg > 0) || !(r.sd_new_mg > 0))
    throw InputError(
        cat({report.string(), ": run ", r.run, ": a final-mass spread of 0 cannot judge a difference"}));
  return {r.sd_old_mg * 1e-6, r.sd_new_mg * 1e-6,
          cat({"the bed-seed spread of ", r.run, " in ", report.string(), " (its old and new engine)"})};
}

MassVerdict judge_final_mass(const PositionComparison& c, const std::optional<MassScatter>& scatter) {
  MassVerdict v;
  const auto mass = std::find_if(c.quantities.begin(), c.quantities.end(),
                                 [](const QuantityDiff& q) { return q.name == "mass"; });
  if (mass == c.quantities.end()) {
    v.line = "final mass: not compared (mass is not in both traces)";
    return v;
  }
  v.difference = mass->final_difference();
  v.line = strprintf("final mass: A - B = %+.6f mg (A %.6f mg, B %.6f mg)", v.difference * 1e6,
                     mass->final_a * 1e6, mass->final_b * 1e6);
  if (!scatter) {
    v.line += "; no scatter given";
    return v;
  }
  v.scatter_given = true;
  // Each trace is one realisation of its run (one bed): the difference of two has the variance of both.
  v.sigma = std::hypot(scatter->sd_a, scatter->sd_b);
  v.within = std::fabs(v.difference) <= verdict_sigmas * v.sigma;
  v.line += strprintf(" = %+.2f sigma, sigma = sqrt(sd_A^2 + sd_B^2) = %.6f mg from %s: %s the scatter "
                      "(|A - B| %s %g sigma)",
                      v.difference / v.sigma, v.sigma * 1e6, scatter->source.c_str(),
                      v.within ? "WITHIN" : "OUTSIDE", v.within ? "<=" : ">", verdict_sigmas);
  return v;
}

} // namespace dosator::validation
