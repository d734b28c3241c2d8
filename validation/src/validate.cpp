// `dosator validate` in steps: plan the tasks (the beds the selected runs need, then the runs), print the
// plan (and stop there for a dry run), run them as child processes, compare the traces with the references
// or rewrite them, write the report.
#include "dosator/validation/validate.hpp"

#include "dosator/error.hpp"
#include "dosator/io/config.hpp"
#include "dosator/io/hdf5.hpp"
#include "dosator/io/trace_file.hpp"
#include "dosator/validation/suite.hpp"
#include "dosator/validation/table4.hpp"
#include "ensemble_run.hpp"
#include "report_files.hpp"
#include "tasks.hpp"
#include "text.hpp"
#include "trace_store.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <map>
#include <set>
#include <system_error>
#include <thread>

namespace fs = std::filesystem;

namespace dosator::validation {

namespace {

// What the options and the suite settle before anything runs.
struct Settings {
  bool reuse = false;
  fs::path work, program;
  int threads = 1;
  Tolerance tolerance;
};

Settings settle(const Suite& suite, const ValidateOptions& o) {
  if (o.jobs < 1) throw InputError("--jobs " + std::to_string(o.jobs) + ": must be >= 1");
  if (o.threads < 0) throw InputError("--threads " + std::to_string(o.threads) + ": must be >= 0");
  if (o.update_reference && suite.reference_dir.empty())
    throw InputError(suite.file.string() + ": suite " + suite.name +
                     " has no reference folder (no --update-reference)");
  Settings s;
  s.reuse = o.fresh ? false : (o.reuse || suite.reuse);
  s.work = fs::absolute(o.work.empty() ? fs::path("out/validation") / suite.name : o.work);
  s.program = o.program.empty() ? fs::read_symlink("/proc/self/exe") : o.program;
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  s.threads = o.threads > 0 ? o.threads : std::max(1, static_cast<int>(cores) / o.jobs);
  s.tolerance = o.tolerance ? *o.tolerance : suite.tolerance;
  return s;
}

Task bed_task(const BedEntry& b, const Settings& s) {
  Task t;
  t.is_bed = true;
  t.name = b.name;
  t.output = s.work / "beds" / (b.name + ".h5");
  t.log = s.work / "logs" / (b.name + ".log");
  t.argv = {s.program.string(), "bed",       b.config.string(),        "--out",
            t.output.string(),  "--threads", std::to_string(s.threads)};
  reuse_or_resume_bed(t, configuration_text(b.config, {}), s.reuse);
  return t;
}

// A dose run on the bed of task `bed`; reused when its trace is complete and written from the same
// configuration on a reused bed, resumed when its checkpoint (which the dose checks against the bed's
// content) was written from that configuration.
Task run_task(const RunEntry& e, int bed, const std::vector<Task>& tasks, const ValidateOptions& o,
              const Settings& s) {
  Task t;
  t.name = e.name;
  t.dependency = bed;
  t.output = s.work / "traces" / (e.name + ".h5");
  t.log = s.work / "logs" / (e.name + ".log");
  t.cost = e.estimated_cost();
  t.argv = {s.program.string(),         "dose",  e.config.string(), "--bed",
            tasks[bed].output.string(), "--out", t.output.string(), "--threads",
            std::to_string(s.threads)};
  for (const std::string& set : o.sets) {
    t.argv.emplace_back("--set");
    t.argv.push_back(set);
  }
  reuse_or_resume(t, configuration_text(e.config, o.sets), s.reuse && tasks[bed].state == TaskState::reused);
  if (t.resumed_at_step > 0)
    t.cost = e.estimated_particles * std::max(0.0, e.estimated_steps - static_cast<double>(t.resumed_at_step));
  return t;
}

// The beds the runs need (each once, costed as its most expensive run), then the runs.
std::vector<Task> plan_tasks(const Suite& suite, const std::vector<RunEntry>& runs, const ValidateOptions& o,
                             const Settings& s) {
  std::vector<Task> tasks;
  std::map<std::string, int> bed_index;
  for (const RunEntry& e : runs) {
    if (const auto it = bed_index.find(e.bed); it != bed_index.end()) {
      tasks[it->second].cost = std::max(tasks[it->second].cost, e.estimated_cost());
      continue;
    }
    bed_index[e.bed] = static_cast<int>(tasks.size());
    tasks.push_back(bed_task(suite.bed(e.bed), s));
    tasks.back().cost = e.estimated_cost();
  }
  for (const RunEntry& e : runs)
    tasks.push_back(run_task(e, bed_index[e.bed], tasks, o, s));
  return tasks;
}

// The runs the store answers (trace_store.hpp): reuse on, and a stored trace of the configuration the run
// would have; they need neither a bed nor a task. The rest are returned to be planned.
std::vector<RunEntry> runs_to_compute(const Suite& suite, const std::vector<RunEntry>& runs,
                                      const ValidateOptions& o, const Settings& s,
                                      std::vector<std::string>& stored) {
  std::vector<RunEntry> rest;
  for (const RunEntry& e : runs) {
    if (s.reuse && !stored_trace(suite, e, configuration_text(e.config, o.sets)).empty())
      stored.push_back(e.name);
    else
      rest.push_back(e);
  }
  return rest;
}

// Particle-steps per second per thread that the plan's time estimate assumes unless --rate says otherwise:
// thesis-scale run 8 at 2 threads on the development machine, alone, 4.99e10 particle-steps in 1812 s =
// 27.6 M particle-steps/s (bench/RESULTS.md, "The compaction in SIMD", session 17). Rough: a bed, a loaded
// machine or another CPU differs.
constexpr double planning_rate_per_thread = 1.38e7;

double plan_rate(const ValidateOptions& o) {
  return o.rate > 0.0 ? o.rate : planning_rate_per_thread;
}

void print_plan(const Suite& suite, const std::vector<RunEntry>& runs, const std::vector<Task>& tasks,
                const ValidateOptions& o, const Settings& s, const std::vector<std::string>& stored) {
  // Beds count with their own estimate (suite.hpp BedEntry), each once; a resumed bed counts whole.
  double all_cost = 0, remaining = 0;
  std::set<std::string> beds;
  for (const RunEntry& e : runs) {
    all_cost += e.estimated_cost();
    if (beds.insert(e.bed).second) all_cost += suite.bed(e.bed).estimated_cost();
  }
  int reused = 0, resumed = 0;
  for (const Task& t : tasks) {
    if (t.is_bed) {
      if (t.state != TaskState::reused) remaining += suite.bed(t.name).estimated_cost();
      continue;
    }
    reused += t.state == TaskState::reused;
    resumed += t.resumed_at_step > 0;
    if (t.state != TaskState::reused) remaining += t.cost;
  }
  std::printf("dosator validate: suite %s (%s), %zu run(s), %d job(s) x %d thread(s), work folder %s\n",
              suite.name.c_str(), suite.file.c_str(), runs.size(), o.jobs, s.threads, s.work.c_str());
  const double rate = plan_rate(o) * s.threads * std::min<double>(o.jobs, static_cast<double>(runs.size()));
  std::printf(
      "  estimated %.3g particle-steps to compute of %.3g in all (%d run(s) done, %d resumed)%s, about "
      "%.1f min at %.3g particle-steps/s per thread\n",
      remaining, all_cost, reused, resumed,
      stored.empty() ? "" : strprintf(", %zu in the trace store", stored.size()).c_str(),
      remaining / rate / 60, plan_rate(o));
  for (const std::string& name : stored)
    std::printf("  stored %s\n", (suite.store_dir / (name + ".h5")).c_str());
  for (const Task& t : tasks) {
    if (t.state == TaskState::reused) std::printf("  reusing %s\n", t.output.c_str());
    if (t.resumed_at_step > 0)
      std::printf("  resuming %s at step %ld\n", t.output.c_str(), t.resumed_at_step);
  }
}

// Each command with its own estimate as a shell comment (a bed: its own cost; a run: what is left of it), so
// that the runs can be chosen cheapest first and a line still pastes into a shell.
void print_commands(const Suite& suite, const std::vector<Task>& tasks, const Settings& s, double rate) {
  for (const Task& t : tasks) {
    if (t.state == TaskState::reused) continue;
    const double cost = t.is_bed ? suite.bed(t.name).estimated_cost() : t.cost;
    std::printf("  %s   # %.3g particle-steps, ~%.0f min\n", quote_command(t.argv).c_str(), cost,
                cost / (rate * s.threads) / 60);
  }
}

// The folders; without reuse, no stale checkpoint may resume a run.
void prepare_work_folder(const std::vector<Task>& tasks, const Settings& s) {
  std::fflush(stdout);
  fs::create_directories(s.work / "beds");
  fs::create_directories(s.work / "traces");
  if (s.reuse) return;
  for (const Task& t : tasks) {
    std::error_code ec;
    fs::remove(t.output.string() + ".checkpoint.h5", ec);
  }
}

int count_failed(const std::vector<Task>& tasks) {
  return static_cast<int>(
      std::count_if(tasks.begin(), tasks.end(), [](const Task& t) { return t.state == TaskState::failed; }));
}

void print_beds(const Suite& suite, const std::vector<Task>& tasks, const Settings& s) {
  std::vector<std::string> bed_names;
  for (const Task& t : tasks)
    if (t.is_bed) bed_names.push_back(t.name);
  std::printf("\nbeds:\n%s", bed_table(suite, bed_names, s.work / "beds").c_str());
}

// Copies each finished run's trace (computed now or reused from the work folder) into the suite's store
// when it holds none of this configuration (trace_store.hpp); a run with --set is not the suite's run and
// is not stored.
void store_finished(const Suite& suite, const std::vector<RunEntry>& runs, const std::vector<Task>& tasks) {
  if (suite.store_dir.empty()) return;
  for (const Task& t : tasks) {
    if (t.is_bed || (t.state != TaskState::done && t.state != TaskState::reused)) continue;
    const auto e =
        std::find_if(runs.begin(), runs.end(), [&](const RunEntry& r) { return r.name == t.name; });
    if (e == runs.end()) continue;
    // The run is finished and its trace is in the work folder either way: a store that cannot be written
    // (an installed, read-only validation folder; a full disk) is said, not a failure of the run.
    try {
      if (store_trace(suite, *e, t.output, tasks[t.dependency].output))
        std::printf("stored %s\n", (suite.store_dir / (t.name + ".h5")).c_str());
    } catch (const std::exception& x) {
      std::printf("warning: %s not stored in %s: %s\n", t.name.c_str(), suite.store_dir.c_str(), x.what());
    }
  }
}

// A reference is the trace without the machine-specific path of the bed (kept as the bed's name).
Trace as_reference(Trace t, const std::string& bed_name) {
  t.text_attributes["bed"] = bed_name;
  return t;
}

// Rewrites reference `ref` with `fresh` and prints what changed.
void update_reference(const std::string& name, const fs::path& ref, const Trace& fresh,
                      const fs::path& ref_dir) {
  std::string what;
  if (fs::exists(ref)) {
    const TraceComparison c = compare_traces(read_trace(ref), fresh, Tolerance{});
    if (c.bitwise()) {
      std::printf("  %-14s unchanged (bitwise); final mass %.6f mg\n", name.c_str(), c.new_final_mass * 1e6);
      return;
    }
    std::size_t changed = 0;
    for (const DatasetDiff& d : c.datasets)
      changed += d.passes() ? 0 : 1;
    what = strprintf("changed: final mass %.6f -> %.6f mg (%+.4g %%), %zu of %zu datasets differ",
                     c.reference_final_mass * 1e6, c.new_final_mass * 1e6,
                     deviation_pct(c.new_final_mass, c.reference_final_mass), changed, c.datasets.size());
  } else {
    const std::vector<double>& m = fresh.column("mass");
    what = strprintf("new reference: final mass %.6f mg, %zu samples", m.empty() ? 0.0 : m.back() * 1e6,
                     m.size());
  }
  fs::create_directories(ref_dir);
  write_trace(ref, fresh); // atomic
  std::printf("  %-14s %s\n", name.c_str(), what.c_str());
}

// Compares `fresh` with reference `ref` and prints the result; returns false if it fails.
bool compare_with_reference(const std::string& name, const fs::path& ref, const Trace& fresh,
                            const Tolerance& tolerance, bool verbose) {
  if (!fs::exists(ref)) {
    std::printf("FAIL %s: no reference %s (create it deliberately with --update-reference)\n", name.c_str(),
                ref.c_str());
    return false;
  }
  const TraceComparison c = compare_traces(read_trace(ref), fresh, tolerance);
  std::printf("%s", c.describe(name, verbose).c_str());
  return c.passes();
}

// Compares the finished runs with the references (or rewrites them); returns the number of failures.
int check_references(const Suite& suite, const std::vector<Task>& tasks, const ValidateOptions& o,
                     const Tolerance& tol) {
  std::printf("\n%s with %s (tolerance rel %g, abs %g%s):\n",
              o.update_reference ? "updating references" : "comparing", suite.reference_dir.c_str(), tol.rel,
              tol.abs, tol.rel == 0 && tol.abs == 0 ? ": bitwise" : "");
  int failures = 0;
  for (const Task& t : tasks) {
    if (t.is_bed || (t.state != TaskState::done && t.state != TaskState::reused)) continue;
    const fs::path ref = suite.reference_dir / (t.name + ".h5");
    const Trace fresh = as_reference(read_trace(t.output), tasks[t.dependency].name);
    if (o.update_reference)
      update_reference(t.name, ref, fresh, suite.reference_dir);
    else if (!compare_with_reference(t.name, ref, fresh, tol, o.verbose))
      ++failures;
  }
  return failures;
}

} // namespace

int run_validation(const ValidateOptions& o) {
  const fs::path manifest = !o.manifest.empty() ? o.manifest : suite_manifest(o.validation_dir, o.suite);
  const Suite suite = load_suite(manifest);
  const std::vector<RunEntry> runs = select_runs(suite, o.runs, o.model);
  const Settings s = settle(suite, o);
  if (o.ensemble > 0)
    return run_ensemble(suite, runs, o, EnsembleSettings{s.work, s.program, s.threads, !o.fresh});
  std::vector<std::string> stored;
  std::vector<Task> tasks = plan_tasks(suite, runs_to_compute(suite, runs, o, s, stored), o, s);
  print_plan(suite, runs, tasks, o, s, stored);
  if (o.dry_run) {
    print_commands(suite, tasks, s, plan_rate(o));
    return 0;
  }
  prepare_work_folder(tasks, s);
  const auto start = std::chrono::steady_clock::now();
  const bool completed = run_tasks(tasks, o.jobs);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // The runs that finished are stored whether or not the others did (a campaign stopped with SIGINT keeps
  // what it finished on a machine that keeps nothing).
  store_finished(suite, runs, tasks);
  if (!completed) {
    std::printf(
        "dosator validate: interrupted after %.0f s; rerun the same command (with --reuse) to continue\n",
        wall);
    return 130;
  }
  int failures = count_failed(tasks);
  print_beds(suite, tasks, s);
  if (!suite.reference_dir.empty()) failures += check_references(suite, tasks, o, s.tolerance);
  if ((o.write_report || suite.reference_dir.empty()) && !o.update_reference)
    write_full_report(suite, s.work, o.report.empty() ? o.validation_dir / "report" : o.report, s.program);
  std::printf("\ndosator validate: suite %s: %zu run(s) in %.0f s, %d failure(s)\n", suite.name.c_str(),
              runs.size(), wall, failures);
  return failures == 0 ? 0 : 1;
}

} // namespace dosator::validation
