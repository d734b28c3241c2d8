#include "dosator/io/config.hpp"

#include "dosator/error.hpp"
#include "dosator/io/paths.hpp"

#include <algorithm>
#include <fstream>
#include <sstream>

namespace dosator {

namespace {

void set_dotted(toml::table& root, std::string_view key, toml::node&& value, const std::string& source) {
  toml::table* t = &root;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot_pos = key.find('.', start);
    const std::string part(
        key.substr(start, dot_pos == std::string_view::npos ? std::string_view::npos : dot_pos - start));
    if (part.empty()) throw InputError(source + ": --set key '" + std::string(key) + "' is malformed");
    if (dot_pos == std::string_view::npos) {
      toml::node* existing = t->get(part);
      if (existing != nullptr && existing->is_table())
        throw InputError(source + ": --set " + std::string(key) + " would replace a table");
      t->insert_or_assign(part, std::move(value));
      return;
    }
    toml::node* child = t->get(part);
    if (child == nullptr) {
      t->insert(part, toml::table{});
      child = t->get(part);
    }
    if (!child->is_table()) {
      std::string msg = source;
      msg.append(": --set key '").append(key).append("': '").append(part).append("' is not a table");
      throw InputError(msg);
    }
    t = child->as_table();
    start = dot_pos + 1;
  }
}

void collect_keys(const toml::table& t, const std::string& prefix, std::vector<std::string>& out) {
  for (const auto& [k, v] : t) {
    const std::string name = prefix.empty() ? std::string(k.str()) : prefix + "." + std::string(k.str());
    if (const toml::table* sub = v.as_table())
      collect_keys(*sub, name, out);
    else
      out.push_back(name);
  }
}

std::string show(const toml::node& n) {
  std::ostringstream s;
  n.visit([&](auto&& v) { s << v; });
  return s.str();
}

// The "key=value" overrides applied to `table` in order (a later one of the same key wins); a value that
// does not parse as a TOML value is a string.
void apply_overrides_to(toml::table& table, const std::vector<std::string>& overrides,
                        const std::string& source) {
  for (const std::string& o : overrides) {
    const std::size_t eq = o.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError(
          std::string(source).append(": --set '").append(o).append("' must have the form key=value"));
    const std::string key = o.substr(0, eq), value = o.substr(eq + 1);
    toml::table parsed;
    bool ok = true;
    try {
      parsed = toml::parse("v = " + value);
    } catch (const toml::parse_error&) {
      ok = false;
    }
    if (ok && parsed.get("v") != nullptr) {
      toml::node_view<toml::node> v = parsed["v"];
      v.visit([&](auto&& x) {
        using T = std::decay_t<decltype(x)>;
        set_dotted(table, key, T(x), source);
      });
    } else {
      set_dotted(table, key, toml::value<std::string>(value), source); // bare words are strings
    }
  }
}

} // namespace

ConfigReader::ConfigReader(const std::filesystem::path& file, const std::vector<std::string>& overrides)
    : source_(file.string()) {
  // A directory would read as an empty table (all defaults) and a FIFO would block: refused before opening.
  require_regular_if_exists(file, "the configuration");
  std::ifstream in(file);
  if (!in) throw InputError(source_ + ": cannot open the file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  try {
    table_ = toml::parse(buffer.str(), source_);
  } catch (const toml::parse_error& e) {
    std::ostringstream msg;
    msg << source_ << ":" << e.source().begin.line << ":" << e.source().begin.column << ": "
        << e.description();
    throw InputError(msg.str());
  }
  apply_overrides(overrides);
}

ConfigReader::ConfigReader(toml::table table, std::string source, const std::vector<std::string>& overrides)
    : table_(std::move(table)), source_(std::move(source)) {
  apply_overrides(overrides);
}

void ConfigReader::apply_overrides(const std::vector<std::string>& overrides) {
  apply_overrides_to(table_, overrides, source_);
}

const toml::node* ConfigReader::lookup(std::string_view key) {
  used_.insert(std::string(key));
  return table_.at_path(key).node();
}

bool ConfigReader::has(std::string_view key) const {
  return table_.at_path(key).node() != nullptr;
}

void ConfigReader::fail(std::string_view key, std::string_view why) const {
  std::string value = "(missing)";
  if (const toml::node* n = table_.at_path(key).node()) value = show(*n);
  throw InputError(source_ + ": " + std::string(key) + " = " + value + ": " + std::string(why));
}

std::string ConfigReader::context(std::string_view table) const {
  return source_ + ": [" + std::string(table) + "]";
}

double ConfigReader::number(std::string_view key, double fallback) {
  const toml::node* n = lookup(key);
  if (n == nullptr) return fallback;
  if (auto v = n->value<double>(); v && (n->is_floating_point() || n->is_integer())) return *v;
  fail(key, "must be a number");
}

