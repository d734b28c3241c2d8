// Analysis of a calibration study and its report (calibration_report.hpp).
#include "calibration_report.hpp"

#include "dosator/error.hpp"
#include "dosator/io/atomic_file.hpp"
#include "text.hpp"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <ostream>

namespace fs = std::filesystem;

namespace dosator::validation {

std::string design_name(const doe::Design& d) {
  const int k = d.factor_count;
  switch (d.kind) {
  case doe::DesignKind::full:
    return strprintf("full factorial 2^%d", k) +
           (d.centre_points ? strprintf(" + %d centre", d.centre_points) : "");
  case doe::DesignKind::fractional:
    return strprintf("fractional factorial 2^(%d-%zu), resolution %s", k, d.generators.size(),
                     doe::resolution_name(d.resolution).c_str()) +
           (d.centre_points ? strprintf(" + %d centre", d.centre_points) : "");
  case doe::DesignKind::ofat:
    return "one factor at a time";
  }
  return "?";
}

namespace {

ResponseAnalysis analyse_response(const Study& s, const std::vector<double>& y) {
  ResponseAnalysis r;
  r.effects = doe::effects(s.design, y, s.model_order);
  std::vector<doe::Term> terms;
  for (const doe::Effect& e : r.effects)
    terms.push_back(e.term);
  try {
    r.model = doe::fit(s.design, y, terms);
  } catch (const InputError& e) {
    // More effects than points (a saturated or small design): the main effects alone are estimable.
    terms.clear();
    for (int i = 0; i < s.design.factor_count; ++i)
      terms.push_back(doe::Term{1} << i);
    r.model = doe::fit(s.design, y, terms);
    r.note = std::string("main effects only (") + e.what() + ")";
  }
  const int n = s.design.kind == doe::DesignKind::ofat ? 0 : s.design.factorial_points();
  for (int p = 0; p < n; ++p)
    r.factorial_mean += y[static_cast<std::size_t>(p)] / n;
  for (std::size_t p = static_cast<std::size_t>(n); p < y.size() && s.design.centre_points > 0; ++p)
    r.centre_mean += y[p] / s.design.centre_points;
  return r;
}

} // namespace

Analysis analyse(const Study& s, const std::vector<std::vector<double>>& responses) {
  Analysis a;
  a.responses = responses;
  a.complete = std::all_of(responses.begin(), responses.end(), [](const std::vector<double>& row) {
    return std::all_of(row.begin(), row.end(), [](double v) { return std::isfinite(v); });
  });
  if (!a.complete) return a;
  std::vector<doe::Target> targets;
  for (std::size_t k = 0; k < s.responses.size(); ++k) {
    std::vector<double> y;
    y.reserve(responses.size());
    for (const auto& row : responses)
      y.push_back(row[k]);
    a.per_response.push_back(analyse_response(s, y));
  }
  for (std::size_t k = 0; k < s.responses.size(); ++k)
    if (s.responses[k].target)
      targets.push_back({&a.per_response[k].model, *s.responses[k].target, s.responses[k].weight});
  if (!targets.empty()) {
    a.optimum = doe::optimise(targets, s.design.factor_count);
    a.has_optimum = true;
  }
  return a;
}

namespace {

char letter(std::size_t i) {
  return static_cast<char>('A' + i);
}

// "bed.settling_velocity*luding.f0" for the term AB.
std::string term_keys(const Study& s, doe::Term t) {
  std::string keys;
  for (std::size_t i = 0; i < s.factors.size(); ++i)
    if ((t >> i) & 1u) {
      if (!keys.empty()) keys.push_back('*');
      keys.append(s.factors[i].key);
    }
  return keys;
}

void write_factors(std::ostream& out, const Study& s) {
  out << "| factor | key | low | high | scale | applies to |\n|---|---|---:|---:|---|---|\n";
  for (std::size_t i = 0; i < s.factors.size(); ++i) {
    const Factor& f = s.factors[i];
    out << "| " << letter(i) << " | `" << f.key << "` | " << strprintf("%.6g", f.low) << " | "
        << strprintf("%.6g", f.high) << " | " << (f.scale == FactorScale::log ? "log" : "linear") << " | "
        << (f.to_bed && f.to_run ? "bed and runs"
            : f.to_bed           ? "bed"
                                 : "runs")
        << " |\n";
  }
}

void write_points(std::ostream& out, const Study& s, const Analysis& a) {
  out << "| point |";
  for (std::size_t i = 0; i < s.factors.size(); ++i)
    out << ' ' << letter(i) << " |";
  for (const Response& r : s.responses)
    out << ' ' << r.name << (r.unit.empty() ? "" : " [" + r.unit + "]") << " |";
  out << "\n|---|";
  for (std::size_t i = 0; i < s.factors.size() + s.responses.size(); ++i)
    out << "---:|";
  out << "\n";
  for (std::size_t p = 0; p < s.design.points.size(); ++p) {
    out << strprintf("| p%02zu |", p);
    for (std::size_t i = 0; i < s.factors.size(); ++i)
      out << strprintf(" %+d (%.6g) |", s.design.points[p][i], s.factors[i].natural(s.design.points[p][i]));
    for (double v : a.responses[p])
      out << (std::isfinite(v) ? strprintf(" %.6g |", v) : std::string(" failed |"));
    out << "\n";
  }
}

void write_response(std::ostream& out, const Study& s, const Response& r, const ResponseAnalysis& x) {
  out << "\n### " << r.name << "\n\n![Pareto chart of the effects](pareto_" << r.name << ".png)\n\n";
  std::vector<doe::Effect> sorted = x.effects;
  std::sort(sorted.begin(), sorted.end(), [](const doe::Effect& p, const doe::Effect& q) {
    return std::fabs(p.effect) > std::fabs(q.effect);
  });
  out << "| term | effect (high - low) | aliases |\n|---|---:|---|\n";
  for (const doe::Effect& e : sorted) {
    std::string aliases;
    for (const auto& [t, sign] : doe::aliases(s.design, e.term)) {
      if (doe::term_order(t) > 3) continue;
      if (!aliases.empty()) aliases.append(", ");
      if (sign < 0) aliases.push_back('-');
      aliases.append(doe::term_name(t));
    }
    out << "| " << doe::term_name(e.term) << " | " << strprintf("%.6g", e.effect) << " | " << aliases
        << " |\n";
  }
  out << "\nModel in coded units (least squares, GSL): y =";
  for (std::size_t t = 0; t < x.model.terms.size(); ++t) {
    out << strprintf(" %+.6g", x.model.coefficients[t]);
    if (x.model.terms[t] != 0) out << ' ' << doe::term_name(x.model.terms[t]);
  }
  out << strprintf("; R^2 = %.4f, %d residual degree(s) of freedom.", x.model.r_squared,
                   x.model.residual_dof);
  if (!x.note.empty()) out << " " << x.note << ".";
  if (s.design.centre_points > 0)
    out << strprintf(" Curvature: centre mean - factorial mean = %.4g (the linear model assumes 0).",
                     x.centre_mean - x.factorial_mean);
  out << "\n";
}

void write_optimum(std::ostream& out, const Study& s, const Analysis& a) {
  out << "\n## Predicted setting\n\nThe setting within the levels that minimises the weighted squared "
         "relative "
         "deviations from the targets (objective "
      << strprintf("%.3g", a.optimum.objective) << "):\n\n";
  for (std::size_t i = 0; i < s.factors.size(); ++i)
    out << "- " << letter(i) << " `" << s.factors[i].key
        << "` = " << strprintf("%.6g", s.factors[i].natural(a.optimum.coded[i]))
        << strprintf(" (coded %+.3f)", a.optimum.coded[i]) << "\n";
  out << "\n| response | target | predicted | confirmation run | confirmation - prediction "
         "|\n|---|---:|---:|---:|---:|\n";
  std::size_t t = 0;
  for (std::size_t k = 0; k < s.responses.size(); ++k) {
    const Response& r = s.responses[k];
    if (!r.target) continue;
    const double predicted = a.optimum.predicted[t++];
    out << "| " << r.name << " | " << strprintf("%.6g", *r.target) << " | " << strprintf("%.6g", predicted)
        << " | ";
    if (a.confirmation.size() == s.responses.size() && std::isfinite(a.confirmation[k]))
      out << strprintf("%.6g | %+.3g %%", a.confirmation[k],
                       100 * (a.confirmation[k] - predicted) / predicted);
    else
      out << "not run | -";
    out << " |\n";
  }
}

void write_readme(std::ostream& out, const Study& s, const Analysis& a) {
  out << "# Calibration study " << s.name << "\n\n"
      << s.description << "\n\nStudy file: `" << s.file.string() << "`; bed configuration `"
      << s.bed_config.string() << "`. Written by `dosator calibrate` "
      << "(validation/calibration/README.md).\n\n## Design: " << design_name(s.design) << "\n\n";
  write_factors(out, s);
  const auto aliases = doe::alias_structure(s.design);
  if (!aliases.empty()) {
    out << "\nDefining relation and aliases (main effects and two-factor interactions):\n\n";
    for (const std::string& line : aliases)
      out << "    " << line << "\n";
  }
  out << "\n## Points and responses (coded level, value in parentheses)\n\n";
  write_points(out, s, a);
  if (!a.complete) {
    out << "\nSome points failed (see the logs in the work folder): no analysis.\n";
    return;
  }
  out << "\n## Effects and models\n";
  for (std::size_t k = 0; k < s.responses.size(); ++k)
    write_response(out, s, s.responses[k], a.per_response[k]);
  if (a.has_optimum) write_optimum(out, s, a);
}

void write_csvs(const Study& s, const Analysis& a, const fs::path& dir) {
  write_file_atomically(dir / "design.csv", [&](std::ostream& out) {
    out << "point";
    for (const Factor& f : s.factors)
      out << ',' << f.key << "_coded," << f.key;
    for (const Response& r : s.responses)
      out << ',' << r.name;
    out << "\n";
    for (std::size_t p = 0; p < s.design.points.size(); ++p) {
      out << strprintf("p%02zu", p);
      for (std::size_t i = 0; i < s.factors.size(); ++i)
        out << ',' << s.design.points[p][i] << ','
            << strprintf("%.17g", s.factors[i].natural(s.design.points[p][i]));
      for (double v : a.responses[p])
        out << ',' << strprintf("%.17g", v);
      out << "\n";
    }
  });
  if (!a.complete) return;
  write_file_atomically(dir / "effects.csv", [&](std::ostream& out) {
    out << "response,term,keys,effect\n";
    for (std::size_t k = 0; k < s.responses.size(); ++k)
      for (const doe::Effect& e : a.per_response[k].effects)
        out << s.responses[k].name << ',' << doe::term_name(e.term) << ',' << term_keys(s, e.term) << ','
            << strprintf("%.17g", e.effect) << "\n";
  });
  write_file_atomically(dir / "model.csv", [&](std::ostream& out) {
    out << "response,term,coefficient_coded,r_squared\n";
    for (std::size_t k = 0; k < s.responses.size(); ++k) {
      const doe::Model& m = a.per_response[k].model;
      for (std::size_t t = 0; t < m.terms.size(); ++t)
        out << s.responses[k].name << ',' << doe::term_name(m.terms[t]) << ','
            << strprintf("%.17g", m.coefficients[t]) << ',' << strprintf("%.6f", m.r_squared) << "\n";
    }
  });
}

} // namespace

void write_calibration_report(const Study& s, const Analysis& a, const fs::path& dir,
                              const CalibrateOptions::PlotEffects& plot_effects) {
  fs::create_directories(dir);
  write_csvs(s, a, dir);
  write_file_atomically(dir / "README.md", [&](std::ostream& out) { write_readme(out, s, a); });
  if (a.complete && plot_effects) {
    try {
      plot_effects(dir / "effects.csv", dir);
    } catch (const std::exception& e) {
      std::cerr << "dosator calibrate: the Pareto charts were not drawn: " << e.what() << "\n";
    }
  }
}

} // namespace dosator::validation
