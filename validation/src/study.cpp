// `dosator study` in steps (study.hpp): plan the beds (one per distinct bed override set) and one dosing run
// per point, run them as child processes (reused and resumed like `dosator validate`), summarise the traces,
// write summary.csv, the README and (through the plot callback) the figures.
#include "dosator/validation/study.hpp"

#include "dosator/error.hpp"
#include "dosator/io/atomic_file.hpp"
#include "dosator/io/config.hpp"
#include "dosator/io/trace_file.hpp"
#include "study_store.hpp"
#include "tasks.hpp"
#include "text.hpp"

#include <algorithm>
#include <cstdio>
#include <iostream>

namespace fs = std::filesystem;

namespace dosator::validation {

PointSummary summarise_trace(const fs::path& trace, double x) {
  const Trace t = read_trace(trace);
  const std::vector<double>& mass = t.column("mass");
  const std::vector<double>& pressure = t.column("pressure");
  const std::vector<double>& rho = t.column("rho_rel");
  if (mass.empty() || pressure.size() != mass.size() || rho.size() != mass.size())
    throw InputError(trace.string() + ": a study needs the columns mass, pressure and rho_rel");
  return {x, mass.back() * 1e6, *std::max_element(pressure.begin(), pressure.end()) / 1e3, rho.back()};
}

namespace {

using Settings = JobSettings;

Settings settle(const SweepStudy& s, const StudyOptions& o) {
  return settle_jobs(o.work, fs::path("out/study") / s.name, o.report, o.program, o.jobs, o.threads, o.fresh);
}

// The bed of point `k`: one per distinct set of bed overrides (points that do not change the bed share the
// base bed), numbered in the order of the points (bed00, bed01, ...) whether or not the store answers the
// points before it, so that a work folder's beds keep their names from one plan to the next.
std::string bed_name(const SweepStudy& s, std::size_t k) {
  std::vector<std::vector<std::string>> seen;
  for (std::size_t i = 0; i <= k; ++i)
    if (std::find(seen.begin(), seen.end(), s.points[i].bed_sets) == seen.end())
      seen.push_back(s.points[i].bed_sets);
  const auto it = std::find(seen.begin(), seen.end(), s.points[k].bed_sets);
  return strprintf("bed%02td", it - seen.begin());
}

// The bed task of point `k`, planned once per bed.
int bed_task(const SweepStudy& s, std::size_t k, const Settings& x, std::vector<Task>& tasks) {
  const std::string name = bed_name(s, k);
  const auto it = std::find_if(tasks.begin(), tasks.end(), [&](const Task& t) { return t.name == name; });
  if (it != tasks.end()) return static_cast<int>(it - tasks.begin());
  const SweepPoint& p = s.points[k];
  Task t;
  t.is_bed = true;
  t.name = name;
  t.output = x.work / "beds" / (name + ".h5");
  t.log = x.work / "logs" / (name + ".log");
  t.argv = {x.program.string(), "bed",       s.bed_config.string(),    "--out",
            t.output.string(),  "--threads", std::to_string(x.threads)};
  for (const std::string& set : p.bed_sets)
    t.argv.insert(t.argv.end(), {"--set", set});
  reuse_or_resume_bed(t, point_bed_config(s, p), x.reuse);
  tasks.push_back(t);
  return static_cast<int>(tasks.size()) - 1;
}

// The dose of point `p` on the bed of task `bed`.
Task dose_task(const SweepStudy& s, const SweepPoint& p, int bed, const std::vector<Task>& tasks,
               const Settings& x) {
  const Task& b = tasks[static_cast<std::size_t>(bed)];
  Task t;
  t.name = point_name(p);
  t.dependency = bed;
  t.output = x.work / "traces" / (t.name + ".h5");
  t.log = x.work / "logs" / (t.name + ".log");
  t.argv = {x.program.string(), "dose",      s.run_config.string(),    "--bed", b.output.string(), "--out",
            t.output.string(),  "--threads", std::to_string(x.threads)};
  for (const std::string& set : p.run_sets)
    t.argv.insert(t.argv.end(), {"--set", set});
  reuse_or_resume(t, point_run_config(s, p), x.reuse && b.state == TaskState::reused);
  return t;
}

// What is to be done: the beds that the points to compute need, then their doses. A point whose stored trace
// stands for it (reuse on) is not computed and needs no bed.
struct StudyPlan {
  std::vector<Task> tasks;
  std::vector<int> dose_of;     // per point: the index of its dose task, -1 where the store answers it
  std::vector<fs::path> stored; // per point: the stored trace that answers it (empty: none, or --fresh)
  std::size_t beds = 0;
};

StudyPlan plan(const SweepStudy& s, const Settings& x) {
  StudyPlan pl;
  std::vector<int> bed_of;
  for (std::size_t k = 0; k < s.points.size(); ++k) {
    pl.stored.push_back(x.reuse ? stored_point(s, s.points[k]) : fs::path{});
    bed_of.push_back(pl.stored.back().empty() ? bed_task(s, k, x, pl.tasks) : -1);
  }
  pl.beds = pl.tasks.size();
  for (std::size_t k = 0; k < s.points.size(); ++k) {
    pl.dose_of.push_back(bed_of[k] < 0 ? -1 : static_cast<int>(pl.tasks.size()));
    if (bed_of[k] >= 0) pl.tasks.push_back(dose_task(s, s.points[k], bed_of[k], pl.tasks, x));
  }
  return pl;
}

// The trace that stands for point `k` in the report: its dose's (computed now or reused), else the work
// folder's if it stands for the point as a stored one would, else the store's.
fs::path point_trace(const SweepStudy& s, const StudyPlan& pl, std::size_t k, const Settings& x) {
  if (pl.dose_of[k] >= 0) return pl.tasks[static_cast<std::size_t>(pl.dose_of[k])].output;
  const fs::path in_work = x.work / "traces" / (point_name(s.points[k]) + ".h5");
  return stands_for(in_work, point_entry(s, s.points[k])) ? in_work : pl.stored[k];
}

// Copies each finished point's trace into the study's store when it holds none of this configuration; a
// store that cannot be written (a read-only checkout, a full disk) is said, not a failure of the point,
// whose trace stays in the work folder.
void store_finished(const SweepStudy& s, const StudyPlan& pl) {
  if (s.store_dir.empty()) return;
  for (std::size_t k = 0; k < s.points.size(); ++k) {
    if (pl.dose_of[k] < 0) continue;
    const Task& t = pl.tasks[static_cast<std::size_t>(pl.dose_of[k])];
    if (t.state != TaskState::done && t.state != TaskState::reused) continue;
    try {
      if (store_point(s, s.points[k], t.output, pl.tasks[static_cast<std::size_t>(t.dependency)].output))
        std::printf("stored %s\n", point_entry(s, s.points[k]).trace.c_str());
    } catch (const std::exception& e) {
      std::printf("warning: %s not stored in %s: %s\n", t.name.c_str(), s.store_dir.c_str(), e.what());
    }
  }
}

void write_summary(const SweepStudy& s, const std::vector<PointSummary>& rows, const fs::path& file) {
  write_file_atomically(file, [&](std::ostream& out) {
    out << "x,final_mass_mg,peak_pressure_kPa,rho_rel_end";
    for (const SweepKey& k : s.keys)
      out << ',' << k.key;
    out << "\n";
    for (std::size_t p = 0; p < rows.size(); ++p) {
      out << shortest_number(rows[p].x) << ','
          << strprintf("%.6f,%.4f,%.6f", rows[p].final_mass_mg, rows[p].peak_pressure_kPa,
                       rows[p].rho_rel_end);
      for (double v : s.points[p].values)
        out << ',' << shortest_number(v);
      out << "\n";
    }
  });
}

// "rises" / "falls" / "is not monotonic" over ascending x.
const char* trend(const std::vector<double>& y) {
  bool up = true, down = true;
  for (std::size_t i = 1; i < y.size(); ++i) {
    up = up && y[i] > y[i - 1];
    down = down && y[i] < y[i - 1];
  }
  return up ? "rises" : down ? "falls" : "is not monotonic";
}

// What the numbers say, computed: the trend of the final mass and of the peak pressure over x, and their
// ranges (first and last point).
std::string trend_statement(const std::vector<PointSummary>& rows) {
  std::vector<double> mass, pressure;
  for (const PointSummary& r : rows) {
    mass.push_back(r.final_mass_mg);
    pressure.push_back(r.peak_pressure_kPa);
  }
  if (rows.size() < 2) return "one point: no trend.";
  return strprintf(
      "over x from %s to %s the final mass %s (%.4f -> %.4f mg, %+.1f %%); the peak piston pressure %s "
      "(%.3g -> %.3g kPa, ratio first / last %.3g).",
      shortest_number(rows.front().x).c_str(), shortest_number(rows.back().x).c_str(), trend(mass),
      mass.front(), mass.back(), 100 * (mass.back() - mass.front()) / mass.front(), trend(pressure),
      pressure.front(), pressure.back(), pressure.front() / pressure.back());
}

// A configuration file as the README names it: from the root of the repository that holds the report (the
// nearest folder above it with a .git entry), so that a committed report names the repository's files and
// not the machine's; a file outside that repository (or with none) keeps its full path.
std::string repository_name(const fs::path& p, const fs::path& report_dir) {
  std::error_code ec;
  const fs::path file = fs::weakly_canonical(p, ec);
  for (fs::path d = fs::weakly_canonical(report_dir, ec); !ec && !d.empty(); d = d.parent_path()) {
    if (fs::exists(d / ".git", ec)) {
      const fs::path rel = file.lexically_relative(d);
      return !rel.empty() && *rel.begin() != ".." ? rel.generic_string() : p.string();
    }
    if (d == d.parent_path()) break;
  }
  return p.string();
}

void write_readme(const SweepStudy& s, const std::vector<PointSummary>& rows, const fs::path& file) {
  write_file_atomically(file, [&](std::ostream& out) {
    out << "# Process study " << s.name << "\n\n" << s.description << "\n\n";
    if (!s.thesis.empty()) out << "**Thesis:** " << s.thesis << "\n\n";
    const fs::path here = file.parent_path();
    out << "Base run `" << repository_name(s.run_config, here) << "` on `"
        << repository_name(s.bed_config, here) << "`; swept:";
    for (const SweepKey& k : s.keys)
      out << " `" << k.key << "`" << (k.to_bed ? (k.to_run ? " (bed and run)" : " (bed)") : "");
    out << ". Written by `dosator study` (validation/studies/README.md)";
    if (!s.store_dir.empty())
      out << " from the work folder's traces, else its trace store `" << repository_name(s.store_dir, here)
          << "`";
    out << ".\n\n"
           "![rho_rel and pressure over z_rel and the absolute position; chamber mass over "
           "time](study.png)\n\n"
           "| x | final mass [mg] | peak piston pressure [kPa] | rho_rel at the end "
           "|\n|---:|---:|---:|---:|\n";
    for (const PointSummary& r : rows)
      out << "| " << shortest_number(r.x) << " | "
          << strprintf("%.4f | %.2f | %.4f", r.final_mass_mg, r.peak_pressure_kPa, r.rho_rel_end) << " |\n";
    out << "\n**This engine:** " << trend_statement(rows)
        << " The study's README in validation/studies/ says whether the thesis' finding is reproduced.\n";
  });
}

void report(const SweepStudy& s, const StudyPlan& pl, const Settings& x, const StudyOptions& o) {
  std::vector<PointSummary> rows;
  std::vector<fs::path> traces;
  for (std::size_t k = 0; k < s.points.size(); ++k) {
    traces.push_back(point_trace(s, pl, k, x));
    rows.push_back(summarise_trace(traces.back(), s.points[k].x));
  }
  fs::create_directories(x.report);
  write_summary(s, rows, x.report / "summary.csv");
  write_readme(s, rows, x.report / "README.md");
  if (o.plot) {
    try {
      o.plot(x.report / "summary.csv", traces, x.report);
    } catch (const std::exception& e) {
      std::cerr << "dosator study: the figures were not drawn: " << e.what() << "\n";
    }
  }
}

// The plan: the points, how many are computed, reused from the work folder and answered by the store, and
// (for a dry run) the commands.
void print_plan(const SweepStudy& s, const StudyPlan& pl, const Settings& x, bool dry_run) {
  std::size_t reused = 0, stored = 0;
  for (std::size_t k = 0; k < s.points.size(); ++k) {
    stored += pl.dose_of[k] < 0;
    reused +=
        pl.dose_of[k] >= 0 && pl.tasks[static_cast<std::size_t>(pl.dose_of[k])].state == TaskState::reused;
  }
  std::printf("dosator study: %s (%s): %zu point(s) of", s.name.c_str(), s.file.c_str(), s.points.size());
  for (const SweepKey& k : s.keys)
    std::printf(" %s", k.key.c_str());
  std::printf(" (%zu to compute, %zu reused, %zu in the trace store), %zu bed(s); work %s\n",
              s.points.size() - reused - stored, reused, stored, pl.beds, x.work.c_str());
  for (const fs::path& p : pl.stored)
    if (!p.empty()) std::printf("  stored %s\n", p.c_str());
  for (const Task& t : pl.tasks) {
    if (t.state == TaskState::reused)
      std::printf("  reusing %s\n", t.output.c_str());
    else if (dry_run)
      std::printf("  %s\n", quote_command(t.argv).c_str());
  }
}

} // namespace

int run_sweep_study(const StudyOptions& o) {
  const SweepStudy s = load_sweep_study(o.study);
  const Settings x = settle(s, o);
  StudyPlan pl = plan(s, x);
  print_plan(s, pl, x, o.dry_run);
  if (o.dry_run) return 0;
  for (const Task& t : pl.tasks) {
    fs::create_directories(t.output.parent_path());
    fs::create_directories(t.log.parent_path());
  }
  std::fflush(stdout);
  const bool completed = run_tasks(pl.tasks, o.jobs);
  // The points that finished are stored whether or not the others did: a campaign stopped with SIGINT at
  // the end of a session on a machine that keeps nothing loses only what was still computing.
  store_finished(s, pl);
  if (!completed) {
    std::printf(
        "dosator study: interrupted; rerun the same command to continue (finished points are reused)\n");
    return 130;
  }
  if (std::any_of(pl.tasks.begin(), pl.tasks.end(),
                  [](const Task& t) { return t.state == TaskState::failed; })) {
    std::printf("dosator study: some points failed (see the logs in %s); no report\n",
                (x.work / "logs").c_str());
    return 1;
  }
  report(s, pl, x, o);
  std::printf("dosator study: report in %s\n", (x.report / "README.md").c_str());
  return 0;
}

} // namespace dosator::validation
