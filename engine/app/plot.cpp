// dosator plot: rho_rel and pressure over z_rel through scripts/plot_trace.py.
#include "subcommand.hpp"

#include "dosator/io/trace_file.hpp"

#include <CLI/CLI.hpp>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#ifndef DOSATOR_SCRIPT_DIR
#define DOSATOR_SCRIPT_DIR ""
#endif

namespace dosator::app {

namespace {

struct PlotArguments {
  std::vector<std::string> traces;
  std::string out;
};

// The plot script: $DOSATOR_SCRIPT_DIR if set, else <prefix>/share/dosator/scripts beside an installed
// program (cmake --install), else the source tree's engine/scripts (a program in its build tree).
std::filesystem::path plot_script() {
  namespace fs = std::filesystem;
  const char* name = "plot_trace.py";
  if (const char* dir = std::getenv("DOSATOR_SCRIPT_DIR")) return fs::path(dir) / name;
  const fs::path source = fs::path(DOSATOR_SCRIPT_DIR) / name;
  std::error_code ec;
  const fs::path installed = fs::read_symlink("/proc/self/exe", ec).parent_path().parent_path() / "share" /
                             "dosator" / "scripts" / name;
  return !ec && fs::exists(installed) ? installed : source;
}

int run_plot(const PlotArguments& a) {
  for (const std::string& t : a.traces)
    (void)read_trace(t); // clear errors before python starts
  const std::string script = plot_script().string();
  if (!std::filesystem::exists(script)) throw std::runtime_error("plot script not found: " + script);
  std::string cmd = "/usr/bin/python3 '" + script + "' --out '" + a.out + "'";
  for (const std::string& t : a.traces)
    cmd += " '" + t + "'";
  const int rc = std::system(cmd.c_str());
  if (rc != 0) throw std::runtime_error("plotting failed (" + cmd + ")");
  std::cout << "plot: " << a.out << "\n";
  return 0;
}

} // namespace

Subcommand add_plot(CLI::App& app) {
  auto a = std::make_shared<PlotArguments>();
  CLI::App* plot = app.add_subcommand("plot", "Plot rho_rel and pressure over z_rel for one or more traces");
  plot->add_option("TRACE", a->traces, "trace files (HDF5)")->required();
  plot->add_option("--out", a->out, "PNG to write")->required();
  return {plot, [a] { return run_plot(*a); }};
}

} // namespace dosator::app
