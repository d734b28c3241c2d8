// `dosator compare A.h5 B.h5`: two dose traces quantity by quantity at the same tube position (issue 19,
// item 3; validation/README.md "Comparing two traces"). B is interpolated onto A's samples by the tube
// position z, the dipping and the withdrawal apart (z is not monotonic over a dose, but it is within each
// phase). Unlike the regression gate (compare.hpp: sample by sample, same sampling), the two traces may come
// from different engines, time steps or sampling intervals.
#pragma once
#include "dosator/io/trace_file.hpp"

#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace dosator::validation {

// Where B is read for one sample of A: (1 - weight) b[lower] + weight b[upper]; `inside` false where A's
// position lies outside B's positions of the same phase (that sample is not compared).
struct PositionMatch {
  std::size_t lower = 0, upper = 0;
  double weight = 0;
  bool inside = false;
  bool dipping = true; // A's sample belongs to the dipping (else the withdrawal)
};

// The first sample of the lowest position: the end of the dipping and the start of the withdrawal.
std::size_t bottom_sample(const std::vector<double>& z);
// InputError naming `file` unless z is finite, falls (or rests) to bottom_sample and then rises (or rests).
void check_one_dip(const std::vector<double>& z, const std::string& file);
// B's position for each sample of A. Dipping: A's samples 0..bottom_a against B's 0..bottom_b; withdrawal:
// A's later samples against B's bottom_b..end. Between two samples of B: linear in z. At a position where B
// rests (several samples at one z: a dwell), the k-th sample of A's dwell there meets the k-th of B's (or
// B's last), so a trace compared with itself meets its own samples exactly.
std::vector<PositionMatch> match_positions(const std::vector<double>& z_a, const std::vector<double>& z_b);
// B's value at the match (exactly b[lower] at weight 0, b[upper] at weight 1).
double value_at(const PositionMatch& m, const std::vector<double>& b);

// The differences A - B of one quantity over A's samples inside B's range.
struct QuantityDiff {
  std::string name, unit;
  std::size_t compared = 0;        // A's samples compared
  double max_abs = 0;              // largest |A - B|
  std::size_t max_at = 0;          // A's sample of max_abs (its t, z and phase say where)
  double scale = 0;                // largest |A| or |B| over the compared samples
  double max_rel = 0;              // max_abs / scale (0 when scale is 0)
  double final_a = 0, final_b = 0; // last samples of each trace (both at the end of the run)
  double final_difference() const { return final_a - final_b; }
};

struct PositionComparison {
  std::vector<QuantityDiff> quantities;    // A's column order; the position axes t, z, z_rel excluded
  std::vector<std::string> only_a, only_b; // quantities one trace holds and the other does not
  std::vector<std::string> geometry_differs, others_differ; // number attributes of the run that differ
  std::vector<PositionMatch> matches;                       // one per sample of A
  std::size_t samples_a = 0, samples_b = 0, outside = 0;    // outside: A's samples not compared
};

// InputError naming `file` when the trace is partial (number attribute partial = 1: an interrupted run) and
// `allow_partial` is false; true when it is partial (and allowed).
bool check_finished(const Trace& t, const std::string& file, bool allow_partial);

// The comparison of two dose traces (files named in messages). InputError for a trace without t and z, of
// more than one dip, or a quantity both hold with different units.
PositionComparison compare_by_position(const Trace& a, const Trace& b, const std::string& file_a,
                                       const std::string& file_b);

// The scatter of the final mass [kg, one standard deviation] of each trace's kind of run (its bed-seed
// scatter), and where it comes from.
struct MassScatter {
  double sd_a = 0, sd_b = 0;
  std::string source;
};
// `--scatter S_MG`: the same standard deviation for both (InputError unless finite and > 0).
MassScatter scatter_from_mg(double sd_mg);
// The "final mass" row of a `dosator validate --ensemble` report (<work>/ensemble/report.md) for `run`;
// when `run` is empty, the first of `defaults` the table holds (the traces' file stems: the report names a
// run by its trace's stem, run01_luding), else its only row. Gives the old and the new engine's standard
// deviations. InputError naming the file when it cannot be read, is no ensemble report, lacks the row, or
// has several and none is named.
MassScatter scatter_from_ensemble_report(const std::filesystem::path& report, const std::string& run,
                                         const std::vector<std::string>& defaults = {});

// The final-mass difference A - B against the scatter of a difference of one run of each kind,
// sigma = sqrt(sd_a^2 + sd_b^2): within it when |difference| <= 2 sigma.
struct MassVerdict {
  double difference = 0, sigma = 0; // kg
  bool scatter_given = false;
  bool within = true;
  std::string line; // the verdict in words, one line
};
inline constexpr double verdict_sigmas = 2; // two standard deviations: ~95 % of a normal scatter
MassVerdict judge_final_mass(const PositionComparison& c, const std::optional<MassScatter>& scatter);

// The engine of a trace in words: "dosator 0.1.0 (git ...)" or "LIGGGHTS 3.8.0, 2 processes" (the import of a
// LIGGGHTS run writes engine, engine_version and processes).
std::string engine_description(const Trace& t);

// Console text: the engines, warnings, the table (one row per quantity) and the verdict line.
std::string describe_comparison(const PositionComparison& c, const Trace& a, const Trace& b,
                                const std::string& file_a, const std::string& file_b, const MassVerdict& v);
// DIR/summary.csv (one row per quantity), DIR/aligned.csv (A's samples with B at the same position: the
// plot's data) and DIR/README.md (the table and the verdict line), each written atomically.
void write_comparison_report(const std::filesystem::path& dir, const PositionComparison& c, const Trace& a,
                             const Trace& b, const std::string& file_a, const std::string& file_b,
                             const MassVerdict& v);

} // namespace dosator::validation
