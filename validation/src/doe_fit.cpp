// Response models of a two-level design and the setting that meets targets (doe.hpp): least squares with
// GSL's gsl_multifit_linear, Eq. 31 from the effects, and a bounded Nelder-Mead search.
#include "dosator/validation/doe.hpp"

#include "dosator/error.hpp"

#include <gsl/gsl_multifit.h>
#include <gsl/gsl_multimin.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>

namespace dosator::validation::doe {

namespace {

struct MatrixDeleter {
  void operator()(gsl_matrix* m) const { gsl_matrix_free(m); }
};
struct VectorDeleter {
  void operator()(gsl_vector* v) const { gsl_vector_free(v); }
};
struct WorkspaceDeleter {
  void operator()(gsl_multifit_linear_workspace* w) const { gsl_multifit_linear_free(w); }
};
struct MinimizerDeleter {
  void operator()(gsl_multimin_fminimizer* m) const { gsl_multimin_fminimizer_free(m); }
};
using Matrix = std::unique_ptr<gsl_matrix, MatrixDeleter>;
using Vector = std::unique_ptr<gsl_vector, VectorDeleter>;

double coded_term(const std::vector<double>& x, Term t) {
  double v = 1;
  for (std::size_t i = 0; i < x.size(); ++i)
    if ((t >> i) & 1u) v *= x[i];
  return v;
}

void fill_fit_statistics(Model& m, const Design& d, const std::vector<double>& y) {
  double mean = 0;
  for (double v : y)
    mean += v;
  mean /= static_cast<double>(y.size());
  double ss_res = 0, ss_tot = 0;
  for (std::size_t r = 0; r < y.size(); ++r) {
    std::vector<double> x(d.points[r].begin(), d.points[r].end());
    m.fitted.push_back(m.predict(x));
    m.residuals.push_back(y[r] - m.fitted.back());
    ss_res += m.residuals.back() * m.residuals.back();
    ss_tot += (y[r] - mean) * (y[r] - mean);
  }
  m.r_squared = ss_tot > 0 ? 1.0 - ss_res / ss_tot : 1.0;
  m.residual_dof = static_cast<int>(y.size()) - static_cast<int>(m.terms.size());
}

// Singular values of the design matrix below this fraction of the largest mean aliased (linearly dependent)
// columns; the columns of a two-level design are +-1, so the exact ones are 0 and the others >= 1.
constexpr double rank_tolerance = 1e-9;

} // namespace

double Model::predict(const std::vector<double>& coded) const {
  double y = 0;
  for (std::size_t t = 0; t < terms.size(); ++t)
    y += coefficients[t] * coded_term(coded, terms[t]);
  return y;
}

Model fit(const Design& d, const std::vector<double>& responses, const std::vector<Term>& terms) {
  if (responses.size() != d.points.size())
    throw InputError("model: " + std::to_string(responses.size()) + " responses for " +
                     std::to_string(d.points.size()) + " points");
  Model m;
  m.terms.push_back(0);
  for (Term t : terms)
    if (t != 0) m.terms.push_back(t);
  const std::size_t n = d.points.size(), p = m.terms.size();
  if (p > n) {
    std::ostringstream msg; // (a stream: GCC 12's -Wrestrict misfires on long string concatenations)
    msg << "model: " << p << " terms (with the intercept) need at least as many points; the design has " << n;
    throw InputError(msg.str());
  }
  Matrix X(gsl_matrix_alloc(n, p)), cov(gsl_matrix_alloc(p, p));
  Vector y(gsl_vector_alloc(n)), c(gsl_vector_alloc(p));
  for (std::size_t r = 0; r < n; ++r) {
    std::vector<double> x(d.points[r].begin(), d.points[r].end());
    for (std::size_t t = 0; t < p; ++t)
      gsl_matrix_set(X.get(), r, t, coded_term(x, m.terms[t]));
    gsl_vector_set(y.get(), r, responses[r]);
  }
  const std::unique_ptr<gsl_multifit_linear_workspace, WorkspaceDeleter> work(
      gsl_multifit_linear_alloc(n, p));
  std::size_t rank = 0;
  double chisq = 0;
  gsl_multifit_linear_tsvd(X.get(), y.get(), rank_tolerance, c.get(), cov.get(), &chisq, &rank, work.get());
  if (rank < p) {
    std::ostringstream msg;
    msg << "model: the terms";
    for (Term t : m.terms)
      msg << ' ' << term_name(t);
    msg << " are not independent in this design (aliased columns: rank " << rank << " of " << p
        << "); see the alias structure";
    throw InputError(msg.str());
  }
  for (std::size_t t = 0; t < p; ++t)
    m.coefficients.push_back(gsl_vector_get(c.get(), t));
  fill_fit_statistics(m, d, responses);
  return m;
}

Model model_from_effects(const Design& d, const std::vector<double>& responses,
                         const std::vector<Effect>& e) {
  Model m;
  double mean = 0;
  const auto n = static_cast<std::size_t>(d.factorial_points());
  for (std::size_t r = 0; r < n; ++r)
    mean += responses[r];
  m.terms.push_back(0);
  m.coefficients.push_back(mean / static_cast<double>(n));
  for (const Effect& x : e) {
    m.terms.push_back(x.term);
    m.coefficients.push_back(0.5 * x.effect); // a coded step of 2 (low -> high) moves y by the effect
  }
  fill_fit_statistics(m, d, responses);
  return m;
}

namespace {

struct SearchData {
  const std::vector<Target>* targets;
  std::size_t k;
};

double objective(const std::vector<Target>& targets, const std::vector<double>& x,
                 std::vector<double>* y_out) {
  double f = 0;
  for (const Target& t : targets) {
    const double y = t.model->predict(x);
    if (y_out) y_out->push_back(y);
    const double r = (y - t.value) / t.value;
    f += t.weight * r * r;
  }
  return f;
}

double objective_of_u(const gsl_vector* u, void* params) {
  const auto* data = static_cast<const SearchData*>(params);
  std::vector<double> x(data->k);
  for (std::size_t i = 0; i < data->k; ++i)
    x[i] = std::sin(gsl_vector_get(u, i));
  return objective(*data->targets, x, nullptr);
}

// One Nelder-Mead search from `start` (coded); returns the best coded point found.
std::vector<double> search_from(const std::vector<double>& start, SearchData& data) {
  const std::size_t k = data.k;
  gsl_multimin_function f{&objective_of_u, k, &data};
  Vector u(gsl_vector_alloc(k)), step(gsl_vector_alloc(k));
  for (std::size_t i = 0; i < k; ++i) {
    gsl_vector_set(u.get(), i, std::asin(std::clamp(start[i], -1.0, 1.0)));
    gsl_vector_set(step.get(), i, 0.3);
  }
  const std::unique_ptr<gsl_multimin_fminimizer, MinimizerDeleter> s(
      gsl_multimin_fminimizer_alloc(gsl_multimin_fminimizer_nmsimplex2, k));
  gsl_multimin_fminimizer_set(s.get(), &f, u.get(), step.get());
  for (int iter = 0; iter < 2000; ++iter) {
    if (gsl_multimin_fminimizer_iterate(s.get()) != 0) break;
    if (gsl_multimin_test_size(gsl_multimin_fminimizer_size(s.get()), 1e-10) == GSL_SUCCESS) break;
  }
  std::vector<double> x(k);
  for (std::size_t i = 0; i < k; ++i)
    x[i] = std::sin(gsl_vector_get(s->x, i));
  return x;
}

} // namespace

Optimum optimise(const std::vector<Target>& targets, int factor_count) {
  if (targets.empty()) throw InputError("optimise: no response has a target");
  for (const Target& t : targets)
    if (!(t.value != 0 && std::isfinite(t.value)) || !(t.weight >= 0))
      throw InputError("optimise: a target must be finite and non-zero, its weight >= 0");
  const auto k = static_cast<std::size_t>(factor_count);
  SearchData data{&targets, k};
  std::vector<std::vector<double>> starts{std::vector<double>(k, 0.0)};
  const std::size_t corners = k <= 8 ? (std::size_t{1} << k) : 0;
  for (std::size_t c = 0; c < corners; ++c) {
    std::vector<double> x(k);
    for (std::size_t i = 0; i < k; ++i)
      x[i] = ((c >> i) & 1u) ? 0.9 : -0.9; // inside: sin'(u) > 0 there
    starts.push_back(x);
  }
  Optimum best;
  best.objective = std::numeric_limits<double>::infinity();
  for (const auto& start : starts) {
    const std::vector<double> x = search_from(start, data);
    const double f = objective(targets, x, nullptr);
    if (f < best.objective) {
      best.objective = f;
      best.coded = x;
    }
  }
  objective(targets, best.coded, &best.predicted);
  return best;
}

} // namespace dosator::validation::doe
