// dosator study: the thesis' process studies (Section 4, Figs. 13-22; validation/studies/README.md), run by
// dosator_validation.
#include "scripts.hpp"
#include "slice.hpp"
#include "subcommand.hpp"

#include "dosator/io/child_process.hpp"
#include "dosator/io/trace_file.hpp"
#include "dosator/validation/study.hpp"

#include <CLI/CLI.hpp>

#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace dosator::app {

namespace {

// slice_<trace>.png and .csv for every point whose trace names a snapshot at the end of dipping
// (output.snapshot_at_bottom, e.g. through the study's run_set). A point answered by the trace store has no
// snapshot beside it: its slice of the run that computed it stays in the report as it is.
void slice_points(const std::vector<std::filesystem::path>& traces, const std::filesystem::path& dir) {
  for (const auto& t : traces) {
    const std::optional<SliceFiles> files = bottom_snapshot(read_trace(t), t);
    if (!files) continue;
    const std::string stem = "slice_" + t.stem().string();
    if (!std::filesystem::exists(files->particles)) {
      std::cout << "dosator study: " << stem << ".png kept: no snapshot beside " << t.string() << "\n";
      continue;
    }
    draw_slice(*files, dir / (stem + ".png"), dir / (stem + ".csv"), 0.0,
               t.stem().string() + ": end of dipping");
  }
}

// python3 plot_study.py SUMMARY_CSV --out DIR TRACE..., as an argument list (no shell).
void plot_study(const std::filesystem::path& csv, const std::vector<std::filesystem::path>& traces,
                const std::filesystem::path& dir) {
  const std::string script = script_path("plot_study.py").string();
  std::vector<std::string> argv{"/usr/bin/python3", script, csv.string(), "--out", dir.string()};
  for (const auto& t : traces)
    argv.push_back(t.string());
  const int status = run_child(argv); // an argument list, no shell (io/child_process.hpp)
  if (status != 0) throw std::runtime_error(script + ": exited with status " + std::to_string(status));
  slice_points(traces, dir);
}

} // namespace

Subcommand add_study(CLI::App& app) {
  auto o = std::make_shared<validation::StudyOptions>();
  CLI::App* c =
      app.add_subcommand("study", "A process study of the thesis' Section 4: one key (or coupled keys) "
                                  "swept around a base run (validation/studies/README.md)");
  c->add_option("STUDY", o->study, "study file (TOML)")->required()->check(CLI::ExistingFile);
  c->add_option("--work", o->work, "folder for the beds, traces and logs (default out/study/<name>)");
  c->add_option("--report", o->report, "report folder (default <work>/report)");
  c->add_option("--jobs", o->jobs, "points computed at once (child processes)")->check(CLI::PositiveNumber);
  c->add_option("--threads", o->threads, "threads per job (0: cores / jobs)")->check(CLI::NonNegativeNumber);
  c->add_flag("--dry-run", o->dry_run, "print the points and the commands, run nothing");
  c->add_flag("--fresh", o->fresh,
              "recompute every point and bed, ignoring the work folder and the trace store");
  return {c, [o] {
            o->plot = &plot_study;
            return validation::run_sweep_study(*o);
          }};
}

} // namespace dosator::app
