// Reading contact laws from configuration files, generated from each law's parameter table
// (law_traits.hpp): `model = "..."` and the tables [hertz], [luding], [floor.luding], [tube.hertz], ...
// with keys named as in the table. Every key a law's table lists is read; a key it does not list is left
// for ConfigReader::finish() to reject, as is the table of a law the run does not use.
#pragma once
#include "dosator/contact/laws.hpp"
#include "dosator/io/config.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace dosator {

struct Material;

// Reads law Model's table `table` (e.g. "floor.luding") into p; the values p holds are the defaults.
template <class Model>
void read_law_table(ConfigReader& r, typename Model::Parameters& p, const std::string& table) {
  for (const auto& n : Model::numbers)
    p.*n.member = r.number(table + "." + std::string(n.name), p.*n.member);
  for (const auto& c : Model::choices) {
    const std::vector<std::string> names(c.names.begin(), c.names.end());
    const std::string value = r.choice(table + "." + std::string(c.name), c.names[c.get(p)], names);
    for (std::size_t k = 0; k < names.size(); ++k)
      if (names[k] == value) c.set(p, k);
  }
}

// `model` of a list of laws (its index); InputError naming the file and the valid names otherwise.
template <class List>
std::size_t read_model_index(ConfigReader& r, std::size_t fallback) {
  return *List::find(r.choice("model", List::names[fallback], List::name_strings()));
}

// `model`, `fallback` when the file does not set it.
ContactModelKind read_contact_model(ConfigReader& r, ContactModelKind fallback);

// Reads the table of law `model` at `prefix` (e.g. "" for [luding], "floor." for [floor.luding]) into
// `tables`, without validating it.
void read_law_tables(ConfigReader& r, ContactModelKind model, LawTables& tables, const std::string& prefix);

// As read_law_tables, then validates it naming the file and the table, e.g. "bed.toml: [floor.luding]".
void read_material_tables(ConfigReader& r, ContactModelKind model, Material& m, const std::string& prefix);

// `model`, the particles' density and tables, and the wall's (the particles' material unless the
// `wall_table` tables, e.g. [floor.luding], say otherwise): shared by the bed and dose readers.
void read_model_and_materials(ConfigReader& r, ContactModelKind& model, Material& particles, Material& wall,
                              const std::string& wall_table);

} // namespace dosator