std::vector<double> ConfigReader::number_array(std::string_view key, const std::vector<double>& fallback) {
  const toml::node* n = lookup(key);
  if (n == nullptr) return fallback;
  const toml::array* a = n->as_array();
  if (a == nullptr) fail(key, "must be an array of numbers");
  std::vector<double> out;
  for (const toml::node& e : *a) {
    if (!(e.is_floating_point() || e.is_integer())) fail(key, "must be an array of numbers");
    out.push_back(*e.value<double>());
  }
  return out;
}

long ConfigReader::integer(std::string_view key, long fallback) {
  const toml::node* n = lookup(key);
  if (n == nullptr) return fallback;
  if (n->is_integer()) return static_cast<long>(*n->value<std::int64_t>());
  fail(key, "must be an integer");
}

bool ConfigReader::boolean(std::string_view key, bool fallback) {
  const toml::node* n = lookup(key);
  if (n == nullptr) return fallback;
  if (n->is_boolean()) return *n->value<bool>();
  fail(key, "must be true or false");
}

std::string ConfigReader::string(std::string_view key, std::string_view fallback) {
  const toml::node* n = lookup(key);
  if (n == nullptr) return std::string(fallback);
  if (n->is_string()) return *n->value<std::string>();
  fail(key, "must be a string");
}

std::string ConfigReader::choice(std::string_view key, std::string_view fallback,
                                 const std::vector<std::string>& choices) {
  std::string v = string(key, fallback);
  for (const std::string& c : choices)
    if (v == c) return v;
  std::string allowed;
  for (const std::string& c : choices)
    allowed += (allowed.empty() ? "\"" : ", \"") + c + "\"";
  fail(key, "must be one of " + allowed);
}

void ConfigReader::finish() const {
  std::vector<std::string> keys;
  collect_keys(table_, "", keys);
  std::string unknown;
  for (const std::string& k : keys)
    if (used_.count(k) == 0) unknown += (unknown.empty() ? "'" : ", '") + k + "'";
  if (!unknown.empty()) throw InputError(source_ + ": unknown key(s) " + unknown);
}

std::string configuration_text(const std::filesystem::path& file, const std::vector<std::string>& overrides) {
  require_regular_if_exists(file, "the configuration");
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  for (const std::string& o : overrides)
    text += "\n# --set " + o;
  return text;
}

namespace {

// The "# --set key=value" lines of a stored configuration, in order (configuration_text appends them).
std::vector<std::string> override_lines(std::string_view text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find('\n', start), text.size());
    const std::string_view line = text.substr(start, end - start);
    if (line.rfind("# --set ", 0) == 0) out.emplace_back(line.substr(8));
    start = end + 1;
  }
  return out;
}

bool same_node(const toml::node& a, const toml::node& b);

bool same_table(const toml::table& a, const toml::table& b) {
  if (a.size() != b.size()) return false;
  for (const auto& [key, value] : a) {
    const toml::node* other = b.get(key.str());
    if (other == nullptr || !same_node(value, *other)) return false;
  }
  return true;
}

bool same_node(const toml::node& a, const toml::node& b) {
  if (a.is_number() && b.is_number()) return a.value<double>() == b.value<double>();
  if (a.type() != b.type()) return false;
  if (const toml::table* t = a.as_table()) return same_table(*t, *b.as_table());
  if (const toml::array* x = a.as_array()) {
    const toml::array& y = *b.as_array();
    if (x->size() != y.size()) return false;
    for (std::size_t k = 0; k < x->size(); ++k)
      if (!same_node(*x->get(k), *y.get(k))) return false;
    return true;
  }
  if (a.is_string()) return a.value<std::string>() == b.value<std::string>();
  if (a.is_boolean()) return a.value<bool>() == b.value<bool>();
  if (a.is_date()) return a.value<toml::date>() == b.value<toml::date>();
  if (a.is_time()) return a.value<toml::time>() == b.value<toml::time>();
  return a.value<toml::date_time>() == b.value<toml::date_time>();
}

// The table a run reads from a stored configuration: the text's TOML with its "# --set" lines applied, as
// ConfigReader applies them.
toml::table effective_table(std::string_view text) {
  toml::table t = toml::parse(text);
  apply_overrides_to(t, override_lines(text), "the stored configuration");
  return t;
}

} // namespace

bool same_configuration(std::string_view a, std::string_view b) {
  if (a == b) return true;
  try {
    return same_table(effective_table(a), effective_table(b));
  } catch (const toml::parse_error&) {
    return false; // not TOML: only identical text is the same configuration
  } catch (const InputError&) {
    return false; // an override that cannot apply (no run was made from it)
  }
}

} // namespace dosator
