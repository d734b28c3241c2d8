// Records a time series row by row: each row (a trace dataset) is registered once with its name, unit and
// the callable that samples it; record() appends one sample of every row, in registration order. The
// result is a Trace (io/trace_file.hpp) with the datasets in that order; a partial trace restores the columns
// so that a resumed run appends to them.
#pragma once
#include "dosator/io/trace_file.hpp"

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace dosator {

class TraceRecorder {
public:
  using Sampler = std::function<double()>;

  // Appends a row (before the first record()); a name given twice: std::invalid_argument. The other
  // rules for names (Trace) are checked when the trace is written.
  void add(const std::string& name, const std::string& unit, Sampler sampler);
  // One sample of every row.
  void record();
  std::size_t samples() const { return samples_; }
  // The samples of row `name`; std::out_of_range naming it when there is no such row.
  const std::vector<double>& column(const std::string& name) const;
  // The rows as a Trace (datasets in registration order with their units, no attributes).
  Trace trace() const;
  // Replaces every column by the same-named column of `partial` (read from `file`). InputError naming the
  // file when a row is missing there; the columns of a trace have one length.
  void restore(const Trace& partial, const std::filesystem::path& file);

private:
  struct Row {
    std::string name, unit;
    Sampler sample;
    std::vector<double> values;
  };
  const Row& row(const std::string& name) const;
  std::vector<Row> rows_;
  std::size_t samples_ = 0;
};

} // namespace dosator
