#include "dosator/contact/parameters.hpp"

#include "dosator/error.hpp"

#include <cmath>
#include <sstream>

namespace dosator {

std::string_view to_string(ContactModelKind kind) {
  return kind == ContactModelKind::hertz ? "hertz" : "luding";
}
std::string_view to_string(SlipVariant variant) {
  return variant == SlipVariant::liggghts ? "liggghts" : "hold";
}

namespace {
[[noreturn]] void fail(double value, std::string_view context, std::string_view name, std::string_view range) {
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
    const std::string range = std::string(lo_inclusive ? "in [" : "in (") + fmt(lo) + ", " + fmt(hi) +
                              (hi_inclusive ? "]" : ")");
    fail(value, context, name, range);
  }
}

void validate(const HertzParameters& p, std::string_view context) {
  require_positive(p.youngs_modulus, context, "youngs_modulus");
  // nu < 0.5 keeps Y_eff finite (Eq. 9); nu > -1 keeps G_eff positive (Eq. 10).
  require_range(p.poisson_ratio, -1.0, false, 0.5, false, context, "poisson_ratio");
  require_range(p.restitution, 0.0, false, 1.0, true, context, "restitution");
  require_non_negative(p.friction, context, "friction");
  require_non_negative(p.bond_number, context, "bond_number");
}

void validate(const LudingParameters& p, std::string_view context) {
  require_positive(p.k1, context, "k1");
  if (!(p.k2max >= p.k1) || !std::isfinite(p.k2max))
    fail(p.k2max, context, "k2max", ">= k1 = " + fmt(p.k1) + " (0 < k1 <= k2max)");
  require_non_negative(p.kc, context, "kc");
  require_range(p.phi_f, 0.0, true, 1.0, true, context, "phi_f");
  if (!(p.f0 <= 0.0) || !std::isfinite(p.f0)) fail(p.f0, context, "f0", "<= 0 (a pull-off force is attractive)");
  require_range(p.restitution, 0.0, false, 1.0, true, context, "restitution");
  require_non_negative(p.mu_s, context, "mu_s");
  if (!(p.mu_d >= 0.0 && p.mu_d <= p.mu_s))
    fail(p.mu_d, context, "mu_d", "in [0, mu_s] with mu_s = " + fmt(p.mu_s));
  require_positive(p.f_k, context, "f_k");
  require_non_negative(p.f_gamma, context, "f_gamma");
}

} // namespace dosator
