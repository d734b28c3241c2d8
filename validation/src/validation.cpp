// The validation suites (validation/README.md): manifest, Table 4, trace comparison, report, and the
// runner behind `dosator validate`, which runs beds and doses as child `dosator` processes (OpenMP's thread
// count is per process, so independent runs in parallel are separate processes, each with --threads).
#include "dosator/validation/validation.hpp"

#include "dosator/io/config.hpp"
#include "dosator/io/atomic_file.hpp"
#include "dosator/io/hdf5.hpp"
#include "dosator/io/state_file.hpp"
#include "dosator/error.hpp"
#include "dosator/version.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <atomic>
#include <bit>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <fcntl.h>
#include <fstream>
#include <initializer_list>
#include <iomanip>
#include <set>
#include <spawn.h>
#include <sstream>
#include <string_view>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

extern char** environ; // NOLINT: POSIX

namespace fs = std::filesystem;

namespace dosator::validation {

namespace {

std::string strprintf(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string strprintf(const char* format, ...) {
  char buffer[512];
  va_list args;
  va_start(args, format);
  // va_start above initialises args; the analyzer does not see it through the attribute (false positive).
  std::vsnprintf(buffer, sizeof buffer, format, args); // NOLINT(clang-analyzer-valist.Uninitialized)
  va_end(args);
  return buffer;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(s);
  while (std::getline(in, item, sep))
    out.push_back(trim(item));
  if (!s.empty() && s.back() == sep) out.emplace_back();
  return out;
}

double parse_number(const std::string& text, const std::string& where) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size() || !std::isfinite(v))
    throw InputError(where + ": \"" + text + "\" is not a finite number");
  return v;
}

// Concatenation without temporaries (error messages built inside loops).
std::string cat(std::initializer_list<std::string_view> parts) {
  std::string out;
  for (std::string_view p : parts)
    out += p;
  return out;
}

bool same_bits(double a, double b) {
  return std::bit_cast<std::uint64_t>(a) == std::bit_cast<std::uint64_t>(b);
}

} // namespace

// ---- Table 4 ----------------------------------------------------------------------------------------------

std::vector<Table4Row> read_table4(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot open the Table 4 file");
  std::string line;
  std::vector<std::string> header;
  std::vector<Table4Row> rows;
  int line_no = 0;
  const std::vector<std::string> required = {"run",       "n_cph",         "d_mm",     "cl_mm",
                                             "h_mm",      "experiment_mg", "hertz_mg", "hertz_dev_pct",
                                             "luding_mg", "luding_dev_pct"};
  while (std::getline(in, line)) {
    ++line_no;
    if (trim(line).empty() || trim(line)[0] == '#') continue;
    const std::vector<std::string> cells = split(line, ',');
    const std::string where = file.string() + ":" + std::to_string(line_no);
    if (header.empty()) {
      header = cells;
      for (const std::string& r : required)
        if (std::find(header.begin(), header.end(), r) == header.end())
          throw InputError(cat({where, ": the header lacks the column \"", r, "\""}));
      continue;
    }
    if (cells.size() != header.size())
      throw InputError(where + ": " + std::to_string(cells.size()) + " cells, the header has " +
                       std::to_string(header.size()));
    Table4Row row;
    for (std::size_t k = 0; k < cells.size(); ++k) {
      const std::string& h = header[k];
      const std::string at = cat({where, ": column ", h});
      if (h == "run") {
        const double v = parse_number(cells[k], at);
        if (v != std::floor(v) || v < 1)
          throw InputError(at + ": \"" + cells[k] + "\" is not a run number >= 1");
        row.run = static_cast<int>(v);
        continue;
      }
      double* target = h == "n_cph"            ? &row.n_cph
                       : h == "d_mm"           ? &row.d_mm
                       : h == "cl_mm"          ? &row.cl_mm
                       : h == "h_mm"           ? &row.h_mm
                       : h == "experiment_mg"  ? &row.experiment_mg
                       : h == "hertz_mg"       ? &row.hertz_mg
                       : h == "hertz_dev_pct"  ? &row.hertz_dev_pct
                       : h == "luding_mg"      ? &row.luding_mg
                       : h == "luding_dev_pct" ? &row.luding_dev_pct
                                               : nullptr;
      if (target) *target = parse_number(cells[k], at);
    }
    if (!(row.experiment_mg > 0)) throw InputError(where + ": experiment_mg must be > 0");
    rows.push_back(row);
  }
  if (rows.empty()) throw InputError(file.string() + ": no Table 4 rows");
  return rows;
}

double deviation_pct(double mass, double experiment) {
  return 100.0 * (mass - experiment) / experiment;
}

double mean_abs(const std::vector<double>& x) {
  if (x.empty()) return 0;
  double s = 0;
  for (double v : x)
    s += std::fabs(v);
  return s / static_cast<double>(x.size());
}

