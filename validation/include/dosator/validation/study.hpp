// `dosator study STUDY.toml`: the thesis' one-factor-at-a-time process studies (Section 4, Figs. 13-22;
// validation/studies/README.md). A study is a base dosing run on a base bed and a sweep: one configuration
// key, or coupled keys that move together (h and cl for a constant precompression ratio, d and cl for a
// constant ratio or volume). Every point is a dosing run; a point whose keys change the bed gets its own bed.
// Beds and traces are computed by child `dosator` processes, reused and resumed like `dosator validate`.
#pragma once
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace dosator::validation {

struct SweepKey {
  std::string key;
  bool to_bed = false, to_run = true; // bed.*, box.*, particles.* and seed go to the bed, the rest to the run
};

struct SweepPoint {
  std::vector<double> values; // one per key
  double x = 0;               // the swept value shown on the x axis (the value of key `x_key`)
  std::vector<std::string> bed_sets, run_sets; // "key=value" overrides of the point
};

struct SweepStudy {
  std::string name, description, thesis;              // thesis: the finding to check, quoted in the report
  std::filesystem::path file, bed_config, run_config; // absolute
  // Where finished points' traces are kept beyond the work folder (key `store`, relative to the study file;
  // absolute here; empty = none): validation/studies/README.md, "The trace store".
  std::filesystem::path store_dir;
  std::vector<std::string> bed_sets, run_sets; // fixed overrides
  std::vector<SweepKey> keys;
  std::size_t x_key = 0;
  std::vector<SweepPoint> points; // ascending in x
};

// Reads and checks a study (unknown keys, rows of the wrong length, duplicate x, keys the configurations
// reject at any point: InputError naming the file). Points are sorted by x.
SweepStudy load_sweep_study(const std::filesystem::path& file);

// The point's name, x_<x as its shortest text>: its trace is traces/<name>.h5 (in the work folder and the
// store).
std::string point_name(const SweepPoint& p);

struct PointSummary {
  double x = 0;
  double final_mass_mg = 0;     // the chamber mass at the end of the run
  double peak_pressure_kPa = 0; // the largest piston pressure
  double rho_rel_end = 0;       // the relative density (Eq. 25) of the last sample
};

// The summary of one trace (columns mass, pressure, rho_rel; InputError naming the file otherwise).
PointSummary summarise_trace(const std::filesystem::path& trace, double x);

struct StudyOptions {
  std::filesystem::path study, work, report, program;
  int jobs = 1, threads = 0;
  bool dry_run = false, fresh = false;
  // Draws the study's figures from summary.csv and the traces into the report folder; none: tables only.
  using Plot = std::function<void(const std::filesystem::path& summary_csv,
                                  const std::vector<std::filesystem::path>& traces,
                                  const std::filesystem::path& report_dir)>;
  Plot plot;
};

// The command; returns the exit code (0 done, 1 a task failed, 130 interrupted).
int run_sweep_study(const StudyOptions& o);

} // namespace dosator::validation
