// Label `peer`: three verification cases run in LIGGGHTS-PUBLIC (the Debian package liggghts on PATH) must
// run, and their verdicts must be those the committed report states (report/liggghts/cases.csv): a case
// that passes there must pass, a failure documented there must still fail the same way.
#include "dosator/verification/liggghts_verify.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <string>

namespace dv = dosator::verification;

namespace {
// the verdict column of `id` in the committed report
std::string committed_verdict(const std::string& id) {
  std::ifstream in(DOSATOR_LIGGGHTS_REPORT_CSV);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(id + ",", 0) == 0) {
      const auto a = line.find("\",") + 2; // after the quoted group
      return line.substr(a, line.find(',', a) - a);
    }
  return "missing from " + std::string(DOSATOR_LIGGGHTS_REPORT_CSV);
}

void check(const std::string& id) {
  dv::LiggghtsRunOptions o;
  o.program = dv::find_liggghts("liggghts"); // throws (test fails) when the package is missing
  o.work = std::filesystem::path(::testing::TempDir()) / "dosator-liggghts-peer";
  for (const dv::Case& k : dv::all_cases()) {
    if (k.id != id) continue;
    const dv::LiggghtsCaseOutcome r = dv::verify_case_in_liggghts(k, o);
    ASSERT_TRUE(r.ran) << id << ": " << r.not_run_reason;
    EXPECT_EQ(r.pass() ? "pass" : "fail", committed_verdict(id)) << id << ": " << r.explanation;
    return;
  }
  FAIL() << "no case " << id;
}
} // namespace

TEST(LiggghtsPeer, HertzBounceWall) {
  check("hertz_bounce_wall");
}
TEST(LiggghtsPeer, LudingDampedWall) {
  check("luding_damped_wall");
}
TEST(LiggghtsPeer, LudingBounceChi2Free) {
  check("luding_bounce_chi2_free");
}