// ---- suite manifest ---------------------------------------------------------------------------------------

const BedEntry& Suite::bed(const std::string& bed_name) const {
  for (const BedEntry& b : beds)
    if (b.name == bed_name) return b;
  throw InputError(file.string() + ": no bed named \"" + bed_name + "\"");
}

fs::path suite_manifest(const fs::path& validation_dir, const std::string& name) {
  if (name.empty() || name.find('/') != std::string::npos || name == "." || name == "..")
    throw InputError("--suite " + name + ": a suite name is a folder name under validation/runs/");
  return validation_dir / "runs" / name / "suite.toml";
}

namespace {

class TableReader {
public:
  TableReader(const toml::table& t, std::string where) : t_(t), where_(std::move(where)) {}
  std::string string(const std::string& key, bool required, const std::string& fallback = {}) {
    used_.insert(key);
    const toml::node* n = t_.get(key);
    if (!n) {
      if (required) throw InputError(where_ + ": missing key \"" + key + "\"");
      return fallback;
    }
    const auto v = n->value<std::string>();
    if (!v) throw InputError(where_ + ": " + key + " must be a string");
    return *v;
  }
  double number(const std::string& key, bool required, double fallback = 0) {
    used_.insert(key);
    const toml::node* n = t_.get(key);
    if (!n) {
      if (required) throw InputError(where_ + ": missing key \"" + key + "\"");
      return fallback;
    }
    const auto v = n->value<double>();
    if (!v || !std::isfinite(*v)) throw InputError(where_ + ": " + key + " must be a finite number");
    return *v;
  }
  bool boolean(const std::string& key, bool fallback) {
    used_.insert(key);
    const toml::node* n = t_.get(key);
    if (!n) return fallback;
    const auto v = n->value<bool>();
    if (!v) throw InputError(where_ + ": " + key + " must be true or false");
    return *v;
  }
  void skip(const std::string& key) { used_.insert(key); }
  void finish() const {
    for (const auto& [k, v] : t_)
      if (!used_.count(std::string(k.str())))
        throw InputError(where_ + ": unknown key \"" + std::string(k.str()) + "\"");
  }

private:
  const toml::table& t_;
  std::string where_;
  std::set<std::string> used_;
};

const toml::array* array_of_tables(const toml::table& root, const std::string& key,
                                   const std::string& where) {
  const toml::node* n = root.get(key);
  if (!n) return nullptr;
  const toml::array* a = n->as_array();
  if (!a || !a->is_array_of_tables())
    throw InputError(where + ": " + key + " must be an array of tables [[" + key + "]]");
  return a;
}

} // namespace

Suite load_suite(const fs::path& manifest) {
  if (!fs::exists(manifest)) throw InputError(manifest.string() + ": no such suite manifest");
  Suite s;
  s.file = fs::absolute(manifest).lexically_normal();
  const fs::path dir = s.file.parent_path();
  toml::table root;
  try {
    root = toml::parse_file(s.file.string());
  } catch (const toml::parse_error& e) {
    std::ostringstream m;
    m << s.file.string() << ":" << e.source().begin.line << ":" << e.source().begin.column << ": "
      << e.description();
    throw InputError(m.str());
  }
  const std::string where = s.file.string();
  TableReader r(root, where);
  s.name = r.string("suite", true);
  s.description = r.string("description", false);
  s.table4 = (dir / r.string("table4", true)).lexically_normal();
  const std::string ref = r.string("reference", false);
  if (!ref.empty()) s.reference_dir = (dir / ref).lexically_normal();
  s.reuse = r.boolean("reuse", false);
  if (const toml::node* t = root.get("tolerance")) {
    r.skip("tolerance");
    if (!t->as_table()) throw InputError(where + ": tolerance must be a table");
    TableReader tr(*t->as_table(), where + ": [tolerance]");
    s.tolerance.rel = tr.number("rel", false, 0);
    s.tolerance.abs = tr.number("abs", false, 0);
    tr.finish();
    if (s.tolerance.rel < 0 || s.tolerance.abs < 0)
      throw InputError(where + ": [tolerance] rel and abs must be >= 0");
  }
  std::set<std::string> names;
  r.skip("bed");
  if (const toml::array* beds = array_of_tables(root, "bed", where)) {
    for (std::size_t k = 0; k < beds->size(); ++k) {
      TableReader br(*beds->get(k)->as_table(), where + ": [[bed]] #" + std::to_string(k + 1));
      BedEntry b;
      b.name = br.string("name", true);
      b.config = (dir / br.string("config", true)).lexically_normal();
      br.finish();
      if (!names.insert(b.name).second)
        throw InputError(where + ": the name \"" + b.name + "\" is used twice");
      if (!fs::exists(b.config))
        throw InputError(where + ": bed " + b.name + ": no such file " + b.config.string());
      s.beds.push_back(b);
    }
  }
  r.skip("run");
  if (const toml::array* runs = array_of_tables(root, "run", where)) {
    for (std::size_t k = 0; k < runs->size(); ++k) {
      const std::string at = where + ": [[run]] #" + std::to_string(k + 1);
      TableReader rr(*runs->get(k)->as_table(), at);
      RunEntry e;
      e.name = rr.string("name", true);
      const double row = rr.number("table4_run", true);
      if (row != std::floor(row) || row < 1) throw InputError(at + ": table4_run must be a run number >= 1");
      e.table4_run = static_cast<int>(row);
      e.model = rr.string("model", true);
      if (e.model != "luding" && e.model != "hertz")
        throw InputError(at + ": model must be \"luding\" or \"hertz\"");
      e.bed = rr.string("bed", true);
      e.config = (dir / rr.string("config", true)).lexically_normal();
      e.estimated_particles = rr.number("estimated_particles", false, 0);
      e.estimated_steps = rr.number("estimated_steps", false, 0);
      rr.finish();
      if (!names.insert(e.name).second)
        throw InputError(where + ": the name \"" + e.name + "\" is used twice");
      if (!fs::exists(e.config))
        throw InputError(at + " (" + e.name + "): no such file " + e.config.string());
      (void)s.bed(e.bed);
      s.runs.push_back(e);
    }
  }
  r.finish();
  if (s.runs.empty()) throw InputError(where + ": the suite lists no [[run]]");
  return s;
}

