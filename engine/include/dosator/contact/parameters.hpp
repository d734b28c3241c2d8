// Parameter validation shared by every input (contact laws, bed, dose and case files), and the slip
// variant of the tangential sub-model. A law's own parameters live in its header (hertz.hpp,
// luding.hpp); the vocabulary of its parameter table in law_traits.hpp. All values are SI. Validation
// names the parameter, its value and the allowed range.
#pragma once
#include <array>
#include <string_view>

namespace dosator {

// Tangential spring behaviour after a slip in the Luding model (NOTES.md item 4).
enum class SlipVariant {
  liggghts, // LIGGGHTS tan_luding: spring reset to the dynamic level, then free to regrow (default)
  hold      // thesis outlook 3.1.4: the spring stays at the dynamic level until its force falls below it
};
// The configuration names of SlipVariant, indexed by its value.
inline constexpr std::array<std::string_view, 2> slip_variant_names{"liggghts", "hold"};

std::string_view to_string(SlipVariant variant);

// Throw InputError naming `context.name`, its value and the allowed range when a value is out of range.
// `context` is the configuration path of the table, e.g. "case.toml: [luding]".
void require_positive(double value, std::string_view context, std::string_view name);
void require_non_negative(double value, std::string_view context, std::string_view name);
void require_range(double value, double lo, bool lo_inclusive, double hi, bool hi_inclusive,
                   std::string_view context, std::string_view name);

} // namespace dosator
