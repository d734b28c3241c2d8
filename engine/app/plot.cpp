// dosator plot: rho_rel and pressure over z_rel through scripts/plot_trace.py (a child process with an argv
// list, never a shell command).
#include "scripts.hpp"
#include "subcommand.hpp"

#include "console.hpp"
#include "dosator/io/atomic_file.hpp"
#include "dosator/io/child_process.hpp"
#include "dosator/io/paths.hpp"
#include "dosator/io/trace_file.hpp"

#include <CLI/CLI.hpp>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace dosator::app {

namespace {

// The script exited non-zero; it has printed its one-line reason ("plot_trace.py: FILE: reason").
struct PlotFailed {};

struct PlotArguments {
  std::vector<std::string> traces;
  std::string out;
};

int run_plot(const PlotArguments& a) {
  std::vector<NamedPath> inputs;
  for (const std::string& t : a.traces)
    inputs.push_back({"TRACE", t});
  check_files(inputs, {{"--out", a.out}});
  for (const std::string& t : a.traces)
    warn_if_partial(read_trace(t), t, "plot"); // clear errors before python starts
  const std::string script = script_path("plot_trace.py").string();
  if (!std::filesystem::exists(script)) throw std::runtime_error("plot script not found: " + script);
  // An argv list, no shell: names with quotes, spaces, ';' or '$(...)' reach the script as they are. The
  // script writes the temporary file of the atomic writer (a symlink --out is written through).
  replace_file_atomically(a.out, [&](const std::filesystem::path& tmp) {
    std::vector<std::string> argv = {"/usr/bin/python3", script, "--out", tmp.string(), "--"};
    argv.insert(argv.end(), a.traces.begin(), a.traces.end());
    const int status = run_child(argv);
    if (status == 1) throw PlotFailed{};
    if (status != 0) throw std::runtime_error(script + ": exited with status " + std::to_string(status));
  });
  std::cout << "plot: " << a.out << "\n";
  return 0;
}

} // namespace

Subcommand add_plot(CLI::App& app) {
  auto a = std::make_shared<PlotArguments>();
  CLI::App* plot = app.add_subcommand("plot", "Plot rho_rel and pressure over z_rel for one or more traces");
  plot->add_option("TRACE", a->traces, "trace files (HDF5)")->required();
  plot->add_option("--out", a->out, "PNG to write")->required();
  return {plot, [a] {
            try {
              return run_plot(*a);
            } catch (const PlotFailed&) {
              return 1;
            }
          }};
}

} // namespace dosator::app