std::vector<int> parse_run_list(const std::string& text) {
  std::vector<int> out;
  for (const std::string& item : split(text, ',')) {
    const std::string where = "--runs " + text;
    const auto dash = item.find('-');
    auto one = [&](const std::string& s) {
      const double v = parse_number(s, where);
      if (v != std::floor(v) || v < 1 || v > 1e6)
        throw InputError(cat({where, ": \"", s, "\" is not a run number"}));
      return static_cast<int>(v);
    };
    if (dash == std::string::npos) {
      out.push_back(one(item));
    } else {
      const int a = one(item.substr(0, dash)), b = one(item.substr(dash + 1));
      if (b < a) throw InputError(cat({where, ": the range ", item, " is empty"}));
      for (int v = a; v <= b; ++v)
        out.push_back(v);
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

std::vector<RunEntry> select_runs(const Suite& suite, const std::vector<int>& runs,
                                  const std::string& model) {
  if (!model.empty() && model != "all" && model != "luding" && model != "hertz")
    throw InputError("--model " + model + ": must be luding, hertz or all");
  for (int r : runs)
    if (std::none_of(suite.runs.begin(), suite.runs.end(),
                     [&](const RunEntry& e) { return e.table4_run == r; }))
      throw InputError("--runs: suite " + suite.name + " has no Table 4 run " + std::to_string(r));
  std::vector<RunEntry> out;
  for (const RunEntry& e : suite.runs) {
    if (!runs.empty() && !std::binary_search(runs.begin(), runs.end(), e.table4_run)) continue;
    if (!model.empty() && model != "all" && e.model != model) continue;
    out.push_back(e);
  }
  if (out.empty())
    throw InputError("suite " + suite.name + ": no run matches the selection (--runs, --model)");
  return out;
}

// ---- trace comparison -------------------------------------------------------------------------------------

bool TraceComparison::passes() const {
  return std::all_of(datasets.begin(), datasets.end(), [](const DatasetDiff& d) { return d.passes(); });
}

bool TraceComparison::bitwise() const {
  return std::all_of(datasets.begin(), datasets.end(),
                     [](const DatasetDiff& d) { return d.passes() && d.bitwise; });
}

TraceComparison compare_traces(const Trace& reference, const Trace& fresh, const Tolerance& tol) {
  TraceComparison c;
  auto find = [](const Trace& t, const std::string& name) -> const std::vector<double>* {
    for (std::size_t k = 0; k < t.names.size(); ++k)
      if (t.names[k] == name) return &t.columns[k];
    return nullptr;
  };
  const std::vector<double>* time = find(reference, "t");
  auto diff_one = [&](const std::string& name) {
    DatasetDiff d;
    d.name = name;
    const std::vector<double>* a = find(reference, name);
    const std::vector<double>* b = find(fresh, name);
    d.in_reference = a != nullptr;
    d.in_new = b != nullptr;
    d.reference_samples = a ? a->size() : 0;
    d.new_samples = b ? b->size() : 0;
    d.bitwise = a && b && a->size() == b->size();
    if (a && b) {
      const std::size_t n = std::min(a->size(), b->size());
      for (std::size_t i = 0; i < n; ++i) {
        const double x = (*a)[i], y = (*b)[i];
        if (same_bits(x, y)) continue;
        d.bitwise = false;
        const bool both_nan = std::isnan(x) && std::isnan(y);
        const double ad = both_nan ? 0.0 : std::fabs(x - y);
        const double scale = std::max(std::fabs(x), std::fabs(y));
        const double rd = scale > 0 ? ad / scale : 0.0;
        if (!std::isnan(ad)) {
          d.max_abs = std::max(d.max_abs, ad);
          d.max_rel = std::max(d.max_rel, rd);
        } else {
          d.max_abs = d.max_rel = std::numeric_limits<double>::infinity();
        }
        const bool ok = both_nan || ad <= tol.abs + tol.rel * scale;
        if (!ok) {
          ++d.differing;
          if (!d.first) {
            d.first = i;
            d.first_reference = x;
            d.first_new = y;
            d.first_time = time && i < time->size() ? (*time)[i] : 0.0;
          }
        }
      }
      if (a->size() != b->size() && !d.first) {
        d.first = n;
        d.first_time = time && n < time->size() ? (*time)[n] : (time && !time->empty() ? time->back() : 0.0);
      }
    }
    c.datasets.push_back(d);
  };
  for (const std::string& n : reference.names)
    diff_one(n);
  for (const std::string& n : fresh.names)
    if (!find(reference, n)) diff_one(n);
  if (const auto* m = find(reference, "mass"); m && !m->empty()) c.reference_final_mass = m->back();
  if (const auto* m = find(fresh, "mass"); m && !m->empty()) c.new_final_mass = m->back();
  return c;
}

std::string TraceComparison::describe(const std::string& label, bool verbose) const {
  std::ostringstream o;
  std::size_t failing = 0, samples = 0;
  for (const DatasetDiff& d : datasets) {
    failing += d.passes() ? 0 : 1;
    samples = std::max(samples, d.reference_samples);
  }
  const double change = reference_final_mass != 0 ? deviation_pct(new_final_mass, reference_final_mass) : 0.0;
  if (passes()) {
    o << "PASS " << label << ": " << datasets.size() << " datasets x " << samples << " samples "
      << (bitwise() ? "bitwise identical to" : "within the tolerance of") << " the reference; final mass "
      << strprintf("%.6f mg", new_final_mass * 1e6);
    if (!bitwise()) o << strprintf(" (reference %.6f mg)", reference_final_mass * 1e6);
    o << "\n";
    if (!verbose) return o.str();
  } else {
    o << "FAIL " << label << ": " << failing << " of " << datasets.size()
      << " datasets differ from the reference\n";
  }
  o << strprintf("  final mass: %.6f mg (reference) -> %.6f mg (new), %+.4g %%\n", reference_final_mass * 1e6,
                 new_final_mass * 1e6, change);
  o << strprintf("  %-20s %11s %9s %-24s %-15s %-15s %10s %10s\n", "dataset", "samples", "differ", "first at",
                 "reference", "new", "max |abs|", "max rel");
  for (const DatasetDiff& d : datasets) {
    if (d.passes() && !verbose) continue;
    std::string samples_text = std::to_string(d.reference_samples) + "/" + std::to_string(d.new_samples);
    if (!d.in_reference) samples_text = "new only";
    if (!d.in_new) samples_text = "missing";
    std::string first = "-", ref = "-", fresh_value = "-";
    if (d.first) {
      first = strprintf("#%zu t = %.4f ms", *d.first, d.first_time * 1e3);
      if (*d.first < std::min(d.reference_samples, d.new_samples)) {
        ref = strprintf("%.9g", d.first_reference);
        fresh_value = strprintf("%.9g", d.first_new);
      } else {
        ref = fresh_value = "(length)";
      }
    }
    o << strprintf("  %-20s %11s %9zu %-24s %-15s %-15s %10.3g %10.3g\n", d.name.c_str(),
                   samples_text.c_str(), d.differing, first.c_str(), ref.c_str(), fresh_value.c_str(),
                   d.max_abs, d.max_rel);
  }
  return o.str();
}

// ---- full-suite report ------------------------------------------------------------------------------------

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

// ---- the runner -------------------------------------------------------------------------------------------

namespace {

std::atomic<bool> validate_stop{false};
extern "C" void validate_on_signal(int /*sig*/) {
  validate_stop.store(true);
}

enum class TaskState { pending, running, done, failed, reused };

struct Task {
  bool is_bed = false;
  std::string name;
  std::vector<std::string> argv;
  fs::path log, output;
  int dependency = -1; // index of the bed task a run needs
  double cost = 0;
  TaskState state = TaskState::pending;
  pid_t pid = -1;
  std::chrono::steady_clock::time_point start;
  double seconds = 0;
  int exit_code = 0;
};

std::string quote_command(const std::vector<std::string>& argv) {
  std::string s;
  for (const std::string& a : argv) {
    if (!s.empty()) s += ' ';
    if (a.find_first_of(" '\"\\$") == std::string::npos)
      s += a;
    else
      s += "'" + a + "'";
  }
  return s;
}

pid_t spawn(const std::vector<std::string>& argv, const fs::path& log) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  posix_spawn_file_actions_addclose(&actions, STDIN_FILENO);
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const std::string& a : argv)
    args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, argv[0].c_str(), &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start " + argv[0] + ": " + std::strerror(rc));
  return pid;
}

std::string log_tail(const fs::path& log, std::size_t lines) {
  std::ifstream in(log);
  std::vector<std::string> all;
  std::string line;
  while (std::getline(in, line))
    all.push_back(line);
  std::string out;
  for (std::size_t k = all.size() > lines ? all.size() - lines : 0; k < all.size(); ++k)
    out += "    | " + all[k] + "\n";
  return out;
}

// Runs the tasks, at most `jobs` at once: beds first, then the ready runs, the most expensive first.
// Returns false if interrupted.
bool run_tasks(std::vector<Task>& tasks, int jobs) {
  const std::size_t total = tasks.size();
  std::size_t finished = 0;
  for (const Task& t : tasks)
    if (t.state == TaskState::reused) ++finished;
  int running = 0;
  bool signalled = false;
  while (true) {
    if (validate_stop.load() && !signalled) {
      signalled = true;
      std::fprintf(stderr,
                   "dosator validate: interrupted; stopping the running jobs (they write checkpoints)\n");
      for (Task& t : tasks)
        if (t.state == TaskState::running) ::kill(t.pid, SIGTERM);
    }
    // Dependencies that failed fail their runs.
    for (Task& t : tasks)
      if (t.state == TaskState::pending && t.dependency >= 0 &&
          tasks[t.dependency].state == TaskState::failed) {
        t.state = TaskState::failed;
        t.exit_code = -1;
        ++finished;
      }
    while (!signalled && running < jobs) {
      int best = -1;
      for (std::size_t k = 0; k < tasks.size(); ++k) {
        const Task& t = tasks[k];
        if (t.state != TaskState::pending) continue;
        if (t.dependency >= 0 && tasks[t.dependency].state != TaskState::done &&
            tasks[t.dependency].state != TaskState::reused)
          continue;
        if (best < 0) {
          best = static_cast<int>(k);
          continue;
        }
        const Task& b = tasks[best];
        if ((t.is_bed && !b.is_bed) || (t.is_bed == b.is_bed && t.cost > b.cost)) best = static_cast<int>(k);
      }
      if (best < 0) break;
      Task& t = tasks[best];
      fs::create_directories(t.log.parent_path());
      t.pid = spawn(t.argv, t.log);
      t.start = std::chrono::steady_clock::now();
      t.state = TaskState::running;
      ++running;
      std::printf("        start %s (log %s)\n", t.name.c_str(), t.log.c_str());
      std::fflush(stdout);
    }
    if (running == 0) break;
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, WNOHANG);
    if (pid == 0 || (pid < 0 && errno == EINTR)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
      continue;
    }
    if (pid < 0) throw std::runtime_error(std::string("waitpid: ") + std::strerror(errno));
    for (Task& t : tasks) {
      if (t.state != TaskState::running || t.pid != pid) continue;
      --running;
      ++finished;
      t.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t.start).count();
      t.exit_code =
          WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
      t.state = t.exit_code == 0 ? TaskState::done : TaskState::failed;
      if (t.exit_code == 0) {
        std::printf("[%zu/%zu] done  %s (%.0f s)\n", finished, total, t.name.c_str(), t.seconds);
      } else {
        std::printf("[%zu/%zu] FAILED %s (exit %d after %.0f s): %s\n%s", finished, total, t.name.c_str(),
                    t.exit_code, t.seconds, quote_command(t.argv).c_str(), log_tail(t.log, 15).c_str());
      }
      std::fflush(stdout);
    }
  }
  return !signalled;
}

