// `dosator validate --ensemble N --against OLD`: the ensemble consistency test of a suite's runs (private to
// dosator_validation; statistics in ensemble.hpp, usage in validation/README.md "Ensemble test").
#pragma once
#include "dosator/validation/suite.hpp"
#include "dosator/validation/validate.hpp"

#include <filesystem>
#include <vector>

namespace dosator::validation {

struct EnsembleSettings {
  std::filesystem::path work, program; // this engine; the other is ValidateOptions::against
  int threads = 1;
  bool reuse = true;
};

// Runs N members of every selected run with both engines (member k: every bed with seed = 1000 + k), tests
// the final mass and the mass at the bottom of the dip run by run (mean and spread, Bonferroni over all
// tests), prints the table and writes <work>/ensemble/report.md. Returns 0 consistent, 1 not (or a task
// failed), 130 interrupted.
int run_ensemble(const Suite& suite, const std::vector<RunEntry>& runs, const ValidateOptions& o,
                 const EnsembleSettings& s);

} // namespace dosator::validation
