// The simulation a powder bed lives in (thesis 2.4.1): a box periodic in x and y over [0, box_x) x [0,
// box_y), open in z, with a floor plane at z = 0. Bed creation, `dosator step`, the LIGGGHTS import and the
// dosing run (which adds the tube) all build it here.
#pragma once
#include "dosator/core/simulation.hpp"

#include <vector>

namespace dosator {

// Box and floor: the floor is wall 0 ("floor", normal +z) with material 1. materials[0] is the particles',
// materials[1] the floor's, further entries belong to walls the caller adds (the dosing run's tube: 2).
Simulation make_bed_simulation(double box_x, double box_y, const SimulationSettings& settings,
                               std::vector<Material> materials);

// A bed's own simulation: particles and floor only, `settings` with its model replaced by `model`.
Simulation make_bed_simulation(ContactModelKind model, const Material& particles, const Material& floor,
                               double box_x, double box_y, const SimulationSettings& settings);

} // namespace dosator
