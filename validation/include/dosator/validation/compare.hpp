// Comparison of a fresh trace with its reference, dataset by dataset and sample by sample.
#pragma once
#include "dosator/io/trace_file.hpp"

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace dosator::validation {

struct Tolerance {
  double rel = 0, abs = 0; // a sample passes if |new - ref| <= abs + rel max(|new|, |ref|); 0, 0 = bitwise
};

struct DatasetDiff {
  std::string name;
  bool in_reference = true, in_new = true;
  std::size_t reference_samples = 0, new_samples = 0;
  std::size_t differing = 0;        // samples outside the tolerance (over the common length)
  bool bitwise = true;              // every common sample has the same bits, and the lengths agree
  std::optional<std::size_t> first; // index of the first sample outside the tolerance
  double first_reference = 0, first_new = 0, first_time = 0;
  double max_abs = 0, max_rel = 0; // over the common length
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

// The column `name` of `t`, or nullptr when the trace has none (also used by trace_compare.cpp).
const std::vector<double>* find_column(const Trace& t, const std::string& name);

TraceComparison compare_traces(const Trace& reference, const Trace& fresh, const Tolerance& tolerance);

} // namespace dosator::validation
