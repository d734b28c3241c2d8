#include "dosator/process/dose_snapshots.hpp"

#include <array>
#include <cstdio>
#include <string>
#include <vector>

namespace dosator {

namespace {

std::filesystem::path numbered(const std::filesystem::path& directory, const char* stem, long step) {
  char name[64];
  std::snprintf(name, sizeof name, "%s_%09ld.vtu", stem, step);
  return directory / std::string(name);
}

} // namespace

std::filesystem::path SnapshotWriter::particles_file(long step) const {
  return numbered(directory_, "particles", step);
}

std::filesystem::path SnapshotWriter::tube_file(long step) const {
  return numbered(directory_, "tube", step);
}

void SnapshotWriter::open() {
  if (pvd_) return;
  std::filesystem::create_directories(directory_);
  pvd_ = std::make_unique<PvdCollection>(directory_);
}

void SnapshotWriter::resume(double time) {
  if (!std::filesystem::exists(directory_)) return; // no snapshot yet: the first write makes the folder
  open();
  pvd_->continue_until(time);
}

void SnapshotWriter::write(const Simulation& sim, const DosatorTube& tube) {
  open();
  const std::filesystem::path particles = particles_file(sim.step_count());
  write_particles_vtu(particles, sim.particles());
  pvd_->add_particles(sim.time(), particles);
  std::vector<Vec3> vertices;
  std::vector<std::array<int, 3>> triangles;
  tube.surface_mesh(tube_segments, vertices, triangles);
  const std::filesystem::path mesh = tube_file(sim.step_count());
  write_mesh_vtu(mesh, vertices, triangles);
  pvd_->add_tube(sim.time(), mesh);
}

} // namespace dosator
