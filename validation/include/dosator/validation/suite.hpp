// A suite manifest (validation/runs/<suite>/suite.toml): its beds and dosing runs, and the selection of runs
// on the command line.
#pragma once
#include "dosator/validation/compare.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace dosator::validation {

struct BedEntry {
  std::string name;
  std::filesystem::path config; // absolute
  // Creating it: particles inserted and steps (validation/generate_runs.py bed_estimate); 0 = not stated.
  double estimated_particles = 0, estimated_steps = 0;
  double estimated_cost() const { return estimated_particles * estimated_steps; }
};

struct RunEntry {
  std::string name;
  int table4_run = 0;
  std::string model;            // "luding" or "hertz"
  std::string bed;              // a BedEntry name
  std::filesystem::path config; // absolute
  double estimated_particles = 0, estimated_steps = 0;
  double estimated_cost() const { return estimated_particles * estimated_steps; }
};

// A measured bed-to-bed scatter of the dosed (final) mass (key [[scatter]]): one run dosed on several beds of
// one configuration that differ only in the random insertion (the seed), the yardstick against which the
// report reads the deviations of the runs it is applied to.
struct ScatterEntry {
  std::string model;             // "luding" or "hertz"
  std::vector<int> runs;         // the Table 4 runs it is applied to
  std::vector<double> finals_mg; // the final masses measured, one per bed (>= 2)
  std::string what;              // what was measured and where it is documented (quoted in the report)
  double mean_mg() const;
  double relative_sd() const; // sample standard deviation / mean
};

struct Suite {
  std::string name, description;
  std::filesystem::path file, table4, reference_dir; // absolute
  // Where finished traces are kept beyond the work folder (key `store`; empty = none): trace_store.hpp.
  std::filesystem::path store_dir;
  bool reuse = false;
  Tolerance tolerance;
  std::vector<BedEntry> beds;
  std::vector<RunEntry> runs;
  std::vector<ScatterEntry> scatter;
  const BedEntry& bed(const std::string& name) const; // throws InputError
  // The scatter applied to Table 4 run `run` of `model`; nullptr if none is.
  const ScatterEntry* scatter_for(const std::string& model, int run) const;
};

// Reads a manifest; paths in it are relative to its folder. Unknown keys, duplicate names, runs naming a
// missing bed and missing config files throw InputError naming the file and the entry.
Suite load_suite(const std::filesystem::path& manifest);
// The manifest of suite `name` under `validation_dir` (validation/runs/<name>/suite.toml).
std::filesystem::path suite_manifest(const std::filesystem::path& validation_dir, const std::string& name);

// Parses "1,8,10-12" into Table 4 run numbers (InputError on anything else).
std::vector<int> parse_run_list(const std::string& text);
// The runs of the suite with a Table 4 number in `runs` (all when empty) and model `model` ("all" or empty =
// both). Throws InputError if a requested run number is not in the suite or nothing is selected.
std::vector<RunEntry> select_runs(const Suite& suite, const std::vector<int>& runs, const std::string& model);

} // namespace dosator::validation
