// dosator validate: a validation suite of Table 4 (validation/README.md), run by dosator_validation.
#include "subcommand.hpp"

#include "console.hpp"
#include "dosator/error.hpp"
#include "dosator/io/paths.hpp"
#include "dosator/validation/validation.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <string>

#ifndef DOSATOR_VALIDATION_DIR
#define DOSATOR_VALIDATION_DIR "validation"
#endif

namespace dosator::app {

namespace {

struct ValidateArguments {
  validation::ValidateOptions options;
  std::string runs, manifest, validation_dir, work, report;
  double rel_tol = -1, abs_tol = -1; // < 0: not given
};

int run_validate(ValidateArguments a) {
  validation::ValidateOptions& vo = a.options;
  if (vo.suite.empty() && a.manifest.empty())
    throw InputError("validate: give --suite NAME or --manifest FILE");
  if (!a.runs.empty()) vo.runs = validation::parse_run_list(a.runs);
  if (!a.manifest.empty()) {
    check_files({{"--manifest", a.manifest}}, {});
    vo.manifest = a.manifest;
  }
  if (!a.validation_dir.empty()) vo.validation_dir = a.validation_dir;
  if (!a.work.empty()) vo.work = a.work;
  if (!a.report.empty()) vo.report = a.report;
  if (a.rel_tol >= 0 || a.abs_tol >= 0)
    vo.tolerance = validation::Tolerance{std::max(0.0, a.rel_tol), std::max(0.0, a.abs_tol)};
  return validation::run_validation(vo);
}

} // namespace

Subcommand add_validate(CLI::App& app) {
  auto a = std::make_shared<ValidateArguments>();
  validation::ValidateOptions& vo = a->options;
  vo.validation_dir = DOSATOR_VALIDATION_DIR;
  CLI::App* validate =
      app.add_subcommand("validate", "Run a validation suite of Table 4 (validation/README.md): compare with "
                                     "references or write the report");
  validate->add_option("--suite", vo.suite,
                       "suite name: validation/runs/<suite>/suite.toml (ci, ci-hertz, full)");
  validate->add_option("--manifest", a->manifest, "a suite manifest file instead of --suite");
  validate->add_option("--runs", a->runs, "Table 4 runs, e.g. 1,8 or 1-4 (default: all)");
  validate->add_option("--model", vo.model, "luding, hertz or all (default all)");
  validate->add_option("--jobs", vo.jobs, "runs at once, each a separate dosator process (default 1)")
      ->check(CLI::Range(1, 4096));
  validate->add_option("--threads", vo.threads, "OpenMP threads per job (default or 0: cores / jobs)")
      ->check(CLI::Validator(check_threads, "INT>=0"));
  validate->add_option("--work", a->work,
                       "folder for beds, traces and logs (default out/validation/<suite>)");
  validate->add_option("--report", a->report, "report folder (default validation/report)");
  validate->add_option("--validation-dir", a->validation_dir,
                       "the repository's validation/ folder (default: the source tree's)");
  validate->add_option("--set", vo.sets,
                       "override a key of every dose run, e.g. --set luding.k1=110 (repeatable)");
  validate->add_option("--rel-tol", a->rel_tol,
                       "relative tolerance per sample (default: the manifest's, 0 = bitwise)");
  validate->add_option("--abs-tol", a->abs_tol, "absolute tolerance per sample (default: the manifest's)");
  validate->add_flag("--update-reference", vo.update_reference,
                     "rewrite the references deliberately and print what changed");
  validate->add_flag("--write-report", vo.write_report,
                     "write the Table 4 report also for a suite with references");
  validate->add_flag("--reuse", vo.reuse,
                     "reuse beds and finished traces in the work folder (resume interrupted runs)");
  validate->add_flag("--fresh", vo.fresh, "recreate every bed and trace (overrides the manifest's reuse)");
  validate->add_flag("--dry-run", vo.dry_run, "print the commands and the cost estimate, run nothing");
  validate
      ->add_option("--rate", vo.rate,
                   "particle-steps/s per thread the plan's times assume (default: run 8 at thesis scale on "
                   "the development machine, 1.38e7)")
      ->check(CLI::Validator(
          [](const std::string& v) {
            char* end = nullptr;
            const double x = std::strtod(v.c_str(), &end);
            return end != v.c_str() && *end == '\0' && std::isfinite(x) && x > 0.0
                       ? std::string{}
                       : "must be a number of particle-steps/s per thread > 0, got '" + v + "'";
          },
          "RATE > 0"));
  validate->add_flag("--verbose", vo.verbose, "list every dataset in comparisons");
  validate
      ->add_option("--ensemble", vo.ensemble,
                   "ensemble consistency test: N members per engine (distinct bed seeds) against --against")
      ->check(CLI::Range(2, 1000));
  validate->add_option("--against", vo.against, "the other dosator program of an --ensemble test")
      ->check(CLI::ExistingFile);
  validate
      ->add_option("--alpha", vo.alpha, "family-wise false-alarm rate of an --ensemble test (default 0.01)")
      ->check(CLI::Range(1e-6, 0.5));
  return {validate, [a] { return run_validate(*a); }};
}

} // namespace dosator::app
