// `dosator verify --engine liggghts`: the verification cases (all_cases()) that LIGGGHTS-PUBLIC can express,
// each run as a LIGGGHTS deck (liggghts_deck.hpp) on one process at every dt level, its dump read back
// (liggghts_dump.hpp) and judged by run_case with the same quantities, references and tolerances as our
// engine (verification.hpp). No tolerance is changed for LIGGGHTS: a failing case is a finding, explained
// in the report (verification/report/liggghts/).
#pragma once
#include "dosator/verification/verification.hpp"

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace dosator::verification {

struct LiggghtsRunOptions {
  std::filesystem::path program;   // the LIGGGHTS executable (resolved, see find_liggghts)
  std::filesystem::path work;      // decks and logs go to work/<case id>/
  std::optional<bool> limit_force; // unset: LIGGGHTS' default for the model
};

// `name` if it contains a '/', else the first executable `name` on PATH. std::runtime_error when there is
// none, saying to install the Debian package.
std::filesystem::path find_liggghts(const std::string& name);

// One case at its dt in LIGGGHTS: writes work/<id>/<tag>.in, runs it (no shell; output in <tag>.log),
// reads <tag>.dump back (then removes it) into rows. std::runtime_error when LIGGGHTS fails or its dump
// is not the run's (frame count, atoms).
std::vector<ContactTraceRow> run_liggghts_case(const ContactCase& c, const std::string& id,
                                               const std::string& tag, const LiggghtsRunOptions& options);

// The runner for run_case: names each run by its dt level (dt0 / 2^k -> tag "dtK").
CaseRunner liggghts_runner(const Case& k, const LiggghtsRunOptions& options);

struct LiggghtsCaseOutcome {
  const Case* k = nullptr;
  bool expressible = true, ran = false;
  std::string not_run_reason; // not expressible, or why LIGGGHTS could not run it
  CaseResult result;          // when ran
  std::optional<CaseResult>
      evidence;               // a rerun with one setting changed (limitForce off), when a failure has one
  std::string explanation;    // for a failing case: its cause and the evidence
  std::string quantity_notes; // quantities that could not be evaluated on the trajectory, and why
  bool pass() const { return ran && result.pass(); }
};

// Judges one case in LIGGGHTS (with its evidence run when it fails).
LiggghtsCaseOutcome verify_case_in_liggghts(const Case& k, const LiggghtsRunOptions& options);

// The worst quantity of a result: the largest ratio of the finest-dt error to its tolerance.
const QuantityResult* worst_quantity(const CaseResult& r);

// Writes DIR/README.md and DIR/cases.csv for the outcomes. `liggghts_version` goes into the header.
void write_liggghts_report(const std::filesystem::path& dir, const std::vector<LiggghtsCaseOutcome>& outcomes,
                           const std::string& liggghts_version, double seconds);

struct LiggghtsVerifyRequest {
  std::string program = "liggghts";
  std::string cases;            // ECMAScript regex searched in the case id; empty: every case
  std::filesystem::path report; // empty: no report files, the summary on stdout only
  std::filesystem::path work;   // empty: a fresh temporary folder, removed at the end
};

// The subcommand: 0 when every expressible selected case ran (pass or fail is in the report), 1 when
// LIGGGHTS could not run (missing, or a run failed), InputError for a bad pattern or work folder.
int verify_with_liggghts(const LiggghtsVerifyRequest& request);

} // namespace dosator::verification
