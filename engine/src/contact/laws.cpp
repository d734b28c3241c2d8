#include "dosator/contact/laws.hpp"

namespace dosator {

std::string_view to_string(ContactModelKind model) {
  return ContactLaws::names.at(static_cast<std::size_t>(model));
}

std::vector<std::string> contact_model_names() {
  return ContactLaws::name_strings();
}

ContactModelKind parse_contact_model(std::string_view name, std::string_view context) {
  return static_cast<ContactModelKind>(ContactLaws::parse(name, context));
}

void validate(ContactModelKind model, const LawTables& tables, std::string_view context) {
  visit_contact_model(model, [&]<class Model>(LawTag<Model>) {
    validate_parameters<Model>(law_parameters<Model>(tables), context);
  });
}

} // namespace dosator
