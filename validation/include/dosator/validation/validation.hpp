// The validation suites of the thesis' Table 4 (validation/README.md): a suite manifest
// (validation/runs/<suite>/suite.toml) lists beds and dosing runs; `dosator validate` creates the beds,
// runs the doses (several at once as child `dosator` processes), compares each trace with its reference
// (validation/reference/<suite>/) or rewrites the references, and for the full suite writes a report like
// Table 4 with plots.
#pragma once
#include "dosator/io/trace_file.hpp"

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace dosator::validation {

// ---- Table 4 ----------------------------------------------------------------------------------------------

struct Table4Row {
  int run = 0;
  double n_cph = 0, d_mm = 0, cl_mm = 0, h_mm = 0;
  double experiment_mg = 0, hertz_mg = 0, hertz_dev_pct = 0, luding_mg = 0, luding_dev_pct = 0;
};

// Reads validation/table4-validation.csv ('#' comment lines, a header naming the columns of Table4Row in
// any order). Throws InputError naming the file, line and column.
std::vector<Table4Row> read_table4(const std::filesystem::path& file);

// Deviation from the experiment in percent: 100 (mass - experiment) / experiment.
double deviation_pct(double mass, double experiment);
// Mean of |x| (0 for an empty list).
double mean_abs(const std::vector<double>& x);

// ---- suite manifest ---------------------------------------------------------------------------------------

struct Tolerance {
  double rel = 0, abs = 0; // a sample passes if |new - ref| <= abs + rel max(|new|, |ref|); 0, 0 = bitwise
};

struct BedEntry {
  std::string name;
  std::filesystem::path config; // absolute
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

struct Suite {
  std::string name, description;
  std::filesystem::path file, table4, reference_dir; // absolute
  bool reuse = false;
  Tolerance tolerance;
  std::vector<BedEntry> beds;
  std::vector<RunEntry> runs;
  const BedEntry& bed(const std::string& name) const; // throws InputError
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

// ---- trace comparison -------------------------------------------------------------------------------------

struct DatasetDiff {
  std::string name;
  bool in_reference = true, in_new = true;
  std::size_t reference_samples = 0, new_samples = 0;
  std::size_t differing = 0;        // samples outside the tolerance (over the common length)
  bool bitwise = true;              // every common sample has the same bits, and the lengths agree
  std::optional<std::size_t> first; // index of the first sample outside the tolerance
  double first_reference = 0, first_new = 0, first_time = 0;
  double max_abs = 0, max_rel = 0;  // over the common length
  bool passes() const { return in_reference && in_new && reference_samples == new_samples && differing == 0; }
};

struct TraceComparison {
  std::vector<DatasetDiff> datasets; // the reference's order, then datasets only in the new trace
  double reference_final_mass = 0, new_final_mass = 0; // last sample of "mass" [kg] (0 if absent)
  bool passes() const;
  bool bitwise() const;
  // A readable report: one summary line, then a table of the datasets that differ (all with verbose).
  std::string describe(const std::string& label, bool verbose = false) const;
};

TraceComparison compare_traces(const Trace& reference, const Trace& fresh, const Tolerance& tolerance);

// ---- full-suite report ------------------------------------------------------------------------------------

// One row of the report: a Table 4 row and this engine's dosed masses (absent = not run).
struct ReportRow {
  Table4Row table4;
  std::optional<double> hertz_mg, luding_mg;
};

// Markdown table like Table 4: settings, experiment, thesis Hertz and Luding masses and deviations,
// this engine's masses and deviations, and a last row with the mean |deviation| of each deviation column
// (over the rows that have a value).
std::string report_table(const std::vector<ReportRow>& rows);

// ---- the command ------------------------------------------------------------------------------------------

struct ValidateOptions {
  std::string suite;                      // name under validation/runs/
  std::filesystem::path manifest;         // overrides `suite`
  std::filesystem::path validation_dir;   // the repository's validation/ folder
  std::filesystem::path work;             // beds, traces, logs; default out/validation/<suite>
  std::filesystem::path report;           // full-suite report folder; default <validation_dir>/report
  std::filesystem::path program;          // the dosator executable for child processes; default /proc/self/exe
  std::vector<int> runs;                  // Table 4 numbers; empty = all
  std::string model = "all";
  int jobs = 1;
  int threads = 0;                        // per job; 0 = max(1, cores / jobs)
  bool update_reference = false;
  bool write_report = false;              // default: on for a suite without references ("full")
  bool fresh = false, reuse = false;      // override the manifest's reuse
  bool dry_run = false;
  bool verbose = false;
  std::optional<Tolerance> tolerance;     // overrides the manifest
  std::vector<std::string> sets;          // --set for every dose run
};

// Runs the suite; returns the exit code (0 all passed / written, 1 a comparison failed or a run failed,
// 130 interrupted). Throws InputError for a bad manifest or selection.
int run_validation(const ValidateOptions& options);

} // namespace dosator::validation
