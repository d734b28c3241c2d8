#include "dosator/io/law_config.hpp"

#include "dosator/core/simulation.hpp"

namespace dosator {

ContactModelKind read_contact_model(ConfigReader& r, ContactModelKind fallback) {
  return static_cast<ContactModelKind>(read_model_index<ContactLaws>(r, static_cast<std::size_t>(fallback)));
}

void read_law_tables(ConfigReader& r, ContactModelKind model, LawTables& tables, const std::string& prefix) {
  visit_contact_model(model, [&]<class Model>(LawTag<Model>) {
    read_law_table<Model>(r, law_parameters<Model>(tables), prefix + std::string(Model::name));
  });
}

void read_material_tables(ConfigReader& r, ContactModelKind model, Material& m, const std::string& prefix) {
  read_law_tables(r, model, m, prefix);
  validate(model, m, r.context(prefix + std::string(to_string(model))));
}

void read_model_and_materials(ConfigReader& r, ContactModelKind& model, Material& particles, Material& wall,
                              const std::string& wall_table) {
  model = read_contact_model(r, model);
  particles.density = r.number("particles.density", particles.density);
  require_positive(particles.density, r.context("particles"), "density");
  read_material_tables(r, model, particles, "");
  wall = particles; // a wall has the particles' material unless its own table says otherwise
  read_material_tables(r, model, wall, wall_table + ".");
}

} // namespace dosator
