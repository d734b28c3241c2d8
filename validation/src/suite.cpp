// The suite manifest (validation/runs/<suite>/suite.toml) and the selection of runs.
#include "dosator/validation/suite.hpp"

#include "dosator/contact/laws.hpp"
#include "dosator/error.hpp"
#include "text.hpp"
#include "toml_reading.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

namespace fs = std::filesystem;

namespace dosator::validation {

const BedEntry& Suite::bed(const std::string& bed_name) const {
  for (const BedEntry& b : beds)
    if (b.name == bed_name) return b;
  throw InputError(file.string() + ": no bed named \"" + bed_name + "\"");
}

const ScatterEntry* Suite::scatter_for(const std::string& model, int run) const {
  for (const ScatterEntry& e : scatter)
    if (e.model == model && std::find(e.runs.begin(), e.runs.end(), run) != e.runs.end()) return &e;
  return nullptr;
}

double ScatterEntry::mean_mg() const {
  double sum = 0;
  for (double m : finals_mg)
    sum += m;
  return sum / static_cast<double>(finals_mg.size());
}

double ScatterEntry::relative_sd() const {
  const double mean = mean_mg();
  double sq = 0;
  for (double m : finals_mg)
    sq += (m - mean) * (m - mean);
  return std::sqrt(sq / static_cast<double>(finals_mg.size() - 1)) / mean;
}

fs::path suite_manifest(const fs::path& validation_dir, const std::string& name) {
  if (name.empty() || name.find('/') != std::string::npos || name == "." || name == "..")
    throw InputError("--suite " + name + ": a suite name is a folder name under validation/runs/");
  return validation_dir / "runs" / name / "suite.toml";
}

namespace {

Tolerance read_tolerance(const toml::node& t, const std::string& where) {
  if (!t.as_table()) throw InputError(where + ": tolerance must be a table");
  TableReader tr(*t.as_table(), where + ": [tolerance]");
  Tolerance tolerance;
  tolerance.rel = tr.number("rel", false, 0);
  tolerance.abs = tr.number("abs", false, 0);
  tr.finish();
  if (tolerance.rel < 0 || tolerance.abs < 0)
    throw InputError(where + ": [tolerance] rel and abs must be >= 0");
  return tolerance;
}

// The [[bed]] entries; `names` collects the names of beds and runs (each used once).
void read_beds(const toml::table& root, const fs::path& dir, const std::string& where,
               std::set<std::string>& names, Suite& s) {
  const toml::array* beds = array_of_tables(root, "bed", where);
  if (!beds) return;
  for (std::size_t k = 0; k < beds->size(); ++k) {
    TableReader br(*beds->get(k)->as_table(), where + ": [[bed]] #" + std::to_string(k + 1));
    BedEntry b;
    b.name = br.string("name", true);
    b.config = (dir / br.string("config", true)).lexically_normal();
    b.estimated_particles = br.number("estimated_particles", false, 0);
    b.estimated_steps = br.number("estimated_steps", false, 0);
    br.finish();
    if (!names.insert(b.name).second) throw InputError(where + ": the name \"" + b.name + "\" is used twice");
    if (!fs::exists(b.config))
      throw InputError(where + ": bed " + b.name + ": no such file " + b.config.string());
    s.beds.push_back(b);
  }
}

RunEntry read_run(const toml::table& t, const fs::path& dir, const std::string& at) {
  TableReader rr(t, at);
  RunEntry e;
  e.name = rr.string("name", true);
  const double row = rr.number("table4_run", true);
  if (row != std::floor(row) || row < 1) throw InputError(at + ": table4_run must be a run number >= 1");
  e.table4_run = static_cast<int>(row);
  e.model = rr.string("model", true);
  if (!ContactLaws::find(e.model))
    throw InputError(at + ": model must be one of " + ContactLaws::quoted_names());
  e.bed = rr.string("bed", true);
  e.config = (dir / rr.string("config", true)).lexically_normal();
  e.estimated_particles = rr.number("estimated_particles", false, 0);
  e.estimated_steps = rr.number("estimated_steps", false, 0);
  rr.finish();
  return e;
}

void read_runs(const toml::table& root, const fs::path& dir, const std::string& where,
               std::set<std::string>& names, Suite& s) {
  const toml::array* runs = array_of_tables(root, "run", where);
  if (!runs) return;
  for (std::size_t k = 0; k < runs->size(); ++k) {
    const std::string at = where + ": [[run]] #" + std::to_string(k + 1);
    RunEntry e = read_run(*runs->get(k)->as_table(), dir, at);
    if (!names.insert(e.name).second) throw InputError(where + ": the name \"" + e.name + "\" is used twice");
    if (!fs::exists(e.config)) throw InputError(at + " (" + e.name + "): no such file " + e.config.string());
    (void)s.bed(e.bed);
    s.runs.push_back(e);
  }
}

// The [[scatter]] entries: a model, the runs, two or more positive masses not all equal, a description; a
// run of a model has one yardstick at most.
void read_scatter(const toml::table& root, const std::string& where, Suite& s) {
  const toml::array* entries = array_of_tables(root, "scatter", where);
  if (!entries) return;
  for (std::size_t k = 0; k < entries->size(); ++k) {
    const std::string at = where + ": [[scatter]] #" + std::to_string(k + 1);
    TableReader r(*entries->get(k)->as_table(), at);
    ScatterEntry e;
    e.model = r.string("model", true);
    if (!ContactLaws::find(e.model))
      throw InputError(at + ": model must be one of " + ContactLaws::quoted_names());
    for (double run : r.numbers("runs", true)) {
      if (run != std::floor(run) || run < 1) throw InputError(at + ": runs must be Table 4 run numbers >= 1");
      e.runs.push_back(static_cast<int>(run));
    }
    e.finals_mg = r.numbers("finals_mg", true);
    if (e.finals_mg.size() < 2) throw InputError(at + ": finals_mg needs two beds or more");
    if (std::any_of(e.finals_mg.begin(), e.finals_mg.end(), [](double m) { return !(m > 0); }))
      throw InputError(at + ": finals_mg must be masses > 0");
    // Equal masses have no spread: every deviation would read as infinitely many sd (the report divides).
    if (std::all_of(e.finals_mg.begin(), e.finals_mg.end(), [&](double m) { return m == e.finals_mg[0]; }))
      throw InputError(at + ": finals_mg are all equal: no spread to read deviations against");
    e.what = r.string("what", true);
    r.finish();
    for (int run : e.runs)
      if (s.scatter_for(e.model, run) != nullptr)
        throw InputError(at + ": run " + std::to_string(run) + " (" + e.model + ") has a scatter already");
    s.scatter.push_back(e);
  }
}

} // namespace

Suite load_suite(const fs::path& manifest) {
  if (!fs::exists(manifest)) throw InputError(manifest.string() + ": no such suite manifest");
  Suite s;
  s.file = fs::absolute(manifest).lexically_normal();
  const fs::path dir = s.file.parent_path();
  const toml::table root = parse_manifest(s.file);
  const std::string where = s.file.string();
  TableReader r(root, where);
  s.name = r.string("suite", true);
  s.description = r.string("description", false);
  s.table4 = (dir / r.string("table4", true)).lexically_normal();
  const std::string ref = r.string("reference", false);
  if (!ref.empty()) s.reference_dir = (dir / ref).lexically_normal();
  const std::string store = r.string("store", false);
  if (!store.empty()) s.store_dir = (dir / store).lexically_normal();
  // A gate recomputes every run and compares it with its reference; a stored trace would stand in for the
  // computation the gate exists to check.
  if (!ref.empty() && !store.empty())
    throw InputError(where +
                     ": \"reference\" and \"store\" exclude each other (a gated suite computes every run)");
  s.reuse = r.boolean("reuse", false);
  r.skip("tolerance");
  if (const toml::node* t = root.get("tolerance")) s.tolerance = read_tolerance(*t, where);
  std::set<std::string> names;
  r.skip("bed");
  read_beds(root, dir, where, names, s);
  r.skip("run");
  read_runs(root, dir, where, names, s);
  r.skip("scatter");
  read_scatter(root, where, s);
  r.finish();
  if (s.runs.empty()) throw InputError(where + ": the suite lists no [[run]]");
  return s;
}

std::vector<int> parse_run_list(const std::string& text) {
  std::vector<int> out;
  const std::string where = "--runs " + text;
  auto one = [&](const std::string& s) {
    const double v = parse_number(s, where);
    if (v != std::floor(v) || v < 1 || v > 1e6)
      throw InputError(cat({where, ": \"", s, "\" is not a run number"}));
    return static_cast<int>(v);
  };
  for (const std::string& item : split(text, ',')) {
    const auto dash = item.find('-');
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
  if (!model.empty() && model != "all" && !ContactLaws::find(model))
    throw InputError("--model " + model + ": must be one of " + ContactLaws::quoted_names() + " or all");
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

} // namespace dosator::validation
