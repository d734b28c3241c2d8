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

int run_plot(const PlotArguments& a) {
  for (const std::string& t : a.traces)
    (void)read_trace(t); // clear errors before python starts
  std::string script = std::string(DOSATOR_SCRIPT_DIR) + "/plot_trace.py";
  if (const char* dir = std::getenv("DOSATOR_SCRIPT_DIR")) script = std::string(dir) + "/plot_trace.py";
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
