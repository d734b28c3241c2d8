// Trace comparison: each dataset of the reference against the fresh trace, sample by sample, bitwise or
// within a tolerance, and a readable report of what differs.
#include "dosator/validation/compare.hpp"

#include "dosator/validation/table4.hpp"
#include "text.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>

namespace dosator::validation {

namespace {

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

// Sample i of both traces into d: the largest differences and the first sample outside the tolerance.
void compare_sample(DatasetDiff& d, std::size_t i, double x, double y, const std::vector<double>* time,
                    const Tolerance& tol) {
  if (same_bits(x, y)) return;
  d.bitwise = false;
  const bool both_nan = std::isnan(x) && std::isnan(y);
  const double ad = both_nan ? 0.0 : std::fabs(x - y);
  const double scale = std::max(std::fabs(x), std::fabs(y));
  const double rd = scale > 0 ? ad / scale : 0.0;
  if (!std::isnan(ad)) {
    d.max_abs = std::max(d.max_abs, ad);
    d.max_rel = std::max(d.max_rel, rd);
  } else {
    d.max_abs = d.max_rel = std::numeric_limits<double>::infinity();
  }
  const bool ok = both_nan || ad <= tol.abs + tol.rel * scale;
  if (ok) return;
  ++d.differing;
  if (!d.first) {
    d.first = i;
    d.first_reference = x;
    d.first_new = y;
    d.first_time = time && i < time->size() ? (*time)[i] : 0.0;
  }
}

DatasetDiff compare_dataset(const std::string& name, const std::vector<double>* a,
                            const std::vector<double>* b, const std::vector<double>* time,
                            const Tolerance& tol) {
  DatasetDiff d;
  d.name = name;
  d.in_reference = a != nullptr;
  d.in_new = b != nullptr;
  d.reference_samples = a ? a->size() : 0;
  d.new_samples = b ? b->size() : 0;
  d.bitwise = a && b && a->size() == b->size();
  if (!a || !b) return d;
  const std::size_t n = std::min(a->size(), b->size());
  for (std::size_t i = 0; i < n; ++i)
    compare_sample(d, i, (*a)[i], (*b)[i], time, tol);
  if (a->size() != b->size() && !d.first) {
    d.first = n;
    d.first_time = time && n < time->size() ? (*time)[n] : (time && !time->empty() ? time->back() : 0.0);
  }
  return d;
}

// One row of the table of differing datasets.
std::string describe_dataset(const DatasetDiff& d) {
  std::string samples_text = std::to_string(d.reference_samples) + "/" + std::to_string(d.new_samples);
  if (!d.in_reference) samples_text = "new only";
  if (!d.in_new) samples_text = "missing";
  std::string first = "-", ref = "-", fresh_value = "-";
  if (d.first) {
    first = strprintf("#%zu t = %.4f ms", *d.first, d.first_time * 1e3);
    if (*d.first < std::min(d.reference_samples, d.new_samples)) {
      ref = strprintf("%.9g", d.first_reference);
      fresh_value = strprintf("%.9g", d.first_new);
    } else {
      ref = fresh_value = "(length)";
    }
  }
  return strprintf("  %-20s %11s %9zu %-24s %-15s %-15s %10.3g %10.3g\n", d.name.c_str(),
                   samples_text.c_str(), d.differing, first.c_str(), ref.c_str(), fresh_value.c_str(),
                   d.max_abs, d.max_rel);
}

} // namespace

const std::vector<double>* find_column(const Trace& t, const std::string& name) {
  for (std::size_t k = 0; k < t.names.size(); ++k)
    if (t.names[k] == name) return &t.columns[k];
  return nullptr;
}

bool TraceComparison::passes() const {
  return std::all_of(datasets.begin(), datasets.end(), [](const DatasetDiff& d) { return d.passes(); });
}

bool TraceComparison::bitwise() const {
  return std::all_of(datasets.begin(), datasets.end(),
                     [](const DatasetDiff& d) { return d.passes() && d.bitwise; });
}

TraceComparison compare_traces(const Trace& reference, const Trace& fresh, const Tolerance& tol) {
  TraceComparison c;
  const std::vector<double>* time = find_column(reference, "t");
  for (const std::string& n : reference.names)
    c.datasets.push_back(compare_dataset(n, find_column(reference, n), find_column(fresh, n), time, tol));
  for (const std::string& n : fresh.names)
    if (!find_column(reference, n))
      c.datasets.push_back(compare_dataset(n, nullptr, find_column(fresh, n), time, tol));
  if (const auto* m = find_column(reference, "mass"); m && !m->empty()) c.reference_final_mass = m->back();
  if (const auto* m = find_column(fresh, "mass"); m && !m->empty()) c.new_final_mass = m->back();
  return c;
}

std::string TraceComparison::describe(const std::string& label, bool verbose) const {
  std::ostringstream o;
  std::size_t failing = 0, samples = 0;
  for (const DatasetDiff& d : datasets) {
    failing += d.passes() ? 0 : 1;
    samples = std::max(samples, d.reference_samples);
  }
  const double change = reference_final_mass != 0 ? deviation_pct(new_final_mass, reference_final_mass) : 0.0;
  if (passes()) {
    o << "PASS " << label << ": " << datasets.size() << " datasets x " << samples << " samples "
      << (bitwise() ? "bitwise identical to" : "within the tolerance of") << " the reference; final mass "
      << strprintf("%.6f mg", new_final_mass * 1e6);
    if (!bitwise()) o << strprintf(" (reference %.6f mg)", reference_final_mass * 1e6);
    o << "\n";
    if (!verbose) return o.str();
  } else {
    o << "FAIL " << label << ": " << failing << " of " << datasets.size()
      << " datasets differ from the reference\n";
  }
  o << strprintf("  final mass: %.6f mg (reference) -> %.6f mg (new), %+.4g %%\n", reference_final_mass * 1e6,
                 new_final_mass * 1e6, change);
  o << strprintf("  %-20s %11s %9s %-24s %-15s %-15s %10s %10s\n", "dataset", "samples", "differ", "first at",
                 "reference", "new", "max |abs|", "max rel");
  for (const DatasetDiff& d : datasets)
    if (!d.passes() || verbose) o << describe_dataset(d);
  return o.str();
}

} // namespace dosator::validation
