#include "dosator/contact/parameters.hpp"

#include "dosator/contact/law_traits.hpp"

#include "dosator/error.hpp"

#include <cmath>
#include <sstream>
#include <string>

namespace dosator {

std::string_view to_string(SlipVariant variant) {
  return slip_variant_names[static_cast<std::size_t>(variant)];
}

namespace {
[[noreturn]] void fail(double value, std::string_view context, std::string_view name,
                       std::string_view range) {
  std::ostringstream msg;
  msg.precision(17);
  msg << context << (context.empty() ? "" : ": ") << name << " = " << value << " is out of range: must be "
      << range;
  throw InputError(msg.str());
}
std::string fmt(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}
} // namespace

void require_positive(double value, std::string_view context, std::string_view name) {
  if (!(value > 0.0) || !std::isfinite(value)) fail(value, context, name, "> 0 and finite");
}
void require_non_negative(double value, std::string_view context, std::string_view name) {
  if (!(value >= 0.0) || !std::isfinite(value)) fail(value, context, name, ">= 0 and finite");
}
void require_range(double value, double lo, bool lo_inclusive, double hi, bool hi_inclusive,
                   std::string_view context, std::string_view name) {
  const bool ok_lo = lo_inclusive ? value >= lo : value > lo;
  const bool ok_hi = hi_inclusive ? value <= hi : value < hi;
  if (!(ok_lo && ok_hi) || !std::isfinite(value)) {
    const std::string range =
        std::string(lo_inclusive ? "in [" : "in (") + fmt(lo) + ", " + fmt(hi) + (hi_inclusive ? "]" : ")");
    fail(value, context, name, range);
  }
}

namespace {
// A bound as a range prints it: the number, or the parameter's name ("k1").
std::string bound_text(const Bound& b, double value) {
  return b.parameter.empty() ? fmt(value) : std::string(b.parameter);
}
// "k1 = 100": the value a parameter bound had.
std::string bound_value(const Bound& b, double value) {
  return std::string(b.parameter) + " = " + fmt(value);
}

// One-sided: "> 0 and finite", ">= k1 = 100 (note)"; two-sided: "in (0, 1]", "in [0, mu_s] with mu_s = 0.8".
std::string range_text(const Range& range, double lo, double hi) {
  const bool has_lo = !range.lo.parameter.empty() || lo != -Range::inf;
  const bool has_hi = !range.hi.parameter.empty() || hi != Range::inf;
  std::ostringstream s;
  if (has_lo && has_hi) {
    s << (range.lo.inclusive ? "in [" : "in (") << bound_text(range.lo, lo) << ", "
      << bound_text(range.hi, hi) << (range.hi.inclusive ? "]" : ")");
    if (!range.lo.parameter.empty()) s << " with " << bound_value(range.lo, lo);
    if (!range.hi.parameter.empty()) s << " with " << bound_value(range.hi, hi);
  } else {
    const Bound& b = has_lo ? range.lo : range.hi;
    const double v = has_lo ? lo : hi;
    s << (has_lo ? (b.inclusive ? ">= " : "> ") : (b.inclusive ? "<= " : "< "))
      << (b.parameter.empty() ? fmt(v) : bound_value(b, v));
    if (range.note.empty()) s << " and finite";
  }
  if (!range.note.empty()) s << " " << range.note;
  return s.str();
}
} // namespace

void require_in_range(double value, const Range& range, double lo, double hi, std::string_view context,
                      std::string_view name) {
  const bool ok_lo = range.lo.inclusive ? value >= lo : value > lo;
  const bool ok_hi = range.hi.inclusive ? value <= hi : value < hi;
  if (!(ok_lo && ok_hi) || !std::isfinite(value)) fail(value, context, name, range_text(range, lo, hi));
}

} // namespace dosator
