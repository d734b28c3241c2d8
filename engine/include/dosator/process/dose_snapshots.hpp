// ParaView snapshots of a dosing run: the particles and the tube's surface at one instant, as
// particles_<step>.vtu and tube_<step>.vtu in one folder, collected in particles.pvd and tube.pvd.
#pragma once
#include "dosator/core/simulation.hpp"
#include "dosator/io/vtk_output.hpp"
#include "dosator/process/tube.hpp"

#include <filesystem>
#include <memory>
#include <utility>

namespace dosator {

class SnapshotWriter {
public:
  explicit SnapshotWriter(std::filesystem::path directory) : directory_(std::move(directory)) {}
  // One snapshot at sim.time(); the folder and the collections are made at the first call.
  void write(const Simulation& sim, const DosatorTube& tube);
  // A run resumed at `time`: the collections on disk keep their entries up to it (PvdCollection::
  // continue_until), so that a resumed run's .pvd files list the same snapshots as an uninterrupted run's.
  void resume(double time);
  // The particles' file of the snapshot at `step` (whether written or not).
  std::filesystem::path particles_file(long step) const;
  std::filesystem::path tube_file(long step) const;

  static constexpr int tube_segments = 48; // divisions around the axis of the tube's surface mesh

private:
  void open();

  std::filesystem::path directory_;
  std::unique_ptr<PvdCollection> pvd_;
};

} // namespace dosator
