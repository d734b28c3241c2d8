// A single-contact case: one moving sphere above a wall (z = 0) or above a partner sphere centred at the
// origin. Input of `dosator contact CASE.toml` (see docs/contact-runner.md) and of the analytic references.
#pragma once
#include "dosator/contact/laws.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace dosator {

enum class PartnerKind { wall, particle };

// The parameters of every law (case.hertz, case.luding, ...): only `model`'s table is read and used.
struct ContactCase : LawTables {
  ContactModelKind model = ContactModelKind::hertz;
  PartnerKind partner = PartnerKind::wall;
  bool partner_fixed = true;    // partner particle held in space; its mass still enters m_eff (Eq. 8)
  double radius = 1e-4;         // moving particle [m]
  double partner_radius = 1e-4; // [m]
  double density = 1539.0;      // both particles [kg/m^3]
  double vz = -0.1;             // initial z-velocity of the moving particle [m/s], negative approaches
  double vx = 0.0;              // initial x-velocity [m/s]
  double omega_y = 0.0;         // initial y-angular velocity [rad/s]
  double gap = 0.0;             // initial surface gap [m]; negative = initial overlap
  double gravity = 0.0;         // [m/s^2] along -z
  double dt = 1e-8;             // [s]
  double duration = 1e-5;       // [s]
  long output_every = 1;        // steps between trace rows
};

// Parse and validate a case file; `overrides` are "key=value" strings applied on top (dotted keys for
// tables, e.g. "luding.k1=200"). Unknown keys, wrong types and out-of-range values throw InputError
// naming the file, the key and the value.
ContactCase load_contact_case(const std::filesystem::path& file, const std::vector<std::string>& overrides);

// Validate every field (also used for cases built in code).
void validate(const ContactCase& c, std::string_view context);

} // namespace dosator
