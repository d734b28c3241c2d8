// The engine's switches read from the environment (DOSATOR_SIMD, DOSATOR_PAIR_SCHEDULE,
// DOSATOR_PREFETCH_LATER): one reader, so that each names its variable, its value and its choices alike.
#pragma once
#include "dosator/error.hpp"

#include <cstdlib>
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>

namespace dosator {

// The value of environment variable `name` as one of `choices` (unset or empty: `unset`); any other value
// is refused by name, listing the choices in their order (InputError).
template <class E>
E environment_choice(const char* name, E unset,
                     std::initializer_list<std::pair<std::string_view, E>> choices) {
  const char* value = std::getenv(name);
  if (value == nullptr || *value == '\0') return unset;
  const std::string_view v(value);
  std::string listed;
  for (const auto& [word, choice] : choices) {
    if (v == word) return choice;
    listed += (listed.empty() ? "" : ", ") + std::string(word);
  }
  throw InputError("environment: " + std::string(name) + " = '" + std::string(v) + "': must be one of " +
                   listed);
}

} // namespace dosator
