// The command behind `dosator validate`: plan the beds and runs of a suite, run them as child `dosator`
// processes, compare the traces with the references (or rewrite them) and write the report.
#pragma once
#include "dosator/validation/compare.hpp"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace dosator::validation {

struct ValidateOptions {
  std::string suite;                    // name under validation/runs/
  std::filesystem::path manifest;       // overrides `suite`
  std::filesystem::path validation_dir; // the repository's validation/ folder
  std::filesystem::path work;           // beds, traces, logs; default out/validation/<suite>
  std::filesystem::path report;         // full-suite report folder; default <validation_dir>/report
  std::filesystem::path program;        // the dosator executable for child processes; default /proc/self/exe
  std::vector<int> runs;                // Table 4 numbers; empty = all
  std::string model = "all";
  int jobs = 1;
  int threads = 0; // per job; 0 = max(1, cores / jobs)
  bool update_reference = false;
  bool write_report = false;         // default: on for a suite without references ("full")
  bool fresh = false, reuse = false; // override the manifest's reuse
  bool dry_run = false;
  double rate = 0.0; // particle-steps/s per thread the plan's times assume; 0 = planning_rate_per_thread
  bool verbose = false;
  std::optional<Tolerance> tolerance; // overrides the manifest
  std::vector<std::string> sets;      // --set for every dose run
  // Ensemble consistency test (ensemble.hpp): `ensemble` members per engine (distinct bed seeds 1001...),
  // this program against `against`, at family-wise false-alarm rate `alpha`. 0 = the usual comparison.
  int ensemble = 0;
  std::filesystem::path against;
  double alpha = 0.01;
};

// Runs the suite; returns the exit code (0 all passed / written, 1 a comparison failed or a run failed,
// 130 interrupted). Throws InputError for a bad manifest or selection.
int run_validation(const ValidateOptions& options);

} // namespace dosator::validation
