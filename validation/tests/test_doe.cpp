// Two-level designs against textbook results (Montgomery, Design and Analysis of Experiments, 8th ed.: Tables
// 6.x, 8.x) and effects, models and optima on responses whose answer is known in closed form.
#include "dosator/validation/doe.hpp"

#include "dosator/error.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>

namespace dosator::validation::doe {
namespace {

std::vector<double> respond(const Design& d, const std::function<double(const std::vector<double>&)>& f) {
  std::vector<double> y;
  for (const auto& p : d.points)
    y.push_back(f(std::vector<double>(p.begin(), p.end())));
  return y;
}

// Sum over the factorial points of the product of two term columns: 0 for distinct estimable terms.
int column_dot(const Design& d, Term a, Term b) {
  int s = 0;
  for (int r = 0; r < d.factorial_points(); ++r)
    s += term_sign(d.points[static_cast<std::size_t>(r)], a) *
         term_sign(d.points[static_cast<std::size_t>(r)], b);
  return s;
}

TEST(Designs, FullFactorialIsOrthogonalAndBalanced) {
  const Design d = full_factorial(3, 2);
  ASSERT_EQ(d.points.size(), 10u);
  EXPECT_EQ(d.factorial_points(), 8);
  EXPECT_EQ(d.points[0], (std::vector<int>{-1, -1, -1})); // standard order: A fastest
  EXPECT_EQ(d.points[1], (std::vector<int>{1, -1, -1}));
  EXPECT_EQ(d.points[6], (std::vector<int>{-1, 1, 1}));
  EXPECT_EQ(d.points[9], (std::vector<int>{0, 0, 0}));
  for (Term a = 1; a < 8; ++a) {
    EXPECT_EQ(column_dot(d, a, 0), 0) << term_name(a) << " is balanced";
    for (Term b = a + 1; b < 8; ++b)
      EXPECT_EQ(column_dot(d, a, b), 0) << term_name(a) << "." << term_name(b);
  }
  EXPECT_EQ(d.resolution, 0);
  EXPECT_TRUE(alias_structure(d).empty());
}

TEST(Designs, HalfFractionOfFourFactorsIsResolutionFour) {
  // Montgomery Sec. 8.2: 2^(4-1) with D = ABC, I = ABCD; A = BCD, AB = CD.
  const Design d = fractional_factorial(4, {"D=ABC"});
  ASSERT_EQ(d.points.size(), 8u);
  for (const auto& p : d.points)
    EXPECT_EQ(p[3], p[0] * p[1] * p[2]);
  ASSERT_EQ(d.defining_relation.size(), 1u);
  EXPECT_EQ(term_name(d.defining_relation[0].first), "ABCD");
  EXPECT_EQ(d.resolution, 4);
  EXPECT_EQ(resolution_name(d.resolution), "IV");
  const auto lines = alias_structure(d);
  EXPECT_EQ(lines.front(), "I = ABCD");
  EXPECT_NE(std::find(lines.begin(), lines.end(), "A = BCD"), lines.end());
  EXPECT_NE(std::find(lines.begin(), lines.end(), "AB = CD"), lines.end());
  EXPECT_EQ(column_dot(d, parse_term("AB", 4), parse_term("CD", 4)), 8); // aliased: identical columns
}

TEST(Designs, QuarterFractionOfFiveFactorsHasTheTextbookRelation) {
  // Montgomery Example 8.4: 2^(5-2) with D = AB, E = AC: I = ABD = ACE = BCDE, resolution III.
  const Design d = fractional_factorial(5, {"D=AB", "E=AC"});
  ASSERT_EQ(d.points.size(), 8u);
  std::vector<std::string> words;
  for (const auto& [w, s] : d.defining_relation) {
    EXPECT_EQ(s, 1);
    words.push_back(term_name(w));
  }
  EXPECT_EQ(words, (std::vector<std::string>{"ABD", "ACE", "BCDE"}));
  EXPECT_EQ(d.resolution, 3);
}

TEST(Designs, SignedGeneratorsAndResolutionFiveAndSeven) {
  const Design v = fractional_factorial(5, {"E=-ABCD"}); // the other half of the 2^(5-1)_V
  EXPECT_EQ(v.resolution, 5);
  EXPECT_EQ(v.defining_relation[0].second, -1);
  for (const auto& p : v.points)
    EXPECT_EQ(p[4], -p[0] * p[1] * p[2] * p[3]);
  // 2^(7-4)_III, the saturated design: 15 words (I and 2^4 - 1 products), every main effect aliased with
  // two-factor interactions.
  const Design iii = fractional_factorial(7, {"D=AB", "E=AC", "F=BC", "G=ABC"});
  EXPECT_EQ(iii.points.size(), 8u);
  EXPECT_EQ(iii.defining_relation.size(), 15u);
  EXPECT_EQ(iii.resolution, 3);
}

TEST(Designs, BadGeneratorsAreRefusedByName) {
  const auto message = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_NE(message([] { fractional_factorial(4, {"A=BCD"}); }).find("generated factors are the last 1"),
            std::string::npos);
  EXPECT_NE(message([] {
              fractional_factorial(5, {"D=AB", "D=AC"});
            }).find("a second time"),
            std::string::npos);
  EXPECT_NE(message([] {
              fractional_factorial(5, {"D=AB", "E=AD"});
            }).find("generated factor"),
            std::string::npos);
  EXPECT_NE(message([] { fractional_factorial(4, {"D=AX"}); }).find("'X' is not a factor letter"),
            std::string::npos);
  EXPECT_NE(message([] { fractional_factorial(4, {"D=A"}); }).find("at least two"), std::string::npos);
  EXPECT_NE(message([] { fractional_factorial(4, {}); }).find("needs 1 to 3 generators"), std::string::npos);
}

TEST(Effects, FullFactorialRecoversAnAnalyticResponse) {
  // y = 10 + 3A - 2B + 1.5AB + 0.5ABC in coded units: effect = 2 x coefficient (a step of 2 from low to
  // high).
  const Design d = full_factorial(3, 1);
  const auto y = respond(d, [](const auto& x) {
    return 10 + 3 * x[0] - 2 * x[1] + 1.5 * x[0] * x[1] + 0.5 * x[0] * x[1] * x[2];
  });
  const auto e = effects(d, y, 3);
  ASSERT_EQ(e.size(), 7u);
  std::map<std::string, double> by_name;
  for (const auto& x : e)
    by_name[term_name(x.term)] = x.effect;
  EXPECT_NEAR(by_name["A"], 6.0, 1e-12);
  EXPECT_NEAR(by_name["B"], -4.0, 1e-12);
  EXPECT_NEAR(by_name["C"], 0.0, 1e-12);
  EXPECT_NEAR(by_name["AB"], 3.0, 1e-12);
  EXPECT_NEAR(by_name["AC"], 0.0, 1e-12);
  EXPECT_NEAR(by_name["ABC"], 1.0, 1e-12);
}

TEST(Effects, FractionalDesignConfoundsAliases) {
  // In the 2^(4-1)_IV with I = ABCD, the estimate of A is A + BCD: 2 (3 + 2) = 10; AB estimates AB + CD.
  const Design d = fractional_factorial(4, {"D=ABC"});
  const auto y =
      respond(d, [](const auto& x) { return 5 + 3 * x[0] + 2 * x[1] * x[2] * x[3] + 0.25 * x[2] * x[3]; });
  const auto e = effects(d, y, 2);
  ASSERT_EQ(e.size(), 7u); // 4 main effects + 3 alias sets of two-factor interactions (AB=CD, AC=BD, AD=BC)
  EXPECT_EQ(term_name(e[0].term), "A");
  EXPECT_NEAR(e[0].effect, 10.0, 1e-12);
  EXPECT_EQ(term_name(e[4].term), "AB");
  EXPECT_NEAR(e[4].effect, 0.5, 1e-12);
}

TEST(Models, LeastSquaresEqualsEquation31OnAnOrthogonalDesign) {
  const Design d = full_factorial(3);
  const auto y =
      respond(d, [](const auto& x) { return 807.6 + 12 * x[0] - 7 * x[1] + 3 * x[0] * x[1] + 0.1 * x[2]; });
  const auto e = effects(d, y, 2);
  std::vector<Term> terms;
  for (const auto& x : e)
    terms.push_back(x.term);
  const Model ls = fit(d, y, terms);
  const Model eq31 = model_from_effects(d, y, e);
  ASSERT_EQ(ls.terms, eq31.terms);
  for (std::size_t t = 0; t < ls.terms.size(); ++t)
    EXPECT_NEAR(ls.coefficients[t], eq31.coefficients[t], 1e-10);
  EXPECT_NEAR(ls.coefficients[0], 807.6, 1e-10);
  EXPECT_NEAR(ls.r_squared, 1.0, 1e-12);
  EXPECT_EQ(ls.residual_dof, 8 - 7);
  EXPECT_NEAR(ls.predict({0.5, -0.5, 0.0}), 807.6 + 6 + 3.5 - 0.75, 1e-10);
}

TEST(Models, CentrePointsExposeCurvatureInTheResiduals) {
  // y = 1 + A + A^2: the factorial points see 2 + A; the centre points 1. The linear fit leaves residuals of
  // -0.8 at the centre and +0.2 at the corners (least squares of a constant offset over 4 + 1 points).
  const Design d = full_factorial(2, 1);
  const auto y = respond(d, [](const auto& x) { return 1 + x[0] + x[0] * x[0]; });
  const Model m = fit(d, y, {parse_term("A", 2), parse_term("B", 2)});
  EXPECT_NEAR(m.coefficients[0], 1.8, 1e-12);
  EXPECT_NEAR(m.residuals[4], -0.8, 1e-12);
  EXPECT_NEAR(m.residuals[0], 0.2, 1e-12);
  EXPECT_LT(m.r_squared, 1.0);
}

TEST(Models, AliasedTermsAreRefused) {
  const Design d = fractional_factorial(4, {"D=ABC"});
  const std::vector<double> y(8, 1.0);
  EXPECT_THROW(fit(d, y, {parse_term("A", 4), parse_term("BCD", 4)}), InputError);
  EXPECT_THROW(fit(full_factorial(1), {1.0, 2.0}, {1u, 1u}), InputError);
}

TEST(Optimise, MeetsTwoTargetsAtTheAnalyticSolution) {
  // y1 = 800 + 40 A - 20 B -> 810 and y2 = 5 + A + B -> 5.5: 40 A - 20 B = 10, A + B = 0.5: A = 1/3, B = 1/6.
  const Design d = full_factorial(2);
  const Model m1 = fit(d, respond(d, [](const auto& x) { return 800 + 40 * x[0] - 20 * x[1]; }), {1u, 2u});
  const Model m2 = fit(d, respond(d, [](const auto& x) { return 5 + x[0] + x[1]; }), {1u, 2u});
  const Optimum o = optimise({{&m1, 810.0, 1.0}, {&m2, 5.5, 1.0}}, 2);
  EXPECT_NEAR(o.coded[0], 1.0 / 3.0, 1e-6);
  EXPECT_NEAR(o.coded[1], 1.0 / 6.0, 1e-6);
  EXPECT_NEAR(o.predicted[0], 810.0, 1e-4);
  EXPECT_LT(o.objective, 1e-12);
}

TEST(Optimise, StaysWithinTheLevels) {
  // A target beyond the high level: the best setting is the bound, and the objective says what is missed.
  const Design d = full_factorial(1);
  const Model m = fit(d, respond(d, [](const auto& x) { return 800 + 40 * x[0]; }), {1u});
  const Optimum o = optimise({{&m, 900.0, 1.0}}, 1);
  EXPECT_NEAR(o.coded[0], 1.0, 1e-6);
  EXPECT_NEAR(o.objective, std::pow(60.0 / 900.0, 2), 1e-8);
}

TEST(Designs, OneFactorAtATimeVariesEachFactorAroundTheCentre) {
  const Design d = one_factor_at_a_time(3);
  ASSERT_EQ(d.points.size(), 7u);
  EXPECT_EQ(d.points[3], (std::vector<int>{0, -1, 0}));
  EXPECT_EQ(d.points[4], (std::vector<int>{0, 1, 0}));
  const auto y = respond(d, [](const auto& x) { return 2 + x[0] - 3 * x[1] + 0.5 * x[2]; });
  const auto e = effects(d, y, 2);
  ASSERT_EQ(e.size(), 3u);
  EXPECT_NEAR(e[1].effect, -6.0, 1e-12);
}

} // namespace
} // namespace dosator::validation::doe