// A reference is the trace without the machine-specific path of the bed (kept as the bed's name).
Trace as_reference(Trace t, const std::string& bed_name) {
  t.text_attributes["bed"] = bed_name;
  return t;
}

// True if `output` (a bed or trace file) exists and was written from this configuration (same keys and
// values, comments and number layout aside: same_configuration).
bool written_from(const fs::path& output, const std::string& config) {
  if (!fs::exists(output)) return false;
  try {
    const h5::File f = h5::File::open(output);
    return f.has_attribute("config") && same_configuration(f.string_attribute("config"), config);
  } catch (const std::exception&) {
    return false;
  }
}

bool complete_trace(const fs::path& trace) {
  return fs::exists(trace) && !fs::exists(fs::path(trace.string() + ".checkpoint.h5"));
}

struct BedInfo {
  bool have = false;
  std::size_t particles = 0;
  double bulk_density = 0, solid_fraction = 0, height = 0, settling_velocity = 0, box_x = 0, box_y = 0;
};

BedInfo bed_info(const fs::path& bed) {
  BedInfo b;
  if (!fs::exists(bed)) return b;
  std::map<std::string, double> numbers;
  const Simulation::State s = read_state(bed, nullptr, &numbers);
  b.have = true;
  b.particles = s.particles.size();
  b.bulk_density = numbers["bulk_density"];
  b.solid_fraction = numbers["solid_fraction"];
  b.height = numbers["bed_height"];
  b.settling_velocity = numbers["settling_velocity"];
  b.box_x = numbers["box_x"];
  b.box_y = numbers["box_y"];
  return b;
}

