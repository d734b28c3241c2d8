// Two-level designs: construction, defining relation, aliases, effects (doe.hpp).
#include "dosator/validation/doe.hpp"

#include "dosator/error.hpp"

#include <algorithm>
#include <bit>
#include <map>
#include <set>

namespace dosator::validation::doe {

namespace {

constexpr int max_factors = 20;

void check_factor_count(int k) {
  if (k < 1 || k > max_factors)
    throw InputError("design: " + std::to_string(k) + " factors (1 to " + std::to_string(max_factors) +
                     " are supported)");
}

// The 2^n points of a full factorial in standard order (factor 0 changes fastest).
std::vector<std::vector<int>> standard_order(int n, int width) {
  std::vector<std::vector<int>> points(std::size_t{1} << n,
                                       std::vector<int>(static_cast<std::size_t>(width), 0));
  for (std::size_t r = 0; r < points.size(); ++r)
    for (int i = 0; i < n; ++i)
      points[r][static_cast<std::size_t>(i)] = ((r >> i) & 1u) ? 1 : -1;
  return points;
}

struct Generator {
  int factor = 0; // the generated factor
  Term word = 0;  // the base factors whose product it is
  int sign = 1;
};

Generator parse_generator(const std::string& text, int k) {
  const auto bad = [&](const std::string& why) {
    return InputError("design: generator '" + text + "': " + why + " (form: D=ABC or D=-ABC)");
  };
  const auto eq = text.find('=');
  if (eq != 1) throw bad("expected one factor letter, then '='");
  Generator g;
  g.factor = text[0] - 'A';
  if (g.factor < 0 || g.factor >= k)
    throw bad("factor '" + text.substr(0, 1) + "' is not one of the design's");
  std::string rhs = text.substr(2);
  if (!rhs.empty() && (rhs[0] == '-' || rhs[0] == '+')) {
    g.sign = rhs[0] == '-' ? -1 : 1;
    rhs.erase(0, 1);
  }
  if (rhs.size() < 2) throw bad("a generator is a product of at least two base factors");
  g.word = parse_term(rhs, k);
  if (std::popcount(g.word) != static_cast<int>(rhs.size())) throw bad("a factor is named twice");
  return g;
}

// Every product of a non-empty subset of the generator words (each word = generator's base word times its
// own factor): the defining relation I = W1 = W2 = W1 W2 = ...
std::vector<std::pair<Term, int>> defining_relation(const std::vector<Generator>& gens) {
  std::vector<std::pair<Term, int>> words;
  for (std::size_t subset = 1; subset < (std::size_t{1} << gens.size()); ++subset) {
    Term w = 0;
    int sign = 1;
    for (std::size_t g = 0; g < gens.size(); ++g)
      if ((subset >> g) & 1u) {
        w ^= gens[g].word | (Term{1} << gens[g].factor);
        sign *= gens[g].sign;
      }
    words.emplace_back(w, sign);
  }
  std::sort(words.begin(), words.end(), [](const auto& a, const auto& b) {
    return term_order(a.first) != term_order(b.first) ? term_order(a.first) < term_order(b.first)
                                                      : a.first < b.first;
  });
  return words;
}

void add_centre_points(Design& d, int centre_points) {
  if (centre_points < 0) throw InputError("design: centre_points must be >= 0");
  d.centre_points = centre_points;
  for (int c = 0; c < centre_points; ++c)
    d.points.emplace_back(static_cast<std::size_t>(d.factor_count), 0);
}

// Whether `t` is the representative of its alias set (lowest order, then smallest mask).
bool representative(const Design& d, Term t) {
  for (const auto& [alias, sign] : aliases(d, t)) {
    (void)sign;
    if (term_order(alias) < term_order(t) || (term_order(alias) == term_order(t) && alias < t)) return false;
  }
  return true;
}

} // namespace

std::string term_name(Term t) {
  if (t == 0) return "I";
  std::string s;
  for (int i = 0; i < 32; ++i)
    if ((t >> i) & 1u) s += static_cast<char>('A' + i);
  return s;
}

Term parse_term(const std::string& text, int factor_count) {
  if (text.empty()) throw InputError("design: empty term");
  Term t = 0;
  for (char c : text) {
    const int i = c - 'A';
    if (i < 0 || i >= factor_count)
      throw InputError("design: term '" + text + "': '" + std::string(1, c) + "' is not a factor letter (A-" +
                       std::string(1, static_cast<char>('A' + factor_count - 1)) + ")");
    t |= Term{1} << i;
  }
  return t;
}

int term_order(Term t) {
  return std::popcount(t);
}

Design full_factorial(int factor_count, int centre_points) {
  check_factor_count(factor_count);
  Design d;
  d.kind = DesignKind::full;
  d.factor_count = factor_count;
  d.points = standard_order(factor_count, factor_count);
  add_centre_points(d, centre_points);
  return d;
}

Design fractional_factorial(int factor_count, const std::vector<std::string>& generators, int centre_points) {
  check_factor_count(factor_count);
  const int p = static_cast<int>(generators.size());
  if (p < 1 || p >= factor_count)
    throw InputError("design: a 2^(k-p) design of " + std::to_string(factor_count) + " factors needs 1 to " +
                     std::to_string(factor_count - 1) + " generators, got " + std::to_string(p));
  const int base = factor_count - p;
  std::vector<Generator> gens;
  std::set<int> generated;
  for (const auto& text : generators) {
    Generator g = parse_generator(text, factor_count);
    if (g.factor < base)
      throw InputError("design: generator '" + text + "': the generated factors are the last " +
                       std::to_string(p) + " (" +
                       term_name(((Term{1} << factor_count) - 1) & ~((Term{1} << base) - 1)) + ")");
    if (!generated.insert(g.factor).second)
      throw InputError("design: generator '" + text + "' defines factor " + text.substr(0, 1) +
                       " a second time");
    if (g.word >> base)
      throw InputError("design: generator '" + text + "' uses a generated factor; name base factors only (" +
                       term_name((Term{1} << base) - 1) + ")");
    gens.push_back(g);
  }
  Design d;
  d.kind = DesignKind::fractional;
  d.factor_count = factor_count;
  d.generators = generators;
  d.points = standard_order(base, factor_count);
  for (auto& point : d.points)
    for (const auto& g : gens)
      point[static_cast<std::size_t>(g.factor)] = g.sign * term_sign(point, g.word);
  d.defining_relation = defining_relation(gens);
  d.resolution = term_order(d.defining_relation.front().first);
  add_centre_points(d, centre_points);
  return d;
}

Design one_factor_at_a_time(int factor_count) {
  check_factor_count(factor_count);
  Design d;
  d.kind = DesignKind::ofat;
  d.factor_count = factor_count;
  const auto k = static_cast<std::size_t>(factor_count);
  d.points.emplace_back(k, 0);
  for (std::size_t i = 0; i < k; ++i)
    for (int level : {-1, 1}) {
      std::vector<int> point(k, 0);
      point[i] = level;
      d.points.push_back(point);
    }
  return d;
}

std::vector<std::pair<Term, int>> aliases(const Design& d, Term t) {
  std::vector<std::pair<Term, int>> out;
  for (const auto& [word, sign] : d.defining_relation)
    out.emplace_back(t ^ word, sign);
  return out;
}

std::vector<std::string> alias_structure(const Design& d) {
  std::vector<std::string> lines;
  if (d.defining_relation.empty()) return lines;
  std::string relation = "I";
  for (const auto& [word, sign] : d.defining_relation)
    relation += (sign < 0 ? " = -" : " = ") + term_name(word);
  lines.push_back(relation);
  const Term all = (Term{1} << d.factor_count) - 1;
  for (Term t = 1; t <= all; ++t) {
    if (term_order(t) > 2) continue;
    std::string line = term_name(t);
    for (const auto& [alias, sign] : aliases(d, t))
      line += (sign < 0 ? " = -" : " = ") + term_name(alias);
    lines.push_back(line);
  }
  return lines;
}

std::string resolution_name(int resolution) {
  static const char* const roman[] = {"full", "I", "II", "III", "IV", "V", "VI", "VII", "VIII", "IX", "X"};
  if (resolution < 0 || resolution > 10) return std::to_string(resolution);
  return roman[resolution];
}

int term_sign(const std::vector<int>& point, Term t) {
  int s = 1;
  for (std::size_t i = 0; i < point.size(); ++i)
    if ((t >> i) & 1u) s *= point[i];
  return s;
}

std::vector<Effect> effects(const Design& d, const std::vector<double>& responses, int max_order) {
  if (responses.size() != d.points.size())
    throw InputError("design: " + std::to_string(responses.size()) + " responses for " +
                     std::to_string(d.points.size()) + " points");
  std::vector<Effect> out;
  if (d.kind == DesignKind::ofat) {
    for (int i = 0; i < d.factor_count; ++i) {
      const std::size_t low = 1 + 2 * static_cast<std::size_t>(i);
      out.push_back({Term{1} << i, responses[low + 1] - responses[low]});
    }
    return out;
  }
  const auto n = static_cast<std::size_t>(d.factorial_points());
  const Term all = (Term{1} << d.factor_count) - 1;
  for (int order = 1; order <= std::min(max_order, d.factor_count); ++order)
    for (Term t = 1; t <= all; ++t) {
      if (term_order(t) != order || !representative(d, t)) continue;
      double high = 0, low = 0;
      for (std::size_t r = 0; r < n; ++r)
        (term_sign(d.points[r], t) > 0 ? high : low) += responses[r];
      // Each column of a two-level design has as many + as - entries: n / 2 each.
      out.push_back({t, (high - low) / (0.5 * static_cast<double>(n))});
    }
  return out;
}

} // namespace dosator::validation::doe
