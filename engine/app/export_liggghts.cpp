// dosator export-liggghts: a bed as a LIGGGHTS data file (atom_style granular, with Velocities).
#include "subcommand.hpp"

#include "dosator/io/liggghts_io.hpp"
#include "dosator/io/paths.hpp"
#include "dosator/process/bed_file.hpp"
#include "dosator/process/liggghts_bed.hpp"
#include "dosator/version.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

namespace dosator::app {

namespace {

struct ExportLiggghtsArguments {
  std::string bed, out;
  bool quiet = false;
};

int run_export_liggghts(const ExportLiggghtsArguments& a) {
  const std::string& bed = a.bed;
  check_files({{"BED", bed}}, {{"--out", a.out}});
  const BedFile b = read_bed_file(bed);
  const std::string title = "LIGGGHTS data file (atom_style granular, SI) written by dosator " +
                            std::string(version) + " from " + std::filesystem::path(bed).filename().string();
  const LiggghtsData d = bed_to_liggghts(b, title);
  write_liggghts_data(a.out, d);
  if (!a.quiet)
    std::printf("export-liggghts: %zu atoms, box %.17g x %.17g x %.17g m, neighbour skin %.17g m\ndata: %s\n",
                d.atoms.size(), d.hi.x, d.hi.y, d.hi.z, b.state.list.skin, a.out.c_str());
  return 0;
}

} // namespace

Subcommand add_export_liggghts(CLI::App& app) {
  auto a = std::make_shared<ExportLiggghtsArguments>();
  CLI::App* export_liggghts = app.add_subcommand(
      "export-liggghts", "Write a bed as a LIGGGHTS data file (atom_style granular, with Velocities)");
  export_liggghts->add_option("BED", a->bed, "bed file (HDF5)")->required();
  export_liggghts->add_option("--out", a->out, "LIGGGHTS data file")->required();
  export_liggghts->add_flag("--quiet", a->quiet, "print nothing on success");
  return {export_liggghts, [a] { return run_export_liggghts(*a); }};
}

} // namespace dosator::app
