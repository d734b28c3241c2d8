// dosator slice: the particles cut by the plane through the tube's axis at the end of dipping (thesis
// Fig. 21), from a trace written with output.snapshot_at_bottom or from any particles snapshot.
#include "slice.hpp"

#include "console.hpp"
#include "scripts.hpp"
#include "subcommand.hpp"

#include "dosator/error.hpp"
#include "dosator/io/atomic_file.hpp"
#include "dosator/io/child_process.hpp"
#include "dosator/io/paths.hpp"
#include "dosator/io/trace_file.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <vector>

namespace fs = std::filesystem;

namespace dosator::app {

SliceFiles snapshot_files(const fs::path& particles) {
  const std::string name = particles.filename().string();
  const std::string stem = "particles_";
  if (name.rfind(stem, 0) != 0 || particles.extension() != ".vtu")
    throw InputError(particles.string() +
                     ": not a particles snapshot (particles_<step>.vtu of `dosator dose`)");
  return {particles, particles.parent_path() / ("tube_" + name.substr(stem.size()))};
}

std::optional<SliceFiles> bottom_snapshot(const Trace& trace, const fs::path& trace_path) {
  const auto it = trace.text_attributes.find("bottom_snapshot");
  if (it == trace.text_attributes.end()) return std::nullopt;
  const fs::path named(it->second);
  return snapshot_files(named.is_absolute() ? named : trace_path.parent_path() / named);
}

void draw_slice(const SliceFiles& in, const fs::path& png, const fs::path& csv, double pixel,
                const std::string& title) {
  for (const fs::path& p : {in.particles, in.tube})
    if (!fs::exists(p))
      throw InputError(p.string() + ": snapshot not found (written when the dose passes the end of dipping)");
  const std::string script = script_path("plot_slice.py").string();
  if (!fs::exists(script)) throw std::runtime_error("plot script not found: " + script);
  const auto run = [&](const fs::path& png_tmp, const fs::path& csv_tmp) {
    std::vector<std::string> argv = {"/usr/bin/python3",
                                     script,
                                     "--particles",
                                     in.particles.string(),
                                     "--tube",
                                     in.tube.string(),
                                     "--out",
                                     png_tmp.string(),
                                     "--title",
                                     title};
    if (!csv_tmp.empty()) argv.insert(argv.end(), {"--csv", csv_tmp.string()});
    if (pixel > 0) { // %.17g: std::to_string's fixed six decimals would pass 1e-7 m as 0
      char text[32];
      std::snprintf(text, sizeof text, "%.17g", pixel);
      argv.insert(argv.end(), {"--pixel", text});
    }
    const int status = run_child(argv); // an argument list, no shell (io/child_process.hpp)
    if (status != 0) throw std::runtime_error(script + ": exited with status " + std::to_string(status));
  };
  replace_file_atomically(png, [&](const fs::path& png_tmp) {
    if (csv.empty()) return run(png_tmp, {});
    replace_file_atomically(csv, [&](const fs::path& csv_tmp) { run(png_tmp, csv_tmp); });
  });
}

namespace {

struct SliceArguments {
  std::string input, out, csv;
  double pixel = 0;
};

int run_slice(const SliceArguments& a) {
  std::vector<NamedPath> outputs{{"--out", a.out}};
  if (!a.csv.empty()) outputs.push_back({"--csv", a.csv});
  check_files({{"INPUT", a.input}}, outputs);
  SliceFiles files;
  std::string title = fs::path(a.input).filename().string();
  if (fs::path(a.input).extension() == ".vtu") {
    files = snapshot_files(a.input);
  } else {
    const Trace trace = read_trace(a.input);
    warn_if_partial(trace, a.input, "slice");
    const std::optional<SliceFiles> bottom = bottom_snapshot(trace, a.input);
    if (!bottom)
      throw InputError(a.input + ": the trace names no snapshot at the end of dipping (run the dose with "
                                 "output.snapshot_at_bottom = true, or give a particles_<step>.vtu)");
    files = *bottom;
    title += ": end of dipping";
  }
  draw_slice(files, a.out, a.csv, a.pixel, title);
  std::cout << "slice: " << a.out << "\n";
  return 0;
}

} // namespace

Subcommand add_slice(CLI::App& app) {
  auto a = std::make_shared<SliceArguments>();
  CLI::App* c = app.add_subcommand(
      "slice", "Draw the particles cut by the plane through the tube's axis (the plug at the end of dipping, "
               "thesis Fig. 21) with the area fraction of the chamber's section");
  c->add_option(
       "INPUT", a->input,
       "a trace of a dose run with output.snapshot_at_bottom = true, or a particles_<step>.vtu snapshot")
      ->required();
  c->add_option("--out", a->out, "PNG to write")->required();
  c->add_option("--csv", a->csv, "area fraction per height bin of the chamber (CSV) to write");
  c->add_option("--pixel", a->pixel,
                "raster pixel for the area fraction [m] (default: a tenth of the smallest "
                "radius)")
      ->check(CLI::NonNegativeNumber);
  return {c, [a] { return run_slice(*a); }};
}

} // namespace dosator::app
