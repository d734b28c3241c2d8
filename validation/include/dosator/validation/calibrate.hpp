// `dosator calibrate STUDY.toml`: calibration of contact-model parameters by design of experiments (thesis
// Section 3.2.2-3.2.3; validation/calibration/README.md). A study names a bed configuration, the factors
// (any configuration key, with low and high levels), a design, and the responses (bed bulk density, a scalar
// of a dosing run's trace) with optional targets. Every design point is a bed (and the dosing runs the
// responses name) made by child `dosator` processes, reused and resumed like `dosator validate`; then the
// effects, a fitted model per response, the setting within the levels that best meets the targets, and a
// confirmation run at that setting go into the report.
#pragma once
#include "dosator/validation/doe.hpp"

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace dosator::validation {

enum class FactorScale { linear, log };

struct Factor {
  std::string key;                         // a configuration key, e.g. "hertz.bond_number"
  double low = 0, high = 0;                // natural levels
  FactorScale scale = FactorScale::linear; // log: the coded level is linear in log(value)
  bool to_bed = true, to_run = true;       // which configurations get the key
  double natural(double coded) const;      // coded -1..1 -> value
  double coded(double natural) const;
};

enum class ResponseKind { bed_density, trace };

struct Response {
  std::string name, unit;
  ResponseKind kind = ResponseKind::bed_density;
  std::string run;                 // trace responses: the name of a [[run]]
  std::string quantity = "mass";   // a trace column
  std::string statistic = "final"; // final | max | min
  std::optional<double> target;
  double weight = 1;
};

struct StudyRun {
  std::string name;
  std::filesystem::path config; // absolute
};

struct Study {
  std::string name, description;
  std::filesystem::path file, bed_config;      // absolute
  std::vector<std::string> bed_sets, run_sets; // fixed overrides for every point ("key=value")
  doe::Design design;
  int model_order = 2; // highest interaction order in the effects and the fitted model
  std::vector<Factor> factors;
  std::vector<StudyRun> runs;
  std::vector<Response> responses;
  bool confirm = true; // run the predicted optimum when a response has a target
};

// Reads and checks a study: unknown keys, bad levels, unknown runs, and factor keys the bed or run
// configurations reject (checked with the engine's own configuration readers) are InputErrors naming the
// file.
Study load_study(const std::filesystem::path& file);

// The "key=value" overrides of a factor setting for the bed (bed = true) or the run configurations.
std::vector<std::string> point_sets(const Study& s, const std::vector<double>& coded, bool bed);

struct CalibrateOptions {
  std::filesystem::path study, work, report, program;
  int jobs = 1, threads = 0;
  bool dry_run = false, fresh = false;
  // Draws the Pareto charts from effects.csv into the report folder (the program runs the plot script); none:
  // the report has the tables only.
  using PlotEffects =
      std::function<void(const std::filesystem::path& effects_csv, const std::filesystem::path& report_dir)>;
  PlotEffects plot_effects;
};

// The command; returns the exit code (0 done, 1 a task failed, 130 interrupted).
int run_calibration(const CalibrateOptions& o);

} // namespace dosator::validation
