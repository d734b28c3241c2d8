// dosator tile-bed: nx x ny copies of a settled bed side by side, a bed of a larger box without settling it
// (process/bed_tiling.hpp; docs/bed-and-dose.md "A larger bed by tiling").
#include "subcommand.hpp"

#include "dosator/io/paths.hpp"
#include "dosator/process/bed_file.hpp"
#include "dosator/process/bed_tiling.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>
#include <string>
#include <vector>

namespace dosator::app {

namespace {

struct TileArguments {
  std::string bed, out;
  std::vector<int> copies; // nx, ny
};

int run_tile(const TileArguments& a) {
  check_files({{"BED", a.bed}}, {{"--out", a.out}});
  const BedFile bed = read_bed_file(a.bed);
  BedFile tiled = tile_bed(bed, a.copies[0], a.copies[1], a.bed);
  const std::size_t n = tiled.state.particles.size();
  const double x = tiled.box_x, y = tiled.box_y;
  write_bed_file(a.out, std::move(tiled));
  std::printf("tile-bed: %zu particles (%d x %d copies of %zu), box %.6g x %.6g m, height %.6g m: %s\n", n,
              a.copies[0], a.copies[1], bed.state.particles.size(), x, y, bed.bed_height, a.out.c_str());
  return 0;
}

} // namespace

Subcommand add_tile_bed(CLI::App& app) {
  auto a = std::make_shared<TileArguments>();
  CLI::App* tile = app.add_subcommand(
      "tile-bed",
      "Copies of a settled bed side by side in x and y: a bed of a larger box, contacts and histories kept");
  tile->add_option("BED", a->bed, "bed file (HDF5)")->required();
  tile->add_option("--copies", a->copies, "copies in x and y, e.g. --copies 2 2")->required()->expected(2);
  tile->add_option("--out", a->out, "the tiled bed (HDF5)")->required();
  return {tile, [a] { return run_tile(*a); }};
}

} // namespace dosator::app
