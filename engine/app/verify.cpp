// dosator verify: the verification gate (engine against analytic references) and its report; with
// --engine liggghts the same cases, quantities and tolerances applied to LIGGGHTS-PUBLIC (issue 19, item 4).
// Built only with the verification library (DOSATOR_HAVE_VERIFY).
#ifdef DOSATOR_HAVE_VERIFY
#include "subcommand.hpp"

#include "dosator/error.hpp"
#include "dosator/verification/liggghts_verify.hpp"
#include "dosator/verification/verification.hpp"

#include <CLI/CLI.hpp>

#include <memory>
#include <string>

namespace dosator::app {

namespace {
struct VerifyOptions {
  std::string engine = "dosator";
  std::string report;
  verification::LiggghtsVerifyRequest liggghts;
};

int run_verify(const VerifyOptions& o) {
  if (o.engine == "liggghts") {
    verification::LiggghtsVerifyRequest r = o.liggghts;
    r.report = o.report;
    return verification::verify_with_liggghts(r);
  }
  if (o.report.empty()) throw InputError("verify: --report DIR is required with --engine dosator");
  if (!o.liggghts.cases.empty() || !o.liggghts.work.empty())
    throw InputError("verify: --cases and --work apply to --engine liggghts only");
  return verification::write_verification_report(o.report);
}
} // namespace

Subcommand add_verify(CLI::App& app) {
  auto o = std::make_shared<VerifyOptions>();
  CLI::App* verify = app.add_subcommand(
      "verify", "Run the verification gate (engine vs analytic references) and write its report; "
                "--engine liggghts judges LIGGGHTS-PUBLIC by the same cases and tolerances");
  verify->add_option("--engine", o->engine, "dosator (default) or liggghts")
      ->check(CLI::IsMember({"dosator", "liggghts"}));
  verify->add_option(
      "--report", o->report,
      "directory for the report (dosator: README.md, CSV traces, PNG plots, required; liggghts: "
      "README.md and cases.csv)");
  verify->add_option("--cases", o->liggghts.cases,
                     "liggghts: only the case ids this regular expression finds");
  verify->add_option("--work", o->liggghts.work,
                     "liggghts: folder for the decks and logs (default: a temporary folder, removed)");
  verify->add_option("--liggghts", o->liggghts.program,
                     "liggghts: the LIGGGHTS program (default: liggghts on PATH)");
  return {verify, [o] { return run_verify(*o); }};
}

} // namespace dosator::app
#endif
