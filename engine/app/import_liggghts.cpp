// dosator import-liggghts: a bed file from a LIGGGHTS data file (docs/bed-and-dose.md).
#include "subcommand.hpp"

#include "dosator/io/liggghts_io.hpp"
#include "dosator/io/paths.hpp"
#include "dosator/process/bed_file.hpp"
#include "dosator/process/liggghts_bed.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

namespace dosator::app {

namespace {

struct ImportLiggghtsArguments {
  std::string data_file, out;
  std::optional<double> density, bed_height;
  bool quiet = false;
};

int run_import_liggghts(const ImportLiggghtsArguments& a) {
  check_files({{"DATA", a.data_file}}, {{"--out", a.out}});
  const LiggghtsData d = read_liggghts_data(a.data_file);
  ImportOptions o;
  o.density = a.density;
  o.bed_height = a.bed_height;
  o.source = a.data_file;
  const ImportedBed b = liggghts_to_bed(d, o);
  write_bed_file(a.out, b.bed);
  if (!a.quiet) {
    for (const std::string& n : b.notes)
      std::cerr << "dosator import-liggghts: note: " << n << "\n";
    std::printf("import-liggghts: %zu particles, box %.6g x %.6g m, density %.6g kg/m^3, bed height %.6g m\n",
                b.bed.state.particles.size(), b.bed.box_x, b.bed.box_y, b.bed.density, b.bed.bed_height);
    std::printf("bed: %s\n", a.out.c_str());
  }
  return 0;
}

} // namespace

Subcommand add_import_liggghts(CLI::App& app) {
  auto a = std::make_shared<ImportLiggghtsArguments>();
  CLI::App* import_liggghts = app.add_subcommand(
      "import-liggghts",
      "Make a bed file from a LIGGGHTS data file (atom_style granular; docs/bed-and-dose.md)");
  import_liggghts->add_option("DATA", a->data_file, "LIGGGHTS data file")->required();
  import_liggghts->add_option("--out", a->out, "bed file (HDF5)")->required();
  import_liggghts->add_option("--density", a->density,
                              "particle density for every atom [kg/m^3] (default: the file's)");
  import_liggghts->add_option("--bed-height", a->bed_height,
                              "bed height h [m] (default: the highest particle centre)");
  import_liggghts->add_flag("--quiet", a->quiet, "print nothing on success");
  return {import_liggghts, [a] { return run_import_liggghts(*a); }};
}

} // namespace dosator::app
