// The Table 4 report: the table with this engine's masses, the bed and trace tables, the plots, README.md.
#include "dosator/validation/report.hpp"

#include "dosator/io/atomic_file.hpp"
#include "dosator/io/config.hpp"
#include "dosator/io/trace_file.hpp"
#include "dosator/process/bed_file.hpp"
#include "dosator/validation/suite.hpp"
#include "dosator/version.hpp"
#include "report_files.hpp"
#include "tasks.hpp"
#include "text.hpp"
#include "trace_store.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <utility>

namespace fs = std::filesystem;

namespace dosator::validation {

std::string report_table(const std::vector<ReportRow>& rows) {
  std::ostringstream o;
  o << "| run | n [cph] | d [mm] | cl [mm] | h [mm] | experiment [mg] | thesis Hertz [mg] | dev [%] "
       "| this engine Hertz [mg] | dev [%] | thesis Luding [mg] | dev [%] | this engine Luding [mg] | dev "
       "[%] |\n";
  o << "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  std::vector<double> th, eh, tl, el;
  auto mass = [](const std::optional<double>& m) { return m ? strprintf("%.2f", *m) : std::string("-"); };
  for (const ReportRow& r : rows) {
    const Table4Row& t = r.table4;
    th.push_back(t.hertz_dev_pct);
    tl.push_back(t.luding_dev_pct);
    std::string dh = "-", dl = "-";
    if (r.hertz_mg) {
      eh.push_back(deviation_pct(*r.hertz_mg, t.experiment_mg));
      dh = strprintf("%+.2f", eh.back());
    }
    if (r.luding_mg) {
      el.push_back(deviation_pct(*r.luding_mg, t.experiment_mg));
      dl = strprintf("%+.2f", el.back());
    }
    o << strprintf("| %d | %g | %g | %g | %g | %.1f | %.1f | %+.2f | ", t.run, t.n_cph, t.d_mm, t.cl_mm,
                   t.h_mm, t.experiment_mg, t.hertz_mg, t.hertz_dev_pct)
      << mass(r.hertz_mg) << " | " << dh << strprintf(" | %.1f | %+.2f | ", t.luding_mg, t.luding_dev_pct)
      << mass(r.luding_mg) << " | " << dl << " |\n";
  }
  auto mean = [](const std::vector<double>& v) {
    return v.empty() ? std::string("-") : strprintf("%.2f", mean_abs(v));
  };
  o << "| **mean \\|dev\\|** | | | | | | | " << mean(th) << " | | " << mean(eh) << " | | " << mean(tl)
    << " | | " << mean(el) << " |\n";
  return o.str();
}

std::string scatter_section(const Suite& suite, const std::vector<ReportRow>& rows) {
  if (suite.scatter.empty()) return {};
  auto join = [](const std::vector<std::string>& items, const char* sep) {
    std::string out;
    for (const std::string& x : items)
      out += (out.empty() ? "" : sep) + x;
    return out;
  };
  std::ostringstream o;
  o << "## Against the bed-to-bed scatter\n\nThe same run on beds that differ only in their random insertion "
       "(the seed) doses different masses, so a deviation from the experiment says something about the "
       "model only beyond that scatter. Measured (sample standard deviation of the final mass over the beds, "
       "relative to their mean):\n\n"
       "| model | measured | beds | final masses [mg] | mean [mg] | sd [%] | applied to runs |\n"
       "|---|---|---:|---|---:|---:|---|\n";
  for (const ScatterEntry& e : suite.scatter) {
    std::vector<std::string> masses, runs;
    for (double m : e.finals_mg)
      masses.push_back(strprintf("%.3f", m));
    for (int r : e.runs)
      runs.push_back(std::to_string(r));
    o << "| " << e.model << " | " << e.what << " | " << e.finals_mg.size() << " | " << join(masses, ", ")
      << strprintf(" | %.3f | %.2f | ", e.mean_mg(), 100 * e.relative_sd()) << join(runs, ", ") << " |\n";
  }
  o << "\nEach computed run against the scatter that applies to it: outside it when |dev| > 2 sd (the model, "
       "its parameters or the experiment differ by more than a bed does), within it otherwise.\n\n"
       "| run | model | dev [%] | sd [%] | \\|dev\\| / sd | reading |\n|---:|---|---:|---:|---:|---|\n";
  for (const ReportRow& r : rows)
    for (const auto& [model, mass] : {std::pair{"hertz", r.hertz_mg}, std::pair{"luding", r.luding_mg}}) {
      if (!mass) continue;
      const double dev = deviation_pct(*mass, r.table4.experiment_mg);
      const ScatterEntry* e = suite.scatter_for(model, r.table4.run);
      if (e == nullptr) {
        o << strprintf("| %d | %s | %+.2f | - | - | no scatter measured for this run |\n", r.table4.run,
                       model, dev);
        continue;
      }
      const double sd = 100 * e->relative_sd(), ratio = std::abs(dev) / sd;
      o << strprintf("| %d | %s | %+.2f | %.2f | %.1f | %s |\n", r.table4.run, model, dev, sd, ratio,
                     ratio > 2 ? "outside the scatter" : "within the scatter");
    }
  return o.str();
}

namespace {

// What the report gathers from the finished traces, row by row of Table 4.
struct ReportContents {
  std::vector<ReportRow> rows;
  std::vector<std::string> beds_used;
  std::map<std::string, std::vector<fs::path>> by_model;
  std::vector<std::pair<std::string, std::vector<fs::path>>> per_run_plots;
  std::ostringstream traces_md;
};

// The row of the trace table: box, size, cost and provenance of one run.
std::string trace_row(const RunEntry& e, const Trace& tr, double final_mass) {
  auto number = [&](const char* key) {
    const auto it = tr.number_attributes.find(key);
    return it == tr.number_attributes.end() ? std::nan("") : it->second;
  };
  auto text = [&](const char* key) {
    const auto it = tr.text_attributes.find(key);
    return it == tr.text_attributes.end() ? std::string("-") : it->second;
  };
  const double wall = number("wall_seconds");
  return strprintf("| %s | %g x %g | %.0f | %.0f | %g | %.4f | %s | %s | %s | %s |\n", e.name.c_str(),
                   number("box_x") * 1e3, number("box_y") * 1e3, number("particles"), number("steps"),
                   number("dt"), final_mass * 1e6,
                   std::isnan(wall) ? "-" : strprintf("%.1f", wall / 60).c_str(),
                   std::isnan(number("threads")) ? "-" : strprintf("%.0f", number("threads")).c_str(),
                   text("machine").c_str(), text("program_version").c_str());
}

// Adds the suite's finished runs of Table 4 row `t` to the contents.
void add_row(const Suite& suite, const Table4Row& t, const fs::path& work, ReportContents& c) {
  ReportRow row;
  row.table4 = t;
  std::vector<fs::path> plots;
  for (const RunEntry& e : suite.runs) {
    if (e.table4_run != t.run) continue;
    const fs::path trace = finished_trace(suite, e, work);
    if (trace.empty()) continue;
    const Trace tr = read_trace(trace);
    const std::vector<double>& m = tr.column("mass");
    if (m.empty()) continue;
    (e.model == "hertz" ? row.hertz_mg : row.luding_mg) = m.back() * 1e6;
    plots.push_back(trace);
    c.by_model[e.model].push_back(trace);
    if (std::find(c.beds_used.begin(), c.beds_used.end(), e.bed) == c.beds_used.end())
      c.beds_used.push_back(e.bed);
    c.traces_md << trace_row(e, tr, m.back());
  }
  if (!plots.empty()) c.per_run_plots.emplace_back(strprintf("run%02d", t.run), plots);
  c.rows.push_back(row);
}

// A plot through `dosator plot` (the same script as for any trace); prints the log's end if it fails.
bool plot(const fs::path& program, const fs::path& work, const std::vector<fs::path>& traces,
          const fs::path& png) {
  std::vector<std::string> argv = {program.string(), "plot"};
  for (const fs::path& t : traces)
    argv.push_back(t.string());
  argv.emplace_back("--out");
  argv.push_back(png.string());
  const fs::path log = work / "logs" / (png.stem().string() + ".plot.log");
  fs::create_directories(log.parent_path());
  const bool ok = wait_succeeded(spawn(argv, log));
  if (!ok) std::printf("plot failed (%s):\n%s", quote_command(argv).c_str(), log_tail(log, 10).c_str());
  return ok;
}

// The plots of all traces of each model and of each Table 4 row, as Markdown.
std::string plots_markdown(const ReportContents& c, const fs::path& program, const fs::path& work,
                           const fs::path& report_dir) {
  std::ostringstream plots_md;
  for (const auto& [model, traces] : c.by_model) {
    const fs::path png = report_dir / ("all_" + model + ".png");
    if (plot(program, work, traces, png))
      plots_md << "![all " << model << " traces](" << png.filename().string() << ")\n\n";
  }
  for (const auto& [stem, traces] : c.per_run_plots) {
    const fs::path png = report_dir / (stem + ".png");
    if (plot(program, work, traces, png))
      plots_md << "- [" << stem << "](" << png.filename().string() << ")\n";
  }
  return plots_md.str();
}

void write_readme(const fs::path& file, const Suite& suite, const fs::path& work, const std::string& table,
                  const ReportContents& c, const std::string& plots_md) {
  write_file_atomically(file, [&](std::ostream& out) {
    out << "# Validation report: suite " << suite.name << "\n\n"
        << "Written by `dosator validate --suite " << suite.name << "` (dosator " << version
        << ") from the traces in `" << work.string() << "`"
        << (suite.store_dir.empty()
                ? std::string()
                : " and its trace store `" + store_name(suite.store_dir, file.parent_path()) + "`")
        << ". Thesis Table 4 (`validation/table4-validation.csv`); gap z_e = 0.6 mm in all runs; "
        << "this engine's mass is the chamber mass at the end of the withdrawal (last trace sample); "
           "deviation = "
        << "100 (m - m_exp) / m_exp. Runs not yet simulated show `-`; the mean |dev| is over the rows with a "
           "value.\n\n"
        << "Scale: " << suite.description << ".\n\n"
        << table << "\n"
        << scatter_section(suite, c.rows) << "\n## Beds\n\n"
        << bed_table(suite, c.beds_used, work / "beds")
        << "\nThesis (3.2.3): Luding 819.1 kg/m^3 at v_set = 0.8 m/s, "
        << "Hertz 807.6 kg/m^3 at v_set = 0.6 m/s.\n\n## Traces\n\nCost per run: wall time over all "
           "resumed segments (- where the trace does not record it), OpenMP threads, machine, program.\n\n"
           "| run | box [mm] | particles | steps | dt [s] | final mass [mg] | wall [min] | threads | machine "
           "| "
           "version |\n"
        << "|---|---:|---:|---:|---:|---:|---:|---:|---|---|\n"
        << c.traces_md.str() << "\n## Plots\n\nrho_rel and piston pressure over z_rel "
        << "(dipping solid, withdrawal dashed) and the chamber mass over time.\n\n"
        << plots_md << "\n";
  });
}

} // namespace

std::string bed_table(const Suite& suite, const std::vector<std::string>& names, const fs::path& bed_dir) {
  std::ostringstream o;
  o << "| bed | box [mm] | h [mm] | v_set [m/s] | particles | bulk density [kg/m^3] | solid fraction |\n"
       "|---|---:|---:|---:|---:|---:|---:|\n";
  for (const std::string& n : names) {
    const BedInfo b = bed_info(suite, suite.bed(n), bed_dir / (n + ".h5"));
    if (!b.have) {
      o << "| " << n << " | - | - | - | - | - | - |\n";
      continue;
    }
    o << strprintf("| %s | %g x %g | %g | %g | %zu | %.1f | %.4f |\n", n.c_str(), b.box_x * 1e3,
                   b.box_y * 1e3, b.height * 1e3, b.settling_velocity, b.particles, b.bulk_density,
                   b.solid_fraction);
  }
  return o.str();
}

void write_full_report(const Suite& suite, const fs::path& work, const fs::path& report_dir,
                       const fs::path& program) {
  const std::vector<Table4Row> table4 = read_table4(suite.table4);
  fs::create_directories(report_dir);
  ReportContents c;
  for (const Table4Row& t : table4)
    add_row(suite, t, work, c);
  const std::string plots_md = plots_markdown(c, program, work, report_dir);
  const std::string table = report_table(c.rows);
  write_readme(report_dir / "README.md", suite, work, table, c, plots_md);
  std::printf("\n%s\nreport: %s\n", table.c_str(), (report_dir / "README.md").c_str());
}

} // namespace dosator::validation
