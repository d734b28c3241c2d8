// dosator bed: create a settled powder bed (docs/bed-and-dose.md). The settling checkpoints to
// <out>.checkpoint.h5 every output.checkpoint_minutes; SIGINT / SIGTERM stop it within 64 steps with a
// checkpoint and exit 130 without writing a bed (an unsettled bed is no bed); --resume continues it.
#include "subcommand.hpp"

#include "console.hpp"
#include "dosator/io/lock_file.hpp"
#include "dosator/io/paths.hpp"
#include "dosator/process/bed.hpp"
#include "dosator/process/bed_file.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

namespace dosator::app {

namespace {

struct BedArguments {
  std::string file, out;
  std::vector<std::string> sets;
  int threads = 0;
  bool resume = false, force_dt = false, quiet = false;
};

int run_bed(const BedArguments& a) {
  const BedCheckpointing checkpointing{a.out + ".checkpoint.h5", a.resume};
  check_files({{"BED", a.file}}, {{"--out", a.out}, {"the checkpoint", checkpointing.file.string()}});
  BedConfig c = load_bed_config(a.file, a.sets);
  if (a.threads > 0) c.threads = a.threads;
  c.force_dt = a.force_dt;
  const OutputLock lock(a.out); // one writer of the bed and its checkpoint
  lock.remove_stale_temporaries(a.out);
  lock.remove_stale_temporaries(checkpointing.file);
  BedReport report;
  stop_on_signals();
  const auto progress = [&](double t, double rms, double rate) {
    if (!a.quiet)
      std::fprintf(
          stderr,
          "dosator bed: t = %7.2f ms, rms speed %.3e m/s (settled below %.1e), %.2f M particle-steps/s%s",
          t * 1e3, rms, c.settle_rms_speed, rate / 1e6, progress_end());
  };
  Simulation sim = create_bed(c, report, progress, &stop_requested(), checkpointing);
  if (!a.quiet && progress_on_tty()) std::fprintf(stderr, "\n");
  if (report.interrupted) {
    std::fprintf(stderr,
                 "dosator bed: interrupted at t = %.2f ms before the bed settled; %s not written, checkpoint "
                 "%s written. Continue with the same command and --resume.\n",
                 sim.time() * 1e3, a.out.c_str(), checkpointing.file.c_str());
    return 130;
  }
  BedFile file = make_bed_file(c, report, sim.state()); // tiled when the configuration says so
  const std::size_t particles = file.state.particles.size();
  const double box_x = file.box_x, box_y = file.box_y;
  write_bed_file(a.out, std::move(file));
  std::error_code ec;
  std::filesystem::remove(checkpointing.file, ec); // the bed is written: nothing to resume
  if (a.quiet) return 0;
  std::cout << report.describe();
  if (c.tiles_x > 1 || c.tiles_y > 1)
    std::printf("\ntiled %d x %d (box.tiles_x, tiles_y): %zu particles, box %.6g x %.6g m", c.tiles_x,
                c.tiles_y, particles, box_x, box_y);
  std::cout << "\nbed: " << a.out << "\n";
  return 0;
}

} // namespace

Subcommand add_bed(CLI::App& app) {
  auto a = std::make_shared<BedArguments>();
  CLI::App* bed = app.add_subcommand("bed", "Create a settled powder bed (docs/bed-and-dose.md)");
  bed->add_option("BED", a->file, "bed configuration (TOML)")->required();
  bed->add_option("--out", a->out, "bed file (HDF5)")->required();
  bed->add_option("--set", a->sets, "override a key (repeatable)");
  bed->add_option("--threads", a->threads, "OpenMP threads (results do not depend on it; 0: default)")
      ->check(CLI::Validator(check_threads, "INT>=0"));
  bed->add_flag("--resume", a->resume,
                "continue from <out>.checkpoint.h5 (bitwise identical to an uninterrupted run)");
  bed->add_flag("--force-dt", a->force_dt, "run even if dt is unsafe");
  bed->add_flag("--quiet", a->quiet, "no progress or report");
  return {bed, [a] { return run_bed(*a); }};
}

} // namespace dosator::app
