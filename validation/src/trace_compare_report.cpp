// What `dosator compare` prints and writes (trace_compare.hpp): the console table, summary.csv, aligned.csv
// (the plot's data) and README.md.
#include "dosator/io/atomic_file.hpp"
#include "dosator/validation/compare.hpp"
#include "dosator/validation/trace_compare.hpp"
#include "text.hpp"

#include <cmath>
#include <sstream>

namespace dosator::validation {

namespace {

std::string text_attribute(const Trace& t, const std::string& key) {
  const auto it = t.text_attributes.find(key);
  return it == t.text_attributes.end() ? std::string() : it->second;
}

// "dipping, z = 1.234 mm, t = 5.678 ms": where sample i of A is.
std::string where(const PositionComparison& c, const Trace& a, std::size_t i) {
  const double z = a.column("z")[i], t = a.column("t")[i];
  return strprintf("%s, z = %.4f mm, t = %.4f ms", c.matches[i].dipping ? "dipping" : "withdrawal", z * 1e3,
                   t * 1e3);
}

std::string list(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names)
    s += (s.empty() ? "" : ", ") + n;
  return s;
}

std::string number_attribute(const Trace& t, const std::string& key) {
  const auto it = t.number_attributes.find(key);
  return it == t.number_attributes.end() ? "-" : strprintf("%.9g", it->second);
}

// "inner_diameter (A 0.0019, B 0.0034)" for each attribute.
std::string with_values(const std::vector<std::string>& keys, const Trace& a, const Trace& b) {
  std::string s;
  for (const std::string& k : keys)
    s += (s.empty() ? "" : ", ") +
         cat({k, " (A ", number_attribute(a, k), ", B ", number_attribute(b, k), ")"});
  return s;
}

// The lines before the table: both traces, their engines, warnings and what was not compared.
std::string preamble(const PositionComparison& c, const Trace& a, const Trace& b, const std::string& file_a,
                     const std::string& file_b) {
  std::string s = strprintf("A: %s (%s), %zu samples\nB: %s (%s), %zu samples\n", file_a.c_str(),
                            engine_description(a).c_str(), c.samples_a, file_b.c_str(),
                            engine_description(b).c_str(), c.samples_b);
  s +=
      strprintf("B interpolated onto A's tube positions, dipping and withdrawal apart; %zu of %zu samples of "
                "A outside B's positions (not compared)\n",
                c.outside, c.samples_a);
  if (!c.geometry_differs.empty())
    s += "warning: the runs' geometry differs: " + with_values(c.geometry_differs, a, b) + "\n";
  if (!c.others_differ.empty()) s += "note: other run attributes differ: " + list(c.others_differ) + "\n";
  if (!c.only_a.empty()) s += "only in A (not compared): " + list(c.only_a) + "\n";
  if (!c.only_b.empty()) s += "only in B (not compared): " + list(c.only_b) + "\n";
  return s;
}

std::string csv_row(const QuantityDiff& q, const PositionComparison& c, const Trace& a) {
  const bool any = q.compared > 0;
  return strprintf("%s,%s,%zu,%.17g,%s,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", q.name.c_str(),
                   q.unit.c_str(), q.compared, q.max_abs,
                   any ? (c.matches[q.max_at].dipping ? "dipping" : "withdrawal") : "-",
                   any ? a.column("z")[q.max_at] : NAN, any ? a.column("t")[q.max_at] : NAN, q.scale,
                   q.max_rel, q.final_a, q.final_b, q.final_difference());
}

std::string aligned_csv(const PositionComparison& c, const Trace& a, const Trace& b) {
  std::ostringstream o;
  o << "t,z,dipping";
  for (const QuantityDiff& q : c.quantities)
    o << "," << q.name << "_a," << q.name << "_b";
  o << "\n";
  for (std::size_t i = 0; i < c.samples_a; ++i) {
    const PositionMatch& m = c.matches[i];
    o << strprintf("%.17g,%.17g,%d", a.column("t")[i], a.column("z")[i], m.dipping ? 1 : 0);
    for (const QuantityDiff& q : c.quantities)
      o << strprintf(",%.17g,%.17g", a.column(q.name)[i], m.inside ? value_at(m, b.column(q.name)) : NAN);
    o << "\n";
  }
  return o.str();
}

std::string markdown(const PositionComparison& c, const Trace& a, const Trace& b, const std::string& file_a,
                     const std::string& file_b, const MassVerdict& v) {
  std::string s =
      "# Comparison of two traces (`dosator compare`)\n\n```\n" + preamble(c, a, b, file_a, file_b) +
      "```\n\n| quantity | unit | samples compared | max \\|A - B\\| | where | relative to max "
      "\\|value\\| | final A | final B | final A - B |\n|---|---|---:|---:|---|---:|---:|---:|---:|\n";
  for (const QuantityDiff& q : c.quantities)
    s += strprintf("| %s | %s | %zu | %.6g | %s | %.3g | %.6g | %.6g | %+.6g |\n", q.name.c_str(),
                   q.unit.c_str(), q.compared, q.max_abs, q.compared ? where(c, a, q.max_at).c_str() : "-",
                   q.max_rel, q.final_a, q.final_b, q.final_difference());
  s += "\n**Verdict:** " + v.line +
       "\n\nThe relative difference is the largest |A - B| over the largest magnitude either trace reaches "
       "(validation/README.md, \"Comparing two traces\").\n\n![both traces over the tube position, and A - "
       "B](compare.png)\n";
  return s;
}

} // namespace

