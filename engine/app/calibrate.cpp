// dosator calibrate: calibration of contact-model parameters by design of experiments (thesis 3.2.2-3.2.3;
// validation/calibration/README.md), run by dosator_validation.
#include "scripts.hpp"
#include "subcommand.hpp"

#include "dosator/io/child_process.hpp"
#include "dosator/validation/calibrate.hpp"

#include <CLI/CLI.hpp>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace dosator::app {

namespace {

// python3 plot_effects.py EFFECTS_CSV --out DIR, as an argument list (no shell).
void plot_effects(const std::filesystem::path& csv, const std::filesystem::path& dir) {
  const std::string script = script_path("plot_effects.py").string();
  std::vector<std::string> argv{"/usr/bin/python3", script, csv.string(), "--out", dir.string()};
  const int status = run_child(argv); // an argument list, no shell (io/child_process.hpp)
  if (status != 0) throw std::runtime_error(script + ": exited with status " + std::to_string(status));
}

} // namespace

Subcommand add_calibrate(CLI::App& app) {
  auto o = std::make_shared<validation::CalibrateOptions>();
  CLI::App* c = app.add_subcommand(
      "calibrate", "Calibrate model parameters by design of experiments (validation/calibration/README.md)");
  c->add_option("STUDY", o->study, "study file (TOML)")->required()->check(CLI::ExistingFile);
  c->add_option("--work", o->work, "folder for the beds, traces and logs (default out/calibration/<name>)");
  c->add_option("--report", o->report, "report folder (default <work>/report)");
  c->add_option("--jobs", o->jobs, "points computed at once (child processes)")->check(CLI::PositiveNumber);
  c->add_option("--threads", o->threads, "threads per job (0: cores / jobs)")->check(CLI::NonNegativeNumber);
  c->add_flag("--dry-run", o->dry_run, "print the design and the commands, run nothing");
  c->add_flag("--fresh", o->fresh, "recompute every point (default: reuse finished ones)");
  return {c, [o] {
            o->plot_effects = &plot_effects;
            return validation::run_calibration(*o);
          }};
}

} // namespace dosator::app
