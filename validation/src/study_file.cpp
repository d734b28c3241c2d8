// The process-study file (study.hpp; format in validation/studies/README.md).
#include "dosator/process/bed.hpp"
#include "dosator/process/dose.hpp"
#include "dosator/validation/study.hpp"
#include "text.hpp"
#include "toml_reading.hpp"

#include <algorithm>

namespace fs = std::filesystem;

namespace dosator::validation {

namespace {

bool bed_key(const std::string& key) {
  for (const char* prefix : {"bed.", "box.", "particles."})
    if (key.rfind(prefix, 0) == 0) return true;
  return key == "seed";
}

std::vector<SweepKey> read_keys(TableReader& sweep, const std::string& where) {
  std::vector<SweepKey> keys;
  const std::vector<std::string> names = sweep.strings("keys");
  const std::vector<std::string> to = sweep.strings("to");
  if (names.empty()) throw InputError(where + ": [sweep] keys must name at least one configuration key");
  if (!to.empty() && to.size() != names.size())
    throw InputError(where + ": [sweep] to must have one entry (bed, run or both) per key");
  for (std::size_t i = 0; i < names.size(); ++i) {
    SweepKey k{names[i], bed_key(names[i]), !bed_key(names[i])};
    if (!to.empty()) {
      if (to[i] != "bed" && to[i] != "run" && to[i] != "both")
        throw InputError(where + ": [sweep] to = \"" + to[i] + "\": bed, run or both");
      k.to_bed = to[i] != "run";
      k.to_run = to[i] != "bed";
    }
    keys.push_back(k);
  }
  return keys;
}

std::vector<std::vector<double>> read_rows(const toml::table& sweep, std::size_t width,
                                           const std::string& where) {
  const toml::node* n = sweep.get("values");
  const toml::array* rows = n ? n->as_array() : nullptr;
  if (!rows || rows->empty()) throw InputError(where + ": [sweep] values must be an array of points");
  std::vector<std::vector<double>> out;
  for (const toml::node& row : *rows) {
    std::vector<double> values;
    if (const toml::array* a = row.as_array()) {
      for (const toml::node& v : *a)
        if (const auto d = v.value<double>()) values.push_back(*d);
    } else if (const auto d = row.value<double>()) {
      values.push_back(*d); // a bare number for a one-key sweep
    }
    if (values.size() != width)
      throw InputError(where + ": [sweep] values: point " + std::to_string(out.size() + 1) + " has " +
                       std::to_string(values.size()) + " number(s), the sweep has " + std::to_string(width) +
                       " key(s)");
    out.push_back(values);
  }
  return out;
}

SweepPoint make_point(const SweepStudy& s, const std::vector<double>& values) {
  SweepPoint p;
  p.values = values;
  p.x = values[s.x_key];
  p.bed_sets = s.bed_sets;
  p.run_sets = s.run_sets;
  for (std::size_t i = 0; i < s.keys.size(); ++i) {
    const std::string set = s.keys[i].key + "=" + shortest_number(values[i]);
    if (s.keys[i].to_bed) p.bed_sets.push_back(set);
    if (s.keys[i].to_run) p.run_sets.push_back(set);
  }
  return p;
}

// Every point through the engine's own readers before anything runs.
void check_points(const SweepStudy& s) {
  for (const SweepPoint& p : s.points) {
    try {
      (void)load_bed_config(s.bed_config, p.bed_sets);
      (void)load_dose_config(s.run_config, p.run_sets);
    } catch (const InputError& e) {
      throw InputError(s.file.string() + ": the point x = " + shortest_number(p.x) + ": " + e.what() +
                       " ([sweep] to says which configuration gets a key)");
    }
  }
}

} // namespace

std::string point_name(const SweepPoint& p) {
  return "x_" + shortest_number(p.x);
}

SweepStudy load_sweep_study(const fs::path& file) {
  const toml::table root = parse_manifest(file);
  SweepStudy s;
  s.file = fs::absolute(file);
  const std::string where = file.string();
  TableReader r(root, where);
  s.name = r.string("name", true);
  s.description = r.string("description", false);
  s.thesis = r.string("thesis", false);
  s.bed_config = existing_file(s.file.parent_path(), r.string("bed", true), where + ": bed");
  s.run_config = existing_file(s.file.parent_path(), r.string("run", true), where + ": run");
  s.bed_sets = r.strings("bed_set");
  s.run_sets = r.strings("run_set");
  const std::string store = r.string("store", false);
  if (!store.empty()) s.store_dir = (s.file.parent_path() / store).lexically_normal();
  const toml::table* sweep = r.table("sweep");
  r.finish();
  if (!sweep) throw InputError(where + ": a study needs a [sweep] table");
  TableReader sr(*sweep, where + ": [sweep]");
  s.keys = read_keys(sr, where);
  const std::string x = sr.string("x", false, s.keys.front().key);
  sr.skip("values");
  sr.finish();
  const auto it = std::find_if(s.keys.begin(), s.keys.end(), [&](const SweepKey& k) { return k.key == x; });
  if (it == s.keys.end()) throw InputError(where + ": [sweep] x = \"" + x + "\" is not one of the keys");
  s.x_key = static_cast<std::size_t>(it - s.keys.begin());
  for (const auto& row : read_rows(*sweep, s.keys.size(), where))
    s.points.push_back(make_point(s, row));
  std::sort(s.points.begin(), s.points.end(),
            [](const SweepPoint& a, const SweepPoint& b) { return a.x < b.x; });
  for (std::size_t p = 1; p < s.points.size(); ++p)
    if (s.points[p].x == s.points[p - 1].x)
      throw InputError(where + ": [sweep] two points have x = " + shortest_number(s.points[p].x));
  check_points(s);
  return s;
}

} // namespace dosator::validation