std::string engine_description(const Trace& t) {
  const std::string engine = text_attribute(t, "engine");
  if (engine.empty()) {
    const std::string version = text_attribute(t, "program_version");
    return "dosator" + (version.empty() ? std::string() : " " + version);
  }
  std::string s = engine;
  if (const std::string v = text_attribute(t, "engine_version"); !v.empty()) s += " " + v;
  const auto p = t.number_attributes.find("processes");
  if (p != t.number_attributes.end()) s += strprintf(", %g process%s", p->second, p->second == 1 ? "" : "es");
  return s;
}

std::string describe_comparison(const PositionComparison& c, const Trace& a, const Trace& b,
                                const std::string& file_a, const std::string& file_b, const MassVerdict& v) {
  std::string s = preamble(c, a, b, file_a, file_b);
  s += strprintf("  %-20s %-4s %8s %12s %-44s %9s %13s %13s %13s\n", "quantity", "unit", "compared",
                 "max |A-B|", "at", "rel", "final A", "final B", "final A-B");
  for (const QuantityDiff& q : c.quantities)
    s += strprintf("  %-20s %-4s %8zu %12.5g %-44s %9.3g %13.6g %13.6g %+13.5g\n", q.name.c_str(),
                   q.unit.c_str(), q.compared, q.max_abs, q.compared ? where(c, a, q.max_at).c_str() : "-",
                   q.max_rel, q.final_a, q.final_b, q.final_difference());
  return s + v.line + "\n";
}

void write_comparison_report(const std::filesystem::path& dir, const PositionComparison& c, const Trace& a,
                             const Trace& b, const std::string& file_a, const std::string& file_b,
                             const MassVerdict& v) {
  write_file_atomically(dir / "summary.csv", [&](std::ostream& o) {
    o << "quantity,unit,compared,max_abs_difference,at_phase,at_z,at_t,scale,max_relative_difference,final_a,"
         "final_b,final_difference\n";
    for (const QuantityDiff& q : c.quantities)
      o << csv_row(q, c, a);
  });
  write_file_atomically(dir / "aligned.csv", [&](std::ostream& o) { o << aligned_csv(c, a, b); });
  write_file_atomically(dir / "README.md",
                        [&](std::ostream& o) { o << markdown(c, a, b, file_a, file_b, v); });
}

} // namespace dosator::validation
