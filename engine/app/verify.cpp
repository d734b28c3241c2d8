// dosator verify: the verification gate (engine against analytic references) and its report; built only
// with the verification library (DOSATOR_HAVE_VERIFY).
#ifdef DOSATOR_HAVE_VERIFY
#include "subcommand.hpp"

#include "dosator/verification/verification.hpp"

#include <CLI/CLI.hpp>

#include <memory>
#include <string>

namespace dosator::app {

Subcommand add_verify(CLI::App& app) {
  auto report_dir = std::make_shared<std::string>();
  CLI::App* verify = app.add_subcommand(
      "verify", "Run the verification gate (engine vs analytic references) and write its report");
  verify->add_option("--report", *report_dir, "directory for README.md, CSV traces and PNG plots")
      ->required();
  return {verify, [report_dir] { return verification::write_verification_report(*report_dir); }};
}

} // namespace dosator::app
#endif
