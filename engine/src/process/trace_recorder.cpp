#include "dosator/process/trace_recorder.hpp"

#include "dosator/error.hpp"

#include <stdexcept>
#include <utility>

namespace dosator {

void TraceRecorder::add(const std::string& name, const std::string& unit, Sampler sampler) {
  for (const Row& r : rows_)
    if (r.name == name) throw std::invalid_argument("trace row '" + name + "' is registered twice");
  if (samples_ != 0) throw std::logic_error("trace row '" + name + "' registered after recording began");
  rows_.push_back({name, unit, std::move(sampler), {}});
}

void TraceRecorder::record() {
  for (Row& r : rows_)
    r.values.push_back(r.sample());
  ++samples_;
}

const TraceRecorder::Row& TraceRecorder::row(const std::string& name) const {
  for (const Row& r : rows_)
    if (r.name == name) return r;
  throw std::out_of_range("trace recorder: no row '" + name + "'");
}

const std::vector<double>& TraceRecorder::column(const std::string& name) const {
  return row(name).values;
}

Trace TraceRecorder::trace() const {
  Trace t;
  for (const Row& r : rows_)
    t.add(r.name, r.values, r.unit);
  return t;
}

void TraceRecorder::restore(const Trace& partial, const std::filesystem::path& file) {
  std::vector<std::vector<double>> columns;
  columns.reserve(rows_.size());
  for (const Row& r : rows_) {
    try {
      columns.push_back(partial.column(r.name));
    } catch (const std::out_of_range&) {
      throw InputError(file.string() + ": the partial trace has no dataset '" + r.name + "'");
    }
    if (columns.back().size() != columns.front().size())
      throw InputError(file.string() + ": the partial trace's datasets differ in length");
  }
  for (std::size_t k = 0; k < rows_.size(); ++k)
    rows_[k].values = std::move(columns[k]);
  samples_ = rows_.empty() ? 0 : rows_.front().values.size();
}

} // namespace dosator
