// Contact-law parameters, exactly as named in configuration files, error messages and docs.
// All values are SI. Validation names the parameter, its value and the allowed range.
#pragma once
#include <string>
#include <string_view>

namespace dosator {

// Reference gravitational acceleration for the Bond-number cohesion of Eq. 15 (m/s^2). It is a material
// constant here, deliberately independent of the simulation's gravity setting, so that switching gravity
// off in a single-contact test does not switch cohesion off.
inline constexpr double bond_reference_gravity = 9.81;

// Hertz model, thesis Section 2.2 (Table 2 gives the calibrated values).
struct HertzParameters {
  double youngs_modulus = 25e6; // Y [Pa]
  double poisson_ratio = 0.3;   // nu [-]
  double restitution = 0.45;    // e [-], 1 = no damping
  double friction = 0.5;        // mu [-], Coulomb coefficient (static = dynamic)
  double bond_number = 400.0;   // Bo [-], constant cohesion F0 = -Bo rho g 4/3 pi R_eff^3 (Eq. 15, NOTES item 2)
};

// Tangential spring behaviour after a slip in the Luding model (NOTES.md item 4).
enum class SlipVariant {
  liggghts, // LIGGGHTS tan_luding: spring reset to the dynamic level, then free to regrow (default)
  hold      // thesis outlook 3.1.4: the spring stays at the dynamic level until its force falls below it
};

// Luding model, thesis Section 2.3 (Table 3 gives the calibrated values). Absolute values, SI: unlike
// LIGGGHTS, k2max and kc are stiffnesses, not ratios to k1, and mu_d is a coefficient, not mu_d/mu_s.
struct LudingParameters {
  double k1 = 100.0;     // loading stiffness [N/m]
  double k2max = 800.0;  // maximum un/reloading stiffness [N/m]
  double kc = 33.0;      // cohesive (adhesion) stiffness [N/m]
  double phi_f = 0.05;   // plasticity depth [-], delta_0 = phi_f 2 R_eff (Eq. 16)
  double f0 = -1e-5;     // constant pull-off force [N], <= 0 (attractive)
  double restitution = 0.8;
  double mu_s = 0.8;     // static friction coefficient [-]
  double mu_d = 0.3;     // dynamic friction coefficient [-], <= mu_s
  double f_k = 0.8;      // k_t / k1 [-] (Eq. 22)
  double f_gamma = 0.2;  // gamma_t / gamma_n [-] (Eq. 23)
  SlipVariant slip_variant = SlipVariant::liggghts;
};

enum class ContactModelKind { hertz, luding };

std::string_view to_string(ContactModelKind kind);
std::string_view to_string(SlipVariant variant);

// Throw InputError naming `context.name`, its value and the allowed range when a value is out of range.
// `context` is the configuration path of the table, e.g. "case.toml: [luding]".
void validate(const HertzParameters& p, std::string_view context);
void validate(const LudingParameters& p, std::string_view context);

// Helpers shared by every validated input (bed, dose, case files).
void require_positive(double value, std::string_view context, std::string_view name);
void require_non_negative(double value, std::string_view context, std::string_view name);
void require_range(double value, double lo, bool lo_inclusive, double hi, bool hi_inclusive,
                   std::string_view context, std::string_view name);

} // namespace dosator
