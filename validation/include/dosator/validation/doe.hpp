// Two-level designs of experiments and their analysis (thesis Section 3.2.2; Montgomery, "Design and Analysis
// of Experiments", 8th ed., Ch. 6 (2^k designs) and Ch. 8 (2^(k-p) designs)): the design matrix in coded
// units, the defining relation, resolution and alias structure of a fractional design, effects and
// interactions, a least-squares model (GSL) and the setting that best meets target responses.
//
// Coded units: -1 = low level, +1 = high level, 0 = centre. Factors are letters A, B, C, ... in the order of
// the study file. A term (main effect or interaction) is a set of factors, held as a bit mask (bit i =
// factor i): A = 0b1, AB = 0b11, ACD = 0b1101.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace dosator::validation::doe {

using Term = std::uint32_t;

// "A", "AB", "ACD"; "I" for the empty term (the mean).
std::string term_name(Term t);
// Inverse of term_name for upper-case letters of factors < count; throws InputError otherwise.
Term parse_term(const std::string& text, int factor_count);
int term_order(Term t); // number of factors in the term

enum class DesignKind { full, fractional, ofat };

struct Design {
  DesignKind kind = DesignKind::full;
  int factor_count = 0;
  // points x factors, coded -1 / 0 / +1; factorial points first (standard order: A changes fastest), then the
  // centre points (full/fractional) or the OFAT points.
  std::vector<std::vector<int>> points;
  std::vector<std::string> generators;                 // as given, e.g. "D=ABC", "E=-ABD"
  std::vector<std::pair<Term, int>> defining_relation; // words of I = ... with their signs (+1 / -1)
  int resolution = 0; // 0 for a full factorial (no aliasing); else the shortest word
  int centre_points = 0;
  int factorial_points() const { return static_cast<int>(points.size()) - centre_points; }
};

// 2^k points in standard order, then `centre_points` centre points.
Design full_factorial(int factor_count, int centre_points = 0);
// 2^(k-p) points: a full factorial in the first k-p factors (standard order), each generated factor the
// product of the base columns its generator names ("D=ABC", "E=-ABD": the factor letter, '=', an optional
// sign, base factor letters). InputError for a generator that names an unknown or generated factor, defines a
// factor twice, or leaves a factor undefined.
Design fractional_factorial(int factor_count, const std::vector<std::string>& generators,
                            int centre_points = 0);
// One factor at a time around the centre: the centre, then each factor at low and at high (2k + 1 points).
Design one_factor_at_a_time(int factor_count);

// The terms aliased with `t` in the design (t times each word of the defining relation), with signs; empty
// for a full factorial or OFAT.
std::vector<std::pair<Term, int>> aliases(const Design& d, Term t);
// "A = BCD = -ACE" style lines for every main effect and two-factor interaction, for the report.
std::vector<std::string> alias_structure(const Design& d);
// Roman numeral of a resolution ("III", "IV", "V", ...); "full" for 0.
std::string resolution_name(int resolution);

// The value of a term's column at a point: the product of its factors' coded levels.
int term_sign(const std::vector<int>& point, Term t);

struct Effect {
  Term term = 0;
  double effect = 0; // mean(response at +1) - mean(response at -1) over the factorial points (thesis 3.2.2)
};
// Main effects and interactions up to `max_order` that the design estimates independently (for a fractional
// design one term per alias set: the lowest-order one, then the smallest mask), from the responses of the
// factorial points (centre points are not used). OFAT: main effects only, from its own low/high points.
std::vector<Effect> effects(const Design& d, const std::vector<double>& responses, int max_order);

struct Model {
  std::vector<Term> terms;          // first term 0 = the intercept
  std::vector<double> coefficients; // in coded units: y = sum c_t prod x_i
  std::vector<double> fitted, residuals;
  double r_squared = 0;
  int residual_dof = 0;
  double predict(const std::vector<double>& coded) const;
};
// Least squares (GSL gsl_multifit_linear) of the responses on `terms` (the intercept is added first) over
// all points of the design, centre points included. InputError if the terms are not estimable (more terms
// than points, or aliased columns: the design matrix is rank deficient).
Model fit(const Design& d, const std::vector<double>& responses, const std::vector<Term>& terms);

// Thesis Eq. 31 written correctly (the printed form lacks the centring; validation/calibration/README.md):
// with the effects of an orthogonal two-level design, y = mean + sum_t (effect_t / 2) prod_i x_i in coded
// units, x_i = (2 v - (high + low)) / (high - low); the printed "effect / (high - low) * value" equals this
// only for a factor centred on zero. Returns the coefficients of that model for `terms` (intercept = mean of
// the factorial points).
Model model_from_effects(const Design& d, const std::vector<double>& responses, const std::vector<Effect>& e);

struct Target {
  const Model* model = nullptr;
  double value = 0;  // the target response
  double weight = 1; // weight of its squared relative deviation
};
struct Optimum {
  std::vector<double> coded;     // in [-1, 1] per factor
  double objective = 0;          // sum w ((y - target) / target)^2
  std::vector<double> predicted; // per target
};
// The setting within the levels that minimises sum_k w_k ((y_k(x) - t_k) / t_k)^2 (weighted least squares
// over the targets): GSL's Nelder-Mead simplex on x = sin(u) (which keeps x in [-1, 1]) from the centre and
// from every corner of the cube (up to 2^8 starts), the best result.
Optimum optimise(const std::vector<Target>& targets, int factor_count);

} // namespace dosator::validation::doe
