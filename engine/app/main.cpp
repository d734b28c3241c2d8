// dosator: command-line front end. Exit codes: 0 success, 2 bad input (message on stderr), 1 other failure,
// 130 interrupted by SIGINT/SIGTERM (a checkpoint and a valid partial trace were written).
#include "dosator/process/bed.hpp"
#include "dosator/process/bed_file.hpp"
#include "dosator/process/step.hpp"
#include "dosator/process/contact_runner.hpp"
#include "dosator/process/dose.hpp"
#include "dosator/error.hpp"
#include "dosator/io/state_file.hpp"
#include "dosator/io/trace_file.hpp"
#include "dosator/io/liggghts_io.hpp"
#include "dosator/process/liggghts_bed.hpp"
#include "dosator/validation/validation.hpp"
#include "dosator/version.hpp"
#ifdef DOSATOR_HAVE_VERIFY
#include "dosator/verification/verification.hpp"
#endif

#include <CLI/CLI.hpp>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <map>
#include <optional>
#include <unistd.h>

#ifndef DOSATOR_SCRIPT_DIR
#define DOSATOR_SCRIPT_DIR ""
#endif
#ifndef DOSATOR_VALIDATION_DIR
#define DOSATOR_VALIDATION_DIR "validation"
#endif

namespace {

std::atomic<bool> stop_requested{false};
// Progress lines: rewritten in place on a terminal; on a pipe or file (CI logs) one line every 30 s.
const bool progress_tty = ::isatty(STDERR_FILENO) != 0;
const char* progress_end() { return progress_tty ? "   \r" : "\n"; }
extern "C" void on_signal(int /*sig*/) { stop_requested.store(true); }

std::string format_duration(double s) {
  char b[64];
  if (s < 120) std::snprintf(b, sizeof b, "%.0f s", s);
  else if (s < 7200) std::snprintf(b, sizeof b, "%.1f min", s / 60);
  else std::snprintf(b, sizeof b, "%.1f h", s / 3600);
  return b;
}

int run_contact(const std::string& case_file, const std::vector<std::string>& sets, const std::string& out,
                bool force_dt, bool quiet) {
  const dosator::ContactCase c = dosator::load_contact_case(case_file, sets);
  const dosator::ContactRunResult r = dosator::run_contact_case(c, force_dt);
  dosator::write_contact_trace_csv(out, r.rows);
  if (!quiet) {
    std::cerr << "dosator contact: " << r.time_step.describe() << "\n";
    std::cout << "trace: " << out << " (" << r.rows.size() << " rows)\n";
  }
  return 0;
}

int run_bed(const std::string& file, const std::vector<std::string>& sets, const std::string& out, int threads,
            bool force_dt, bool quiet) {
  dosator::BedConfig c = dosator::load_bed_config(file, sets);
  if (threads > 0) c.threads = threads;
  c.force_dt = force_dt;
  dosator::BedReport report;
  dosator::Simulation sim = dosator::create_bed(c, report, [&](double t, double rms, double rate) {
    if (!quiet)
      std::fprintf(stderr, "dosator bed: t = %7.2f ms, rms speed %.3e m/s (settled below %.1e), %.2f M particle-steps/s%s",
                   t * 1e3, rms, c.settle_rms_speed, rate / 1e6, progress_end());
  });
  if (!quiet && progress_tty) std::fprintf(stderr, "\n");
  dosator::write_bed_file(out, dosator::make_bed_file(c, report, sim.state()));
  if (!quiet) std::cout << report.describe() << "\nbed: " << out << "\n";
  return 0;
}

int run_dose(const std::string& file, const std::vector<std::string>& sets, const std::string& bed,
             const std::string& out, bool resume, int threads, bool force_dt, bool quiet) {
  dosator::DoseConfig c = dosator::load_dose_config(file, sets);
  if (threads > 0) c.threads = threads;
  c.force_dt = force_dt;
  dosator::DoseOptions o;
  o.resume = resume;
  o.stop = &stop_requested;
  o.progress_seconds = progress_tty ? 2.0 : 30.0;
  if (!quiet)
    o.progress = [](const dosator::DoseProgress& p) {
      std::fprintf(stderr, "dosator dose: t = %7.2f / %.2f ms (%3.0f%%), tube at %.3f mm, chamber %.3f mg, %.2f M particle-steps/s, ETA %s%s",
                   p.time * 1e3, p.end_time * 1e3, 100 * p.time / p.end_time, p.tube_z * 1e3, p.mass * 1e6,
                   p.rate / 1e6, format_duration(p.eta_seconds).c_str(), progress_end());
    };
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  const dosator::DoseOutcome r = dosator::run_dose(c, bed, out, o);
  if (!quiet && progress_tty) std::fprintf(stderr, "\n");
  if (r.interrupted) {
    std::cerr << "dosator dose: interrupted at step " << r.steps << "; checkpoint and partial trace written. "
              << "Continue with the same command and --resume.\n";
    return 130;
  }
  if (!quiet)
    std::printf("dose: %zu particles, %ld steps, theta = %.4f, dosed mass %.4f mg, wall time %s\ntrace: %s\n",
                r.particles, r.steps, r.motion.theta, r.final_mass * 1e6, format_duration(r.wall_seconds).c_str(),
                out.c_str());
  return 0;
}

int run_export(const std::string& trace, const std::string& out) {
  const dosator::Trace t = dosator::read_trace(trace);
  const std::string path = out.empty() ? std::filesystem::path(trace).replace_extension(".csv").string() : out;
  dosator::write_trace_csv(path, t);
  std::cout << "csv: " << path << "\n";
  return 0;
}

int run_plot(const std::vector<std::string>& traces, const std::string& out) {
  for (const std::string& t : traces) (void)dosator::read_trace(t); // clear errors before python starts
  std::string script = std::string(DOSATOR_SCRIPT_DIR) + "/plot_trace.py";
  if (const char* dir = std::getenv("DOSATOR_SCRIPT_DIR")) script = std::string(dir) + "/plot_trace.py";
  if (!std::filesystem::exists(script)) throw std::runtime_error("plot script not found: " + script);
  std::string cmd = "/usr/bin/python3 '" + script + "' --out '" + out + "'";
  for (const std::string& t : traces) cmd += " '" + t + "'";
  const int rc = std::system(cmd.c_str());
  if (rc != 0) throw std::runtime_error("plotting failed (" + cmd + ")");
  std::cout << "plot: " << out << "\n";
  return 0;
}

int run_import_liggghts(const std::string& data_file, const std::string& out,
                        const std::optional<double>& density, const std::optional<double>& bed_height,
                        bool quiet) {
  const dosator::LiggghtsData d = dosator::read_liggghts_data(data_file);
  dosator::ImportOptions o;
  o.density = density;
  o.bed_height = bed_height;
  o.source = data_file;
  const dosator::ImportedBed b = dosator::liggghts_to_bed(d, o);
  dosator::write_bed_file(out, b.bed);
  if (!quiet) {
    for (const std::string& n : b.notes)
      std::cerr << "dosator import-liggghts: note: " << n << "\n";
    std::printf("import-liggghts: %zu particles, box %.6g x %.6g m, density %.6g kg/m^3, bed height %.6g m\n",
                b.bed.state.particles.size(), b.bed.box_x, b.bed.box_y, b.bed.density, b.bed.bed_height);
    std::printf("bed: %s\n", out.c_str());
  }
  return 0;
}

int run_export_liggghts(const std::string& bed, const std::string& out, bool quiet) {
  const dosator::BedFile b = dosator::read_bed_file(bed);
  const std::string title = "LIGGGHTS data file (atom_style granular, SI) written by dosator " +
                            std::string(dosator::version) + " from " +
                            std::filesystem::path(bed).filename().string();
  const dosator::LiggghtsData d = dosator::bed_to_liggghts(b, title);
  dosator::write_liggghts_data(out, d);
  if (!quiet)
    std::printf("export-liggghts: %zu atoms, box %.17g x %.17g x %.17g m, neighbour skin %.17g m\ndata: %s\n",
                d.atoms.size(), d.hi.x, d.hi.y, d.hi.z, b.state.list.skin, out.c_str());
  return 0;
}

int run_step(const std::string& bed, const std::string& model, long steps, double dt, int threads,
             const std::vector<std::string>& sets, const std::string& out, bool force_dt) {
  dosator::StepConfig c = dosator::load_step_config(
      model == "hertz" ? dosator::ContactModelKind::hertz : dosator::ContactModelKind::luding, sets);
  c.steps = steps;
  c.dt = dt;
  c.threads = threads;
  c.force_dt = force_dt;
  const dosator::StepResult r = dosator::step_bed(c, bed, out);
  if (!r.bed_model.empty() && r.bed_model != model)
    std::fprintf(stderr, "dosator step: warning: the bed was settled with the %s model, this run uses %s\n",
                 r.bed_model.c_str(), model.c_str());
  std::printf("step: %zu particles, model %s, dt %.6g s, %ld steps, %d threads, neighbour skin %.6g m\n",
              r.particles, model.c_str(), dt, steps, r.threads, r.skin);
  std::printf("contacts before: %zu particle-particle, %zu particle-wall\n", r.before.particle_particle,
              r.before.particle_wall);
  std::printf("contacts after:  %zu particle-particle, %zu particle-wall\n", r.after.particle_particle,
              r.after.particle_wall);
  if (!out.empty()) std::printf("bed: %s\n", out.c_str());
  std::printf("stepping time: %.6g s\n", r.seconds);
  std::printf("particle-steps/s: %.6g\n", r.particle_steps_per_second);
  return 0;
}

} // namespace

