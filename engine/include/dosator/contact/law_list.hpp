// A compile-time list of contact laws (their traits, law_traits.hpp) and what it generates: the
// model-name parse, the dispatch from a runtime index to a template over the law, and the per-material
// storage of every law's parameters. laws.hpp instantiates it with the laws dosator ships; tests
// instantiate it with a test-only law too.
#pragma once
#include "dosator/contact/law_traits.hpp"
#include "dosator/error.hpp"

#include <array>
#include <cstddef>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

namespace dosator {

// Passes a law to a generic lambda: f(LawTag<M>{}) with f = [&]<class M>(LawTag<M>) { ... }.
template <class Model>
struct LawTag {
  using type = Model;
};

// A material's parameters for every law of a list: derives from each law's Slot, so a material reads
// `material.hertz`, `material.luding`, ...
template <class... Models>
struct LawTablesOf : Models::Slot... {};

// The parameters of law Model inside a LawTablesOf (or anything derived from it, e.g. Material).
template <class Model>
typename Model::Parameters& law_parameters(typename Model::Slot& tables) {
  return tables.*Model::slot;
}
template <class Model>
const typename Model::Parameters& law_parameters(const typename Model::Slot& tables) {
  return tables.*Model::slot;
}

namespace detail {
template <std::size_t N>
constexpr std::size_t first_true(const std::array<bool, N>& flags) {
  for (std::size_t k = 0; k < N; ++k)
    if (flags[k]) return k;
  return N;
}
} // namespace detail

template <ContactLawModel... Models>
struct LawList {
  static constexpr std::size_t size = sizeof...(Models);
  static_assert(size > 0, "a list of contact laws must not be empty");

  template <std::size_t I>
  using at = std::tuple_element_t<I, std::tuple<Models...>>;
  // The position of a law (size when it is not listed), and of the law whose Parameters are P.
  template <class Model>
  static constexpr std::size_t index_of = detail::first_true<size>({std::is_same_v<Model, Models>...});
  template <class P>
  static constexpr std::size_t
      index_of_parameters = detail::first_true<size>({std::is_same_v<P, typename Models::Parameters>...});

  using Tables = LawTablesOf<Models...>;
  // std::tuple<F<Model>...>, e.g. one pair table per law.
  template <template <class> class F>
  using map = std::tuple<F<Models>...>;

  static constexpr std::array<std::string_view, size> names{Models::name...};
  static_assert(
      [] {
        for (std::size_t a = 0; a < size; ++a)
          for (std::size_t b = a + 1; b < size; ++b)
            if (names[a] == names[b]) return false;
        return true;
      }(),
      "two contact laws share a name");

  static std::vector<std::string> name_strings() { return {std::string(Models::name)...}; }
  // "\"hertz\", \"luding\"", as ConfigReader::choice lists allowed values.
  static std::string quoted_names() {
    std::string s;
    for (std::string_view n : names)
      s += (s.empty() ? "\"" : ", \"") + std::string(n) + "\"";
    return s;
  }
  static std::optional<std::size_t> find(std::string_view name) {
    for (std::size_t k = 0; k < size; ++k)
      if (names[k] == name) return k;
    return std::nullopt;
  }
  // The index of `name`; InputError "context: model = 'name': must be one of "hertz", ..." otherwise.
  static std::size_t parse(std::string_view name, std::string_view context) {
    if (const auto k = find(name)) return *k;
    throw InputError(std::string(context) + (context.empty() ? "" : ": ") + "model = '" + std::string(name) +
                     "': must be one of " + quoted_names());
  }

  // Calls f(LawTag<M>{}) for the law M at `index` and returns its result (the same type for every law).
  template <class F, std::size_t I = 0>
  static decltype(auto) visit(std::size_t index, F&& f) {
    if constexpr (I + 1 == size) {
      if (index != I)
        throw std::out_of_range("contact law index " + std::to_string(index) + " is not in the list");
      return std::forward<F>(f)(LawTag<at<I>>{});
    } else {
      if (index == I) return std::forward<F>(f)(LawTag<at<I>>{});
      return visit<F, I + 1>(index, std::forward<F>(f));
    }
  }
  // Calls f(LawTag<M>{}) for every law, in list order.
  template <class F>
  static void for_each(F&& f) {
    (f(LawTag<Models>{}), ...);
  }
};

} // namespace dosator
