// Snapshots for ParaView: XML VTK unstructured grids (.vtu, ASCII) of the particles and of triangle
// meshes (the dosator tube surface), and .pvd collections that tie the snapshots of a run to their times.
// Every file is written atomically (temporary file + rename). Layouts: docs/file-formats.md.
#pragma once
#include "dosator/core/particles.hpp"
#include "dosator/core/vec3.hpp"

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace dosator {

// Points = particle centres, one VTK_VERTEX cell per particle (so that ParaView's Glyph filter and
// "Point Gaussian" representation work directly). Point data: radius, diameter [m], velocity [m/s],
// angular_velocity [rad/s], id, material. Reals at %.9g.
void write_particles_vtu(const std::filesystem::path& path, const Particles& particles);

// Triangle surface; triangles index into `vertices` (throws std::invalid_argument for an index out of range).
void write_mesh_vtu(const std::filesystem::path& path, const std::vector<Vec3>& vertices,
                    const std::vector<std::array<int, 3>>& triangles);

// Two time series of snapshots, written as `directory/particles.pvd` and `directory/tube.pvd`; each add_*
// records the entry and rewrites that .pvd atomically, so the collection on disk is always complete up to
// the last snapshot. A snapshot path inside `directory` is recorded relative to it (ParaView resolves it
// relative to the .pvd); other paths are recorded as given (a relative one is then relative to `directory`).
class PvdCollection {
public:
  struct Entry {
    double time = 0.0; // [s]
    std::string file;  // as written into the .pvd
  };

  explicit PvdCollection(std::filesystem::path directory);

  void add_particles(double time, const std::filesystem::path& file);
  void add_tube(double time, const std::filesystem::path& file);
  // A resumed run: take over the entries of the .pvd files already in `directory` whose time is <= `time`
  // (the snapshots written up to the checkpoint the run continues from; later ones are written again), so
  // that the collections keep the snapshots of the run's earlier segments. Files that are absent or hold
  // no readable entry give none; nothing is written here.
  void continue_until(double time);

  const std::vector<Entry>& particles() const { return particles_; }
  const std::vector<Entry>& tube() const { return tube_; }
  std::filesystem::path particles_pvd() const { return directory_ / "particles.pvd"; }
  std::filesystem::path tube_pvd() const { return directory_ / "tube.pvd"; }

private:
  std::string record(const std::filesystem::path& file) const;

  std::filesystem::path directory_;
  std::vector<Entry> particles_, tube_;
};

// The .pvd text of a series (exposed for tests and tools).
std::string pvd_text(const std::vector<PvdCollection::Entry>& entries);
// The entries of a .pvd text as pvd_text writes it (times read back exactly: written at %.17g); lines that
// are not a complete DataSet element are skipped.
std::vector<PvdCollection::Entry> pvd_entries(const std::string& text);

} // namespace dosator
