// dosator export: a trace as CSV.
#include "subcommand.hpp"

#include "console.hpp"
#include "dosator/io/paths.hpp"
#include "dosator/io/trace_file.hpp"

#include <CLI/CLI.hpp>

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

namespace dosator::app {

namespace {

struct ExportArguments {
  std::string trace, out;
  bool csv = true;
};

int run_export(const ExportArguments& a) {
  const std::string path =
      a.out.empty() ? std::filesystem::path(a.trace).replace_extension(".csv").string() : a.out;
  check_files({{"TRACE", a.trace}}, {{a.out.empty() ? "the CSV (TRACE with .csv)" : "--out", path}});
  const Trace t = read_trace(a.trace);
  warn_if_partial(t, a.trace, "export");
  write_trace_csv(path, t);
  std::cout << "csv: " << path << "\n";
  return 0;
}

} // namespace

Subcommand add_export(CLI::App& app) {
  auto a = std::make_shared<ExportArguments>();
  CLI::App* exportcmd = app.add_subcommand("export", "Convert a trace to CSV");
  exportcmd->add_option("TRACE", a->trace, "trace file (HDF5)")->required();
  exportcmd->add_flag("--csv", a->csv, "write CSV (the default and only format)");
  exportcmd->add_option("--out", a->out, "CSV path (default: TRACE with .csv)");
  return {exportcmd, [a] { return run_export(*a); }};
}

} // namespace dosator::app
