#include "dosator/process/dose_snapshots.hpp"

#include <array>
#include <cstdio>
#include <vector>

namespace dosator {

void SnapshotWriter::write(const Simulation& sim, const DosatorTube& tube) {
  if (!pvd_) {
    std::filesystem::create_directories(directory_);
    pvd_ = std::make_unique<PvdCollection>(directory_);
  }
  char name[64];
  std::snprintf(name, sizeof name, "particles_%09ld.vtu", sim.step_count());
  write_particles_vtu(directory_ / name, sim.particles());
  pvd_->add_particles(sim.time(), directory_ / name);
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> triangles;
  tube.surface_mesh(tube_segments, vertices, triangles);
  std::snprintf(name, sizeof name, "tube_%09ld.vtu", sim.step_count());
  write_mesh_vtu(directory_ / name, vertices, triangles);
  pvd_->add_tube(sim.time(), directory_ / name);
}

} // namespace dosator
