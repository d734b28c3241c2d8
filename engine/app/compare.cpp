// dosator compare A.h5 B.h5: two dose traces quantity by quantity at the same tube position, for any two runs
// and for engine against engine (issue 19, item 3; validation/README.md "Comparing two traces"). It reports;
// it does not gate: exit 0 when compared, 2 for bad input, 1 when the report cannot be written.
#include "scripts.hpp"
#include "subcommand.hpp"

#include "console.hpp"
#include "dosator/error.hpp"
#include "dosator/io/atomic_file.hpp"
#include "dosator/io/child_process.hpp"
#include "dosator/io/paths.hpp"
#include "dosator/io/trace_file.hpp"
#include "dosator/validation/trace_compare.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace dosator::app {

namespace {

// The script exited non-zero; it has printed its one-line reason ("plot_compare.py: FILE: reason").
struct PlotFailed {};

struct CompareArguments {
  std::string a, b, report, ensemble, ensemble_run;
  double scatter_mg = 0;
  bool scatter_given = false, allow_partial = false;
};

Trace read_finished(const std::string& path, bool allow_partial) {
  Trace t = read_trace(path);
  if (validation::check_finished(t, path, allow_partial)) warn_if_partial(t, path, "compare");
  return t;
}

std::optional<validation::MassScatter> scatter(const CompareArguments& a) {
  if (a.scatter_given) return validation::scatter_from_mg(a.scatter_mg);
  if (a.ensemble.empty()) return std::nullopt;
  return validation::scatter_from_ensemble_report(
      a.ensemble, a.ensemble_run, {fs::path(a.a).stem().string(), fs::path(a.b).stem().string()});
}

// DIR/compare.png through scripts/plot_compare.py from DIR/aligned.csv (an argv list, never a shell).
void plot(const fs::path& dir, const std::string& file_a, const std::string& file_b) {
  const std::string script = script_path("plot_compare.py").string();
  if (!fs::exists(script)) throw std::runtime_error("plot script not found: " + script);
  replace_file_atomically(dir / "compare.png", [&](const fs::path& tmp) {
    const int status = run_child({"/usr/bin/python3", script, "--aligned", (dir / "aligned.csv").string(),
                                  "--out", tmp.string(), "--label-a", file_a, "--label-b", file_b});
    if (status == 1) throw PlotFailed{};
    if (status != 0) throw std::runtime_error(script + ": exited with status " + std::to_string(status));
  });
}

void prepare_report_dir(const CompareArguments& a) {
  const fs::path dir = a.report;
  if (fs::exists(dir) && !fs::is_directory(dir)) throw InputError("--report " + a.report + ": not a folder");
  fs::create_directories(dir);
  std::vector<NamedPath> outputs;
  for (const char* name : {"summary.csv", "aligned.csv", "README.md", "compare.png"})
    outputs.push_back({"--report", dir / name});
  check_files({{"A", a.a}, {"B", a.b}}, outputs);
}

int run_compare(const CompareArguments& a) {
  check_files({{"A", a.a}, {"B", a.b}}, {});
  const Trace ta = read_finished(a.a, a.allow_partial), tb = read_finished(a.b, a.allow_partial);
  const std::optional<validation::MassScatter> s = scatter(a); // bad input before any output
  const validation::PositionComparison c = validation::compare_by_position(ta, tb, a.a, a.b);
  const validation::MassVerdict v = validation::judge_final_mass(c, s);
  std::fputs(validation::describe_comparison(c, ta, tb, a.a, a.b, v).c_str(), stdout);
  if (a.report.empty()) return 0;
  prepare_report_dir(a);
  validation::write_comparison_report(a.report, c, ta, tb, a.a, a.b, v);
  plot(a.report, a.a, a.b);
  std::printf("report: %s (README.md, summary.csv, aligned.csv, compare.png)\n", a.report.c_str());
  return 0;
}

} // namespace

Subcommand add_compare(CLI::App& app) {
  auto a = std::make_shared<CompareArguments>();
  CLI::App* compare = app.add_subcommand(
      "compare", "Compare two dose traces quantity by quantity at the same tube position (any two runs, or "
                 "two engines): largest and final differences, the final mass against a scatter");
  compare->add_option("A", a->a, "trace (HDF5): the one B is interpolated onto")->required();
  compare->add_option("B", a->b, "trace (HDF5)")->required();
  compare->add_option("--report", a->report, "folder for README.md, summary.csv, aligned.csv, compare.png");
  auto* sd = compare->add_option("--scatter", a->scatter_mg,
                                 "scatter of one run's final mass, mg (one standard deviation, bed seeds)");
  auto* ens = compare->add_option("--ensemble", a->ensemble,
                                  "the report.md of `dosator validate --ensemble`: its final-mass spread");
  compare
      ->add_option("--ensemble-run", a->ensemble_run,
                   "the run's row in --ensemble (default: A's or B's file stem, or the only row)")
      ->needs(ens);
  sd->excludes(ens);
  compare->add_flag("--allow-partial", a->allow_partial, "compare a partial trace (an interrupted run) too");
  return {compare, [a, sd] {
            a->scatter_given = sd->count() > 0;
            try {
              return run_compare(*a);
            } catch (const PlotFailed&) {
              return 1;
            }
          }};
}

} // namespace dosator::app
