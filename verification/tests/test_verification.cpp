// The gate: every case of the shared table (src/cases.cpp), engine path vs analytic/, with the
// method-derived tolerances of verification.hpp.
#include "dosator/verification/verification.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <sstream>

namespace {
std::string errs(const dosator::verification::QuantityResult& q) {
  std::ostringstream o;
  for (double e : q.err) o << e << ' ';
  return o.str();
}
} // namespace

namespace dv = dosator::verification;

class Gate : public ::testing::TestWithParam<dv::Case> {};

TEST_P(Gate, EngineMatchesReference) {
  const dv::CaseResult r = dv::run_case(GetParam());
  for (const dv::QuantityResult& q : r.quantities) {
    SCOPED_TRACE(q.quantity);
    if (q.open) { // reported as OPEN in the report and the log; see open_quantities()
      std::cout << "[ OPEN ] " << r.id << " / " << q.quantity << ": error at the finest dt " << q.err.back()
                << ", order " << q.order << " (" << q.open_reason << ")\n";
      continue;
    }
    EXPECT_TRUE(q.error_ok) << q.quantity << ": error at the finest dt " << q.err.back() << " > tolerance " << q.tolerance
                            << " (errors " << errs(q) << "; reference "
                            << q.reference << " [" << q.reference_source << "], engine " << q.engine << ")";
    EXPECT_TRUE(q.order_ok) << q.quantity << ": observed order " << q.order << " outside " << q.band << " (errors " << errs(q) << ")";
  }
}

INSTANTIATE_TEST_SUITE_P(Cases, Gate, ::testing::ValuesIn(dv::all_cases()),
                         [](const ::testing::TestParamInfo<dv::Case>& i) { return i.param.id; });

// Known pathology, characterised: with the LIGGGHTS reset the mean sliding force lies between mu_d and
// mu_s F_C and depends on dt; the hold variant sits at mu_d F_C for every dt.
TEST(SlidingStudy, LigggghtsDependsOnDtHoldDoesNot) {
  const auto s = dv::sliding_dt_study();
  ASSERT_EQ(s.size(), 2u);
  const dv::SlidingStudy& lig = s[0];
  const dv::SlidingStudy& hold = s[1];
  for (int l = 0; l < 3; ++l) {
    EXPECT_GE(lig.mean_ft[l], 1.0 - 1e-9);
    EXPECT_LE(lig.mean_ft[l], lig.mu_s_over_mu_d + 1e-9);
    EXPECT_NEAR(hold.mean_ft[l], 1.0, 1e-9);
  }
  EXPECT_GT(std::fabs(lig.mean_ft[2] - lig.mean_ft[0]), 1e-2) << "the LIGGGHTS sliding force should depend on dt";
}
