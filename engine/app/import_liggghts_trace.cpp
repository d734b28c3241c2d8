// dosator import-liggghts-trace: the output of an exported deck as a trace (process/liggghts_run.hpp).
#include "subcommand.hpp"

#include "dosator/io/paths.hpp"
#include "dosator/io/trace_file.hpp"
#include "dosator/process/liggghts_run.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <memory>
#include <string>

namespace dosator::app {

namespace {

struct ImportLiggghtsTraceArguments {
  std::string folder, out;
  bool quiet = false;
};

int run_import_liggghts_trace(const ImportLiggghtsTraceArguments& a) {
  const std::filesystem::path dir(a.folder);
  check_files({{"DIR/dose.txt", dir / "dose.txt"},
               {"DIR/run.info", dir / "run.info"},
               {"DIR/log.liggghts", dir / "log.liggghts"}},
              {{"--out", a.out}});
  const Trace t = import_liggghts_trace(dir);
  write_trace(a.out, t);
  if (!a.quiet)
    std::printf(
        "import-liggghts-trace: %zu samples, engine LIGGGHTS %s on %g process(es), final mass %.17g kg\n"
        "trace: %s\n",
        t.columns.front().size(), t.text_attributes.at("engine_version").c_str(),
        t.number_attributes.at("processes"), t.column("mass").back(), a.out.c_str());
  return 0;
}

} // namespace

Subcommand add_import_liggghts_trace(CLI::App& app) {
  auto a = std::make_shared<ImportLiggghtsTraceArguments>();
  CLI::App* cmd =
      app.add_subcommand("import-liggghts-trace", "Read the output of an exported LIGGGHTS deck as a trace");
  cmd->add_option("DIR", a->folder, "folder of export-liggghts-run, after the deck ran")->required();
  cmd->add_option("--out", a->out, "trace file (HDF5)")->required();
  cmd->add_flag("--quiet", a->quiet, "print nothing on success");
  return {cmd, [a] { return run_import_liggghts_trace(*a); }};
}

} // namespace dosator::app
