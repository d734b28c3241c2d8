// TOML configuration reading with strict validation: every key read is recorded, and finish() rejects
// any key that was not read, by name. Errors name the file, the key and the value.
#pragma once
#include <filesystem>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

namespace dosator {

class ConfigReader {
public:
  // Parses `file` (InputError on a syntax error, with line and column) and applies "key=value" overrides.
  ConfigReader(const std::filesystem::path& file, const std::vector<std::string>& overrides);
  // A table built in code (e.g. the defaults of a subcommand without a configuration file) with overrides.
  ConfigReader(toml::table table, std::string source, const std::vector<std::string>& overrides = {});

  double number(std::string_view key, double fallback);
  long integer(std::string_view key, long fallback);
  bool boolean(std::string_view key, bool fallback);
  std::string string(std::string_view key, std::string_view fallback);
  // A string that must be one of `choices`.
  std::string choice(std::string_view key, std::string_view fallback,
                     const std::vector<std::string>& choices);
  std::vector<double> number_array(std::string_view key, const std::vector<double>& fallback);
  bool has(std::string_view key) const;

  // Throws InputError listing every key present in the file that was never read.
  void finish() const;

  const std::string& source() const { return source_; }
  // "file: key = value: why" for errors raised by callers after reading a value.
  [[noreturn]] void fail(std::string_view key, std::string_view why) const;
  // Context prefix for parameter validation messages: "file: [table]".
  std::string context(std::string_view table) const;

private:
  void apply_overrides(const std::vector<std::string>& overrides);
  const toml::node* lookup(std::string_view key);
  toml::table table_;
  std::string source_;
  std::set<std::string> used_;
};

// The complete configuration as stored with results: the file's text, then one "# --set key=value" line
// per override.
std::string configuration_text(const std::filesystem::path& file, const std::vector<std::string>& overrides);

// True if two stored configuration texts (configuration_text) mean the same run: with each text's "# --set"
// overrides applied to its TOML as ConfigReader applies them, the same keys with the same values (integers
// and floats compared by value, so `2500` equals `2500.0` and `6.0e-3` equals `6e-3`; comments and layout
// ignored). So a file with gap = 1e-3 and `--set process.gap=6e-4` is the same run as a file with gap =
// 6e-4: the reader sees the same table (a study's point that is a Table 4 run takes its trace). Text that
// does not parse as TOML is compared verbatim. `dosator validate` and `study` reuse a bed or trace only if
// this holds. (A comment line of the file itself that begins with "# --set " reads as an override here.)
bool same_configuration(std::string_view a, std::string_view b);

} // namespace dosator