std::string bed_table(const Suite& suite, const std::vector<std::string>& names, const fs::path& bed_dir) {
  std::ostringstream o;
  o << "| bed | box [mm] | h [mm] | v_set [m/s] | particles | bulk density [kg/m^3] | solid fraction |\n"
       "|---|---:|---:|---:|---:|---:|---:|\n";
  for (const std::string& n : names) {
    (void)suite.bed(n);
    const BedInfo b = bed_info(bed_dir / (n + ".h5"));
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

int write_full_report(const Suite& suite, const ValidateOptions& o, const fs::path& work,
                      const fs::path& report_dir, const fs::path& program) {
  const std::vector<Table4Row> table4 = read_table4(suite.table4);
  fs::create_directories(report_dir);
  std::vector<ReportRow> rows;
  std::vector<std::string> beds_used;
  std::map<std::string, std::vector<fs::path>> by_model;
  std::vector<std::pair<std::string, std::vector<fs::path>>> per_run_plots;
  std::ostringstream traces_md;
  for (const Table4Row& t : table4) {
    ReportRow row;
    row.table4 = t;
    std::vector<fs::path> plots;
    for (const RunEntry& e : suite.runs) {
      if (e.table4_run != t.run) continue;
      const fs::path trace = work / "traces" / (e.name + ".h5");
      if (!complete_trace(trace)) continue;
      const Trace tr = read_trace(trace);
      const std::vector<double>& m = tr.column("mass");
      if (m.empty()) continue;
      (e.model == "hertz" ? row.hertz_mg : row.luding_mg) = m.back() * 1e6;
      plots.push_back(trace);
      by_model[e.model].push_back(trace);
      if (std::find(beds_used.begin(), beds_used.end(), e.bed) == beds_used.end()) beds_used.push_back(e.bed);
      auto number = [&](const char* key) {
        const auto it = tr.number_attributes.find(key);
        return it == tr.number_attributes.end() ? std::nan("") : it->second;
      };
      auto text = [&](const char* key) {
        const auto it = tr.text_attributes.find(key);
        return it == tr.text_attributes.end() ? std::string("-") : it->second;
      };
      const double wall = number("wall_seconds");
      traces_md << strprintf(
          "| %s | %g x %g | %.0f | %.0f | %g | %.4f | %s | %s | %s | %s |\n", e.name.c_str(),
          number("box_x") * 1e3, number("box_y") * 1e3, number("particles"), number("steps"), number("dt"),
          m.back() * 1e6, std::isnan(wall) ? "-" : strprintf("%.1f", wall / 60).c_str(),
          std::isnan(number("threads")) ? "-" : strprintf("%.0f", number("threads")).c_str(),
          text("machine").c_str(), text("program_version").c_str());
    }
    if (!plots.empty()) per_run_plots.emplace_back(strprintf("run%02d", t.run), plots);
    rows.push_back(row);
  }
  // Plots through `dosator plot` (the same script as for any trace).
  auto plot = [&](const std::vector<fs::path>& traces, const fs::path& png) {
    std::vector<std::string> argv = {program.string(), "plot"};
    for (const fs::path& t : traces)
      argv.push_back(t.string());
    argv.emplace_back("--out");
    argv.push_back(png.string());
    const fs::path log = work / "logs" / (png.stem().string() + ".plot.log");
    fs::create_directories(log.parent_path());
    const pid_t pid = spawn(argv, log);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    const bool ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    if (!ok) std::printf("plot failed (%s):\n%s", quote_command(argv).c_str(), log_tail(log, 10).c_str());
    return ok;
  };
  std::ostringstream plots_md;
  for (const auto& [model, traces] : by_model) {
    const fs::path png = report_dir / ("all_" + model + ".png");
    if (plot(traces, png)) plots_md << "![all " << model << " traces](" << png.filename().string() << ")\n\n";
  }
  for (const auto& [stem, traces] : per_run_plots) {
    const fs::path png = report_dir / (stem + ".png");
    if (plot(traces, png)) plots_md << "- [" << stem << "](" << png.filename().string() << ")\n";
  }
  const std::string table = report_table(rows);
  write_file_atomically(report_dir / "README.md", [&](std::ostream& out) {
    out << "# Validation report: suite " << suite.name << "\n\n"
        << "Written by `dosator validate --suite " << suite.name << "` (dosator " << version
        << ") from the traces in `" << work.string()
        << "`. Thesis Table 4 (`validation/table4-validation.csv`); gap z_e = 0.6 mm in all runs; "
        << "this engine's mass is the chamber mass at the end of the withdrawal (last trace sample); "
           "deviation = "
        << "100 (m - m_exp) / m_exp. Runs not yet simulated show `-`; the mean |dev| is over the rows with a "
           "value.\n\n"
        << "Scale: " << suite.description << ".\n\n"
        << table << "\n## Beds\n\n"
        << bed_table(suite, beds_used, work / "beds")
        << "\nThesis (3.2.3): Luding 819.1 kg/m^3 at v_set = 0.8 m/s, "
        << "Hertz 807.6 kg/m^3 at v_set = 0.6 m/s.\n\n## Traces\n\nCost per run: wall time over all "
           "resumed segments (- where the trace does not record it), OpenMP threads, machine, program.\n\n"
           "| run | box [mm] | particles | steps | dt [s] | final mass [mg] | wall [min] | threads | machine "
           "| "
           "version |\n"
        << "|---|---:|---:|---:|---:|---:|---:|---:|---|---|\n"
        << traces_md.str() << "\n## Plots\n\nrho_rel and piston pressure over z_rel "
        << "(dipping solid, withdrawal dashed) and the chamber mass over time.\n\n"
        << plots_md.str() << "\n";
  });
  std::printf("\n%s\nreport: %s\n", table.c_str(), (report_dir / "README.md").c_str());
  (void)o;
  return 0;
}

} // namespace

int run_validation(const ValidateOptions& o) {
  const fs::path manifest = !o.manifest.empty() ? o.manifest : suite_manifest(o.validation_dir, o.suite);
  const Suite suite = load_suite(manifest);
  const std::vector<RunEntry> runs = select_runs(suite, o.runs, o.model);
  if (o.jobs < 1) throw InputError("--jobs " + std::to_string(o.jobs) + ": must be >= 1");
  if (o.threads < 0) throw InputError("--threads " + std::to_string(o.threads) + ": must be >= 0");
  if (o.update_reference && suite.reference_dir.empty())
    throw InputError(suite.file.string() + ": suite " + suite.name +
                     " has no reference folder (no --update-reference)");
  const bool reuse = o.fresh ? false : (o.reuse || suite.reuse);
  const fs::path work = fs::absolute(o.work.empty() ? fs::path("out/validation") / suite.name : o.work);
  const fs::path program = o.program.empty() ? fs::read_symlink("/proc/self/exe") : o.program;
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const int threads = o.threads > 0 ? o.threads : std::max(1, static_cast<int>(cores) / o.jobs);
  const Tolerance tol = o.tolerance ? *o.tolerance : suite.tolerance;

  // Tasks: the beds the selected runs need, then the runs.
  std::vector<Task> tasks;
  std::map<std::string, int> bed_task;
  double total_cost = 0;
  for (const RunEntry& e : runs) {
    total_cost += e.estimated_cost();
    if (bed_task.count(e.bed)) {
      tasks[bed_task[e.bed]].cost = std::max(tasks[bed_task[e.bed]].cost, e.estimated_cost());
      continue;
    }
    const BedEntry& b = suite.bed(e.bed);
    Task t;
    t.is_bed = true;
    t.name = b.name;
    t.output = work / "beds" / (b.name + ".h5");
    t.log = work / "logs" / (b.name + ".log");
    t.argv = {program.string(),  "bed",       b.config.string(),      "--out",
              t.output.string(), "--threads", std::to_string(threads)};
    t.cost = e.estimated_cost();
    if (reuse && written_from(t.output, configuration_text(b.config, {}))) t.state = TaskState::reused;
    bed_task[e.bed] = static_cast<int>(tasks.size());
    tasks.push_back(t);
  }
  for (const RunEntry& e : runs) {
    Task t;
    t.name = e.name;
    t.dependency = bed_task[e.bed];
    t.output = work / "traces" / (e.name + ".h5");
    t.log = work / "logs" / (e.name + ".log");
    t.cost = e.estimated_cost();
    t.argv = {program.string(),
              "dose",
              e.config.string(),
              "--bed",
              tasks[t.dependency].output.string(),
              "--out",
              t.output.string(),
              "--threads",
              std::to_string(threads)};
    for (const std::string& s : o.sets) {
      t.argv.emplace_back("--set");
      t.argv.push_back(s);
    }
    const bool bed_reused = tasks[t.dependency].state == TaskState::reused;
    const fs::path checkpoint = t.output.string() + ".checkpoint.h5";
    const bool same_config =
        reuse && bed_reused && written_from(t.output, configuration_text(e.config, o.sets));
    if (same_config && complete_trace(t.output))
      t.state = TaskState::reused;
    else if (same_config && fs::exists(checkpoint))
      t.argv.emplace_back("--resume");
    tasks.push_back(t);
  }

  std::printf("dosator validate: suite %s (%s), %zu run(s), %d job(s) x %d thread(s), work folder %s\n",
              suite.name.c_str(), suite.file.c_str(), runs.size(), o.jobs, threads, work.c_str());
  // Rough: ~4.5 M particle-steps/s per thread (measured: 2.6-6.4 single-threaded on a loaded 2-core machine).
  const double rate = 4.5e6 * threads * std::min<double>(o.jobs, static_cast<double>(runs.size()));
  std::printf("  estimated %.3g particle-steps (about %.1f min at 4.5 M particle-steps/s per thread)\n",
              total_cost, total_cost / rate / 60);
  for (const Task& t : tasks)
    if (t.state == TaskState::reused) std::printf("  reusing %s\n", t.output.c_str());
  if (o.dry_run) {
    for (const Task& t : tasks)
      if (t.state != TaskState::reused) std::printf("  %s\n", quote_command(t.argv).c_str());
    return 0;
  }
  std::fflush(stdout);
  fs::create_directories(work / "beds");
  fs::create_directories(work / "traces");
  if (!reuse)
    for (const Task& t : tasks) {
      std::error_code ec;
      fs::remove(t.output.string() + ".checkpoint.h5", ec);
    }

  validate_stop.store(false);
  auto old_int = std::signal(SIGINT, validate_on_signal);
  auto old_term = std::signal(SIGTERM, validate_on_signal);
  const auto start = std::chrono::steady_clock::now();
  const bool completed = run_tasks(tasks, o.jobs);
  std::signal(SIGINT, old_int);
  std::signal(SIGTERM, old_term);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!completed) {
    std::printf(
        "dosator validate: interrupted after %.0f s; rerun the same command (with --reuse) to continue\n",
        wall);
    return 130;
  }

  int failures = 0;
  for (const Task& t : tasks)
    if (t.state == TaskState::failed) ++failures;

  // Beds: what the calibration gives.
  std::vector<std::string> bed_names;
  for (const Task& t : tasks)
    if (t.is_bed) bed_names.push_back(t.name);
  std::printf("\nbeds:\n%s", bed_table(suite, bed_names, work / "beds").c_str());

  // Compare with (or write) the references.
  if (!suite.reference_dir.empty()) {
    std::printf("\n%s with %s (tolerance rel %g, abs %g%s):\n",
                o.update_reference ? "updating references" : "comparing", suite.reference_dir.c_str(),
                tol.rel, tol.abs, tol.rel == 0 && tol.abs == 0 ? ": bitwise" : "");
    for (const Task& t : tasks) {
      if (t.is_bed || (t.state != TaskState::done && t.state != TaskState::reused)) continue;
      const fs::path ref = suite.reference_dir / (t.name + ".h5");
      const Trace fresh = as_reference(read_trace(t.output), tasks[t.dependency].name);
      if (o.update_reference) {
        std::string what;
        if (fs::exists(ref)) {
          const TraceComparison c = compare_traces(read_trace(ref), fresh, Tolerance{});
          if (c.bitwise()) {
            std::printf("  %-14s unchanged (bitwise); final mass %.6f mg\n", t.name.c_str(),
                        c.new_final_mass * 1e6);
            continue;
          }
          std::size_t changed = 0;
          for (const DatasetDiff& d : c.datasets)
            changed += d.passes() ? 0 : 1;
          what =
              strprintf("changed: final mass %.6f -> %.6f mg (%+.4g %%), %zu of %zu datasets differ",
                        c.reference_final_mass * 1e6, c.new_final_mass * 1e6,
                        deviation_pct(c.new_final_mass, c.reference_final_mass), changed, c.datasets.size());
        } else {
          const std::vector<double>& m = fresh.column("mass");
          what = strprintf("new reference: final mass %.6f mg, %zu samples", m.empty() ? 0.0 : m.back() * 1e6,
                           m.size());
        }
        fs::create_directories(suite.reference_dir);
        write_trace(ref, fresh); // atomic
        std::printf("  %-14s %s\n", t.name.c_str(), what.c_str());
        continue;
      }
      if (!fs::exists(ref)) {
        std::printf("FAIL %s: no reference %s (create it deliberately with --update-reference)\n",
                    t.name.c_str(), ref.c_str());
        ++failures;
        continue;
      }
      const TraceComparison c = compare_traces(read_trace(ref), fresh, tol);
      std::printf("%s", c.describe(t.name, o.verbose).c_str());
      if (!c.passes()) ++failures;
    }
  }

  bool report = o.write_report || suite.reference_dir.empty();
  if (report && !o.update_reference) {
    const fs::path report_dir = o.report.empty() ? o.validation_dir / "report" : o.report;
    write_full_report(suite, o, work, report_dir, program);
  }

  std::printf("\ndosator validate: suite %s: %zu run(s) in %.0f s, %d failure(s)\n", suite.name.c_str(),
              runs.size(), wall, failures);
  return failures == 0 ? 0 : 1;
}

} // namespace dosator::validation
