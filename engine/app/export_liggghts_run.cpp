// dosator export-liggghts-run: a dosing run as a runnable LIGGGHTS deck (process/liggghts_run.hpp).
#include "subcommand.hpp"

#include "dosator/io/paths.hpp"
#include "dosator/process/liggghts_run.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace dosator::app {

namespace {

struct ExportLiggghtsRunArguments {
  std::string file, bed, out, hertz_cohesion;
  std::vector<std::string> sets;
  int processes = 1;
  bool quiet = false;
};

int run_export_liggghts_run(const ExportLiggghtsRunArguments& a) {
  check_files({{"RUN", a.file}, {"--bed", a.bed}}, {});
  const DoseConfig c = load_dose_config(a.file, a.sets);
  LiggghtsRunOptions o;
  o.processes = a.processes;
  if (!a.hertz_cohesion.empty())
    o.hertz_cohesion = a.hertz_cohesion == "sjkr" ? HertzCohesion::sjkr : HertzCohesion::none;
  const LiggghtsRunExport e = export_liggghts_run(c, a.bed, a.out, o);
  // What differs is said on stderr even with --quiet: nothing is changed silently.
  for (const std::string& n : e.notes)
    std::fprintf(stderr, "export-liggghts-run: note: %s\n", n.c_str());
  if (!a.quiet)
    std::printf(
        "export-liggghts-run: %zu particles, %ld steps, tube meshes of %d sides (area error %.3g < 1e-3)\n"
        "deck: %s/in.dose (run: %s/run.sh, %d process%s)\n",
        e.particles, e.steps, e.sides, e.area_error, a.out.c_str(), a.out.c_str(), a.processes,
        a.processes == 1 ? "" : "es");
  return 0;
}

} // namespace

Subcommand add_export_liggghts_run(CLI::App& app) {
  auto a = std::make_shared<ExportLiggghtsRunArguments>();
  CLI::App* cmd = app.add_subcommand("export-liggghts-run", "Write a dosing run as a runnable LIGGGHTS deck");
  cmd->add_option("RUN", a->file, "run configuration (TOML)")->required();
  cmd->add_option("--bed", a->bed, "bed file written by `dosator bed`")->required();
  cmd->add_option("--out", a->out, "folder for the deck (made if missing)")->required();
  cmd->add_option("--set", a->sets, "override a key (repeatable)");
  cmd->add_option("--processes", a->processes, "MPI processes of run.sh (default 1)");
  cmd->add_option("--hertz-cohesion", a->hertz_cohesion,
                  "Hertz with bond_number > 0: sjkr (SJKR matched at the resting overlap) or none")
      ->check(CLI::IsMember({"sjkr", "none"}));
  cmd->add_flag("--quiet", a->quiet, "print nothing on success but the notes");
  return {cmd, [a] { return run_export_liggghts_run(*a); }};
}

} // namespace dosator::app
