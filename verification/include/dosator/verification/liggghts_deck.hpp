// A single-contact case (dosator::ContactCase, docs/contact-runner.md) as a LIGGGHTS-PUBLIC 3.8.0 input deck,
// for `dosator verify --engine liggghts` (issue 19, item 4).
//
// Material mapping (checked against LIGGGHTS-PUBLIC's normal_model_luding.h, tangential_model_luding.h and
// global_properties.cpp; NOTES "The peer on this machine"): Hertz E, nu per atom type, e and mu per type
// pair; Luding LoadingStiffness = k1, UnloadingStiffness = k2max/k1, coefficientAdhesionStiffness = kc/k1,
// coefficientPlasticityDepth = phi_f, pullOffForce = f0 (signed, added to F_n), coefficientRestitution = e,
// coefficientFriction = mu_s, FluidViscosity = mu_d/mu_s, FrictionViscosity = f_gamma (gamma_t = f_gamma
// gamma_n), coeffFrictionStiffness = f_k (k_t = f_k k1). The wall (`fix wall/gran ... primitive type 1`)
// and the partner have the particle's atom type, hence its material, as in our runner.
#pragma once
#include "dosator/io/liggghts_io.hpp"
#include "dosator/process/contact_case.hpp"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace dosator::verification {

// Whether LIGGGHTS-PUBLIC can run the case as it is, and if not, why.
struct LiggghtsExpressibility {
  bool expressible = true;
  std::string reason; // empty when expressible
};
LiggghtsExpressibility liggghts_expressibility(const ContactCase& c);

// One `fix property/global` line: NAME, its kind ("peratomtype" or "peratomtypepair 1") and value.
struct LiggghtsProperty {
  std::string name, kind;
  double value = 0;
};
// The case's law parameters in LIGGGHTS' names and units (throws std::invalid_argument for a case that is
// not expressible).
std::vector<LiggghtsProperty> liggghts_properties(const ContactCase& c);

// The bodies as a LIGGGHTS data file (io/liggghts_io.hpp writes it with %.17g): a cubic box around the
// origin that holds the run, the mover (id 1) at the runner's initial centre with its velocity and spin,
// the partner (id 2) at rest at the origin.
LiggghtsData liggghts_case_data(const ContactCase& c);

struct LiggghtsDeckOptions {
  std::filesystem::path data;      // liggghts_case_data(c), written by the caller
  std::filesystem::path dump;      // written by the deck: one frame per step (see liggghts_dump.hpp)
  std::optional<bool> limit_force; // LIGGGHTS' `limitForce` setting; unset: the model's default
};

// False for a path LIGGGHTS' input parser would split or expand (whitespace, quotes, '$', '#', '&').
bool liggghts_safe_path(const std::filesystem::path& p);

// The whole deck: settings, the data file, material, the wall, gravity, integrator, dump, run.
// Every real is written with %.17g so LIGGGHTS reads the case's doubles exactly. std::invalid_argument
// for a case that is not expressible or an unsafe dump path.
std::string liggghts_deck(const ContactCase& c, const LiggghtsDeckOptions& options);

// The number of steps the deck runs (as run_contact_case: lround(duration / dt)).
long liggghts_steps(const ContactCase& c);

} // namespace dosator::verification