// OpenMP threads that spin at barriers collapse when another process shares the cores: with libgomp's
// default spin (300,000 rounds before sleeping) a 2-thread dose ran 10x slower next to a compiler, and with
// OMP_WAIT_POLICY=active a unit-test dip 10x slower (measured 2026-12-14). Sleeping at once (passive) is safe
// but costs each of the ~8 parallel regions of a step a futex wake-up: on the idle machine 2 threads ran
// 11.9 M particle-steps/s passive against 12.6 M with a short spin of 10,000 rounds (42k bed, three
// interleaved rounds each), and next to two busy processes the short spin was no slower (3.1 against
// 2.8 M). So dosator spins briefly, then sleeps (GOMP_SPINCOUNT=10000), unless the user set either
// variable. libgomp reads them when it is loaded, before main(), hence the re-exec; if that fails we go on.
static void default_to_short_spin(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") != nullptr || std::getenv("GOMP_SPINCOUNT") != nullptr) return;
  if (::setenv("GOMP_SPINCOUNT", "10000", 1) != 0) return;
  ::execv("/proc/self/exe", argv);
}

int main(int argc, char** argv) try {
  default_to_short_spin(argv);
  CLI::App app{"dosator: DEM simulation of the dosator capsule-filling process"};
  app.set_version_flag("--version", std::string("dosator ") + dosator::version);
  app.require_subcommand(1);
  std::vector<std::string> sets;
  bool force_dt = false, quiet = false, resume = false;
  int threads = 0;
  std::string input, out, bed;
  std::vector<std::string> traces;

  CLI::App* contact = app.add_subcommand(
      "contact", "Run a single contact (particle on a wall or on a partner particle) and write its trace");
  contact->add_option("CASE", input, "case file (TOML), see docs/contact-runner.md")->required();
  contact->add_option("--set", sets, "override a key, e.g. --set luding.k1=200 (repeatable)");
  contact->add_option("--out", out, "trace CSV: t,delta_n,f_n,v_z,delta_t,f_t,v_x,omega_y")->required();
  contact->add_flag("--force-dt", force_dt, "run even if dt is above the safe fraction of the collision time");
  contact->add_flag("--quiet", quiet, "print nothing on success");

  CLI::App* bedcmd = app.add_subcommand("bed", "Create a settled powder bed (docs/bed-and-dose.md)");
  bedcmd->add_option("BED", input, "bed configuration (TOML)")->required();
  bedcmd->add_option("--out", out, "bed file (HDF5)")->required();
  bedcmd->add_option("--set", sets, "override a key (repeatable)");
  bedcmd->add_option("--threads", threads, "OpenMP threads (results do not depend on it)");
  bedcmd->add_flag("--force-dt", force_dt, "run even if dt is unsafe");
  bedcmd->add_flag("--quiet", quiet, "no progress or report");

  CLI::App* dose = app.add_subcommand("dose", "Dip the dosator into a bed and record the trace (docs/bed-and-dose.md)");
  dose->add_option("RUN", input, "run configuration (TOML)")->required();
  dose->add_option("--bed", bed, "bed file written by `dosator bed`")->required();
  dose->add_option("--out", out, "trace file (HDF5)")->required();
  dose->add_option("--set", sets, "override a key (repeatable)");
  dose->add_option("--threads", threads, "OpenMP threads (results do not depend on it)");
  dose->add_flag("--resume", resume, "continue from <out>.checkpoint.h5 (bitwise identical to an uninterrupted run)");
  dose->add_flag("--force-dt", force_dt, "run even if dt is unsafe");
  dose->add_flag("--quiet", quiet, "no progress line");

  CLI::App* exportcmd = app.add_subcommand("export", "Convert a trace to CSV");
  exportcmd->add_option("TRACE", input, "trace file (HDF5)")->required();
  bool csv = true;
  exportcmd->add_flag("--csv", csv, "write CSV (the default and only format)");
  exportcmd->add_option("--out", out, "CSV path (default: TRACE with .csv)");

  CLI::App* plot = app.add_subcommand("plot", "Plot rho_rel and pressure over z_rel for one or more traces");
  plot->add_option("TRACE", traces, "trace files (HDF5)")->required();
  plot->add_option("--out", out, "PNG to write")->required();

  std::optional<double> import_density, import_height;
  CLI::App* import_liggghts = app.add_subcommand(
      "import-liggghts",
      "Make a bed file from a LIGGGHTS data file (atom_style granular; docs/bed-and-dose.md)");
  import_liggghts->add_option("DATA", input, "LIGGGHTS data file")->required();
  import_liggghts->add_option("--out", out, "bed file (HDF5)")->required();
  import_liggghts->add_option("--density", import_density,
                              "particle density for every atom [kg/m^3] (default: the file's)");
  import_liggghts->add_option("--bed-height", import_height,
                              "bed height h [m] (default: the highest particle centre)");
  import_liggghts->add_flag("--quiet", quiet, "print nothing on success");

  CLI::App* export_liggghts = app.add_subcommand(
      "export-liggghts", "Write a bed as a LIGGGHTS data file (atom_style granular, with Velocities)");
  export_liggghts->add_option("BED", input, "bed file (HDF5)")->required();
  export_liggghts->add_option("--out", out, "LIGGGHTS data file")->required();
  export_liggghts->add_flag("--quiet", quiet, "print nothing on success");

  std::string step_model;
  long step_steps = 0;
  double step_dt = 1e-7;
  CLI::App* stepcmd = app.add_subcommand(
      "step", "Advance a bed (gravity, floor, periodic x and y), count contacts and time the stepping");
  stepcmd->add_option("BED", input, "bed file (HDF5)")->required();
  stepcmd
      ->add_option("--model", step_model,
                   "contact model; the thesis parameters (Table 2 / Table 3) by default")
      ->required()
      ->check(CLI::IsMember({"luding", "hertz"}));
  stepcmd->add_option("--steps", step_steps, "steps to run")->required()->check(CLI::NonNegativeNumber);
  stepcmd->add_option("--dt", step_dt, "time step [s] (default 1e-7)");
  stepcmd->add_option("--threads", threads, "OpenMP threads (results do not depend on it)");
  stepcmd->add_option("--set", sets, "override a parameter, e.g. --set luding.mu_d=0.24 (repeatable)");
  stepcmd->add_option("--out", out, "write the advanced bed here (HDF5)");
  stepcmd->add_flag("--force-dt", force_dt, "run even if dt is unsafe");

  dosator::validation::ValidateOptions vo;
  vo.validation_dir = DOSATOR_VALIDATION_DIR;
  std::string v_runs, v_manifest, v_dir, v_work, v_report;
  double v_rel = -1, v_abs = -1;
  CLI::App* validate = app.add_subcommand(
      "validate", "Run a validation suite of Table 4 (validation/README.md): compare with references or write the report");
  validate->add_option("--suite", vo.suite, "suite name: validation/runs/<suite>/suite.toml (ci, ci-hertz, full)");
  validate->add_option("--manifest", v_manifest, "a suite manifest file instead of --suite");
  validate->add_option("--runs", v_runs, "Table 4 runs, e.g. 1,8 or 1-4 (default: all)");
  validate->add_option("--model", vo.model, "luding, hertz or all (default all)");
  validate->add_option("--jobs", vo.jobs, "runs at once, each a separate dosator process (default 1)");
  validate->add_option("--threads", vo.threads, "OpenMP threads per job (default: cores / jobs)");
  validate->add_option("--work", v_work, "folder for beds, traces and logs (default out/validation/<suite>)");
  validate->add_option("--report", v_report, "report folder (default validation/report)");
  validate->add_option("--validation-dir", v_dir, "the repository's validation/ folder (default: the source tree's)");
  validate->add_option("--set", vo.sets, "override a key of every dose run, e.g. --set luding.k1=110 (repeatable)");
  validate->add_option("--rel-tol", v_rel, "relative tolerance per sample (default: the manifest's, 0 = bitwise)");
  validate->add_option("--abs-tol", v_abs, "absolute tolerance per sample (default: the manifest's)");
  validate->add_flag("--update-reference", vo.update_reference, "rewrite the references deliberately and print what changed");
  validate->add_flag("--write-report", vo.write_report, "write the Table 4 report also for a suite with references");
  validate->add_flag("--reuse", vo.reuse, "reuse beds and finished traces in the work folder (resume interrupted runs)");
  validate->add_flag("--fresh", vo.fresh, "recreate every bed and trace (overrides the manifest's reuse)");
  validate->add_flag("--dry-run", vo.dry_run, "print the commands and the cost estimate, run nothing");
  validate->add_flag("--verbose", vo.verbose, "list every dataset in comparisons");

#ifdef DOSATOR_HAVE_VERIFY
  std::string report_dir;
  CLI::App* verify = app.add_subcommand("verify", "Run the verification gate (engine vs analytic references) and write its report");
  verify->add_option("--report", report_dir, "directory for README.md, CSV traces and PNG plots")->required();
#endif

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    if (*contact) return run_contact(input, sets, out, force_dt, quiet);
    if (*bedcmd) return run_bed(input, sets, out, threads, force_dt, quiet);
    if (*dose) return run_dose(input, sets, bed, out, resume, threads, force_dt, quiet);
    if (*exportcmd) return run_export(input, out);
    if (*plot) return run_plot(traces, out);
    if (*import_liggghts) return run_import_liggghts(input, out, import_density, import_height, quiet);
    if (*export_liggghts) return run_export_liggghts(input, out, quiet);
    if (*stepcmd) return run_step(input, step_model, step_steps, step_dt, threads, sets, out, force_dt);
    if (*validate) {
      if (vo.suite.empty() && v_manifest.empty()) throw dosator::InputError("validate: give --suite NAME or --manifest FILE");
      if (!v_runs.empty()) vo.runs = dosator::validation::parse_run_list(v_runs);
      if (!v_manifest.empty()) vo.manifest = v_manifest;
      if (!v_dir.empty()) vo.validation_dir = v_dir;
      if (!v_work.empty()) vo.work = v_work;
      if (!v_report.empty()) vo.report = v_report;
      if (v_rel >= 0 || v_abs >= 0) vo.tolerance = dosator::validation::Tolerance{std::max(0.0, v_rel), std::max(0.0, v_abs)};
      return dosator::validation::run_validation(vo);
    }
#ifdef DOSATOR_HAVE_VERIFY
    if (*verify) return dosator::verification::write_verification_report(report_dir);
#endif
  } catch (const dosator::InputError& e) {
    std::cerr << "dosator: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "dosator: failure: " << e.what() << "\n";
    return 1;
  }
  return 1;
} catch (...) {
  std::cerr << "dosator: failure: unexpected exception\n";
  return 1;
}
