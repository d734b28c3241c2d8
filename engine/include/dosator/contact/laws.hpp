// The registry of contact laws: the one place that lists them. Everything that depends on the model (the
// `model = ...` parse, a material's parameter tables, reading and validating them, the pair tables and
// the dispatch of the force loop, the time-step report, the benchmarks) is generated from ContactLaws.
// To add a law: write its header (parameters, normal sub-model, traits; see law_traits.hpp), include it
// here and add it to the list.
#pragma once
#include "dosator/contact/contact_law.hpp"
#include "dosator/contact/hertz.hpp"
#include "dosator/contact/law_list.hpp"
#include "dosator/contact/luding.hpp"

#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

namespace dosator {

using ContactLaws = LawList<HertzModel, LudingModel>;

// The contact law of a run: its index in ContactLaws. The named values are conveniences for code that
// is specific to one law (verification cases, tests); generic code visits the list instead.
enum class ContactModelKind : std::size_t {
  hertz = ContactLaws::index_of<HertzModel>,
  luding = ContactLaws::index_of<LudingModel>,
};

template <class Model>
constexpr ContactModelKind contact_model() {
  static_assert(ContactLaws::index_of<Model> < ContactLaws::size, "law not in ContactLaws");
  return static_cast<ContactModelKind>(ContactLaws::index_of<Model>);
}

// Calls f(LawTag<Model>{}) for the run's law.
template <class F>
decltype(auto) visit_contact_model(ContactModelKind model, F&& f) {
  return ContactLaws::visit(static_cast<std::size_t>(model), std::forward<F>(f));
}

// The law a pair's forces are computed with.
template <class Model>
using LawOf = ContactLaw<typename Model::Normal>;

// A material's parameters for every law (material.hertz, material.luding, ...).
using LawTables = ContactLaws::Tables;

std::string_view to_string(ContactModelKind model);
// The registered names ("hertz", "luding"), e.g. for a command-line check.
std::vector<std::string> contact_model_names();
// The law named `name`; InputError naming `context`, the name and the valid names otherwise.
ContactModelKind parse_contact_model(std::string_view name, std::string_view context);

// Validates the table of law `model` in `tables` (the other laws' tables are not used by the run).
void validate(ContactModelKind model, const LawTables& tables, std::string_view context);

// Validates one law's parameters, e.g. validate(HertzParameters{}, "case.toml: [hertz]").
template <class P>
requires(ContactLaws::index_of_parameters<P> < ContactLaws::size) void validate(const P& p,
                                                                                std::string_view context) {
  validate_parameters<ContactLaws::at<ContactLaws::index_of_parameters<P>>>(p, context);
}

} // namespace dosator
