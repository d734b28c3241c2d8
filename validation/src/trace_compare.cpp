// Two dose traces at the same tube position (trace_compare.hpp): the phases, the position matching and the
// difference statistics of each quantity.
#include "dosator/validation/trace_compare.hpp"

#include "dosator/error.hpp"
#include "dosator/validation/compare.hpp"
#include "text.hpp"

#include <algorithm>
#include <cmath>
#include <set>

namespace dosator::validation {

namespace {

// The position axes: what the others are compared along, not compared themselves.
const std::set<std::string> axes = {"t", "z", "z_rel"};
// The run attributes that fix the geometry of a dose (docs/bed-and-dose.md): a comparison of runs that
// differ in any of them compares different processes, which is allowed but warned about.
const std::vector<std::string> geometry = {"inner_diameter", "chamber_length", "wall_thickness", "gap", "z0",
                                           "bed_height",     "box_x",          "box_y"};
// Attributes that differ between any two runs and say nothing about the process.
const std::set<std::string> bookkeeping = {"steps", "wall_seconds", "partial", "processes", "format_version"};

// One phase of a trace as a non-decreasing key: -z while dipping, z while withdrawing.
struct PhaseRange {
  std::size_t begin, end; // samples [begin, end)
  bool dipping;
  double key(const std::vector<double>& z, std::size_t i) const { return dipping ? -z[i] : z[i]; }
};

// The samples before i (within the phase) at exactly z[i]: i's place in a dwell.
std::size_t dwell_index(const std::vector<double>& z, const PhaseRange& p, std::size_t i) {
  std::size_t k = 0;
  while (i > p.begin + k && z[i - k - 1] == z[i])
    ++k;
  return k;
}

PositionMatch match_one(double key, std::size_t dwell, const std::vector<double>& z, const PhaseRange& p) {
  PositionMatch m;
  m.dipping = p.dipping;
  // First sample of the phase whose key is not below A's (keys are non-decreasing: check_one_dip).
  std::size_t lo = p.begin, hi = p.end;
  while (lo < hi) {
    const std::size_t mid = lo + (hi - lo) / 2;
    if (p.key(z, mid) < key)
      lo = mid + 1;
    else
      hi = mid;
  }
  if (lo == p.end) return m; // beyond B's phase
  if (p.key(z, lo) == key) { // a sample of B at exactly this position: the dwell's k-th one
    std::size_t j = lo;
    while (j + 1 < p.end && dwell > j - lo && p.key(z, j + 1) == key)
      ++j;
    m.lower = m.upper = j;
    m.inside = true;
    return m;
  }
  if (lo == p.begin) return m; // before B's phase starts
  m.lower = lo - 1;
  m.upper = lo;
  m.weight = (key - p.key(z, lo - 1)) / (p.key(z, lo) - p.key(z, lo - 1));
  m.inside = true;
  return m;
}

QuantityDiff diff_quantity(const std::string& name, const std::string& unit, const std::vector<double>& a,
                           const std::vector<double>& b, const std::vector<PositionMatch>& matches) {
  QuantityDiff d;
  d.name = name;
  d.unit = unit;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (!matches[i].inside) continue;
    const double at_b = value_at(matches[i], b);
    // Both NaN counts as agreement, as in the regression gate (compare.cpp); one NaN as an infinite
    // difference.
    const double ad = std::isnan(a[i]) && std::isnan(at_b) ? 0.0 : std::fabs(a[i] - at_b);
    ++d.compared;
    d.scale = std::max({d.scale, std::fabs(a[i]), std::fabs(at_b)});
    if (ad > d.max_abs || std::isnan(ad)) {
      d.max_abs = std::isnan(ad) ? INFINITY : ad;
      d.max_at = i;
    }
  }
  d.max_rel = d.scale > 0 ? d.max_abs / d.scale : 0.0;
  d.final_a = a.empty() ? 0.0 : a.back();
  d.final_b = b.empty() ? 0.0 : b.back();
  return d;
}

const std::string& unit_of(const Trace& t, const std::string& name) {
  static const std::string none;
  const auto it = t.units.find(name);
  return it == t.units.end() ? none : it->second;
}

const std::vector<double>& position(const Trace& t, const std::string& file) {
  const std::vector<double>* z = find_column(t, "z");
  if (!z || !find_column(t, "t") || z->empty())
    throw InputError(file + ": not a dose trace (no /trace/t and /trace/z, or no samples)");
  check_one_dip(*z, file);
  return *z;
}

void attribute_differences(PositionComparison& c, const Trace& a, const Trace& b) {
  for (const auto& [key, value] : a.number_attributes) {
    const auto it = b.number_attributes.find(key);
    if (it == b.number_attributes.end() || it->second == value || bookkeeping.count(key)) continue;
    const bool geo = std::find(geometry.begin(), geometry.end(), key) != geometry.end();
    (geo ? c.geometry_differs : c.others_differ).push_back(key);
  }
}

} // namespace

