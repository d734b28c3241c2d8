#include "dosator/process/bed_simulation.hpp"

#include <memory>
#include <utility>

namespace dosator {

Simulation make_bed_simulation(double box_x, double box_y, const SimulationSettings& settings,
                               std::vector<Material> materials) {
  Box box;
  box.lo = {0, 0, 0};
  box.hi = {box_x, box_y, 0};
  box.periodic = {true, true, false};
  Simulation sim(box, settings, std::move(materials));
  auto floor = std::make_unique<PlaneWall>(Vec3{0, 0, 0}, Vec3{0, 0, 1});
  floor->material = 1;
  floor->name = "floor";
  sim.add_wall(std::move(floor));
  return sim;
}

Simulation make_bed_simulation(ContactModelKind model, const Material& particles, const Material& floor,
                               double box_x, double box_y, const SimulationSettings& settings) {
  SimulationSettings s = settings;
  s.model = model;
  return make_bed_simulation(box_x, box_y, s, {particles, floor});
}

} // namespace dosator