bool check_finished(const Trace& t, const std::string& file, bool allow_partial) {
  const auto it = t.number_attributes.find("partial");
  if (it == t.number_attributes.end() || it->second == 0) return false;
  if (!allow_partial)
    throw InputError(file + ": a partial trace (attribute partial = 1: its run was interrupted); finish it "
                            "with `dosator dose ... --resume`, or compare it anyway with --allow-partial");
  return true;
}

std::size_t bottom_sample(const std::vector<double>& z) {
  return static_cast<std::size_t>(std::min_element(z.begin(), z.end()) - z.begin());
}

void check_one_dip(const std::vector<double>& z, const std::string& file) {
  for (std::size_t i = 0; i < z.size(); ++i)
    if (!std::isfinite(z[i]))
      throw InputError(strprintf("%s: /trace/z[%zu] = %g is not finite", file.c_str(), i, z[i]));
  const std::size_t m = bottom_sample(z);
  for (std::size_t i = 0; i + 1 < z.size(); ++i) {
    const bool dipping = i < m;
    if (dipping ? z[i + 1] <= z[i] : z[i + 1] >= z[i]) continue;
    throw InputError(strprintf("%s: /trace/z %s at sample %zu (%.17g -> %.17g) during the %s: a trace of one "
                               "dip falls to its lowest position, then rises",
                               file.c_str(), dipping ? "rises" : "falls", i, z[i], z[i + 1],
                               dipping ? "dipping" : "withdrawal"));
  }
}

std::vector<PositionMatch> match_positions(const std::vector<double>& z_a, const std::vector<double>& z_b) {
  std::vector<PositionMatch> out;
  if (z_a.empty() || z_b.empty()) return std::vector<PositionMatch>(z_a.size());
  const std::size_t ma = bottom_sample(z_a), mb = bottom_sample(z_b);
  const PhaseRange a_dip{0, ma + 1, true}, a_up{ma, z_a.size(), false};
  const PhaseRange b_dip{0, mb + 1, true}, b_up{mb, z_b.size(), false};
  out.reserve(z_a.size());
  for (std::size_t i = 0; i < z_a.size(); ++i) {
    const bool dipping = i <= ma;
    const PhaseRange& pa = dipping ? a_dip : a_up;
    const PhaseRange& pb = dipping ? b_dip : b_up;
    out.push_back(match_one(pa.key(z_a, i), dwell_index(z_a, pa, i), z_b, pb));
  }
  return out;
}

double value_at(const PositionMatch& m, const std::vector<double>& b) {
  if (m.lower == m.upper) return b[m.lower];
  // (1 - w) b0 + w b1, not b0 + w (b1 - b0): exact at both ends.
  return (1.0 - m.weight) * b[m.lower] + m.weight * b[m.upper];
}

PositionComparison compare_by_position(const Trace& a, const Trace& b, const std::string& file_a,
                                       const std::string& file_b) {
  PositionComparison c;
  c.matches = match_positions(position(a, file_a), position(b, file_b));
  c.samples_a = a.column("t").size();
  c.samples_b = b.column("t").size();
  for (const PositionMatch& m : c.matches)
    c.outside += m.inside ? 0 : 1;
  for (std::size_t k = 0; k < a.names.size(); ++k) {
    const std::string& name = a.names[k];
    if (axes.count(name)) continue;
    const std::vector<double>* in_b = find_column(b, name);
    if (!in_b) {
      c.only_a.push_back(name);
      continue;
    }
    const std::string &ua = unit_of(a, name), &ub = unit_of(b, name);
    if (!ua.empty() && !ub.empty() && ua != ub)
      throw InputError(cat({"/trace/", name, " has unit ", ua, " in ", file_a, " but ", ub, " in ", file_b}));
    c.quantities.push_back(diff_quantity(name, ua.empty() ? ub : ua, a.columns[k], *in_b, c.matches));
  }
  for (const std::string& name : b.names)
    if (!axes.count(name) && !find_column(a, name)) c.only_b.push_back(name);
  attribute_differences(c, a, b);
  return c;
}

} // namespace dosator::validation
