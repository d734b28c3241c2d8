// Running verification cases in LIGGGHTS and judging them with run_case (see liggghts_verify.hpp).
#include "dosator/verification/liggghts_verify.hpp"

#include "dosator/error.hpp"
#include "dosator/io/atomic_file.hpp"
#include "dosator/io/child_process.hpp"
#include "dosator/verification/liggghts_deck.hpp"
#include "dosator/verification/liggghts_dump.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <regex>
#include <sstream>

namespace dosator::verification {

std::filesystem::path find_liggghts(const std::string& name) {
  auto executable = [](const std::filesystem::path& p) {
    return std::filesystem::is_regular_file(p) && ::access(p.c_str(), X_OK) == 0;
  };
  if (name.find('/') != std::string::npos) {
    if (executable(name)) return name;
  } else if (const char* path = std::getenv("PATH")) {
    std::istringstream dirs(path);
    for (std::string d; std::getline(dirs, d, ':');)
      if (!d.empty() && executable(std::filesystem::path(d) / name)) return std::filesystem::path(d) / name;
  }
  throw std::runtime_error("verify --engine liggghts: '" + name +
                           "' not found (not on PATH or not executable): install the Debian package "
                           "(apt-get install liggghts, LIGGGHTS-PUBLIC 3.8.0) or give --liggghts PROGRAM");
}

std::vector<ContactTraceRow> run_liggghts_case(const ContactCase& c, const std::string& id,
                                               const std::string& tag, const LiggghtsRunOptions& options) {
  const std::filesystem::path dir = options.work / id;
  std::filesystem::create_directories(dir);
  const std::filesystem::path deck = dir / (tag + ".in"), dump = dir / (tag + ".dump"),
                              log = dir / (tag + ".log");
  const std::filesystem::path data = dir / (tag + ".data");
  const std::string text = liggghts_deck(c, {data, dump, options.limit_force});
  write_liggghts_data(data, liggghts_case_data(c));
  write_file_atomically(deck, [&](std::ostream& o) { o << text; });
  const int status = run_child(
      {options.program.string(), "-echo", "none", "-log", "none", "-in", deck.string()}, ChildOptions{log});
  if (status != 0)
    throw std::runtime_error("LIGGGHTS failed on " + id + " (" + tag + "): exit status " +
                             std::to_string(status) + ", see " + log.string());
  std::vector<ContactTraceRow> rows = liggghts_contact_rows(read_liggghts_dump(dump), c, dump);
  if (static_cast<long>(rows.size()) != liggghts_steps(c) + 1)
    throw std::runtime_error(dump.string() + ": " + std::to_string(rows.size()) + " frames, the run has " +
                             std::to_string(liggghts_steps(c) + 1) + " (see " + log.string() + ")");
  std::filesystem::remove(dump); // up to a few MB per run; the deck and the log stay
  return rows;
}

CaseRunner liggghts_runner(const Case& k, const LiggghtsRunOptions& options) {
  const double dt0 = k.c.dt;
  const std::string suffix =
      options.limit_force ? (*options.limit_force ? "-limitForce-on" : "-limitForce-off") : "";
  return [dt0, id = k.id, suffix, options](const ContactCase& c, bool) {
    const long level = std::lround(std::log2(dt0 / c.dt));
    return run_liggghts_case(c, id, "dt" + std::to_string(level) + suffix, options);
  };
}

const QuantityResult* worst_quantity(const CaseResult& r) {
  // the failing quantity furthest over its tolerance; when all pass, the one closest to it
  const QuantityResult* worst = nullptr;
  double ratio = -1;
  for (bool failing : {true, false}) {
    for (const QuantityResult& q : r.quantities) {
      if (failing == q.pass()) continue;
      const double x = std::isfinite(q.err.back()) ? q.err.back() / std::max(q.tolerance, 1e-300) : HUGE_VAL;
      if (x > ratio) ratio = x, worst = &q;
    }
    if (worst) break;
  }
  return worst;
}

namespace {
// The Luding force clamp: LIGGGHTS' `limitForce` (on by default for model luding) sets a negative F_n to 0
// when kc = 0 and f0 = 0 (normal_model_luding.h); ours never clamps (docs/conventions.md). Only a damped
// contact can pull (the spring part alone is clamped at -kc delta = 0 by the law itself).
bool luding_clamp_applies(const ContactCase& c) {
  return c.model == ContactModelKind::luding && c.luding.kc == 0 && c.luding.f0 == 0 &&
         c.luding.restitution < 1;
}

std::string failing_list(const CaseResult& r) {
  std::string s;
  for (const QuantityResult& q : r.quantities)
    if (!q.pass()) s += (s.empty() ? "" : ", ") + q.quantity;
  return s;
}

void explain(LiggghtsCaseOutcome& o, const Case& guarded, const LiggghtsRunOptions& options) {
  const ContactCase& c = guarded.c;
  if (luding_clamp_applies(c)) {
    LiggghtsRunOptions off = options;
    off.limit_force = false;
    o.evidence = run_case(guarded, nullptr, liggghts_runner(guarded, off));
    o.explanation =
        "Luding force clamp: LIGGGHTS' limitForce (default on for model luding, acts when kc = 0 and "
        "f0 = 0) cuts the attractive damping force -gamma_n v_n of the separating pair, which our law "
        "keeps (docs/conventions.md, \"Tensile normal forces\"). Evidence: the same case with "
        "`limitForce off` " +
        std::string(o.evidence->pass() ? "passes every quantity"
                                       : "still fails (" + failing_list(*o.evidence) + ")") +
        ".";
    return;
  }
  o.explanation = "not explained yet: failing " + failing_list(o.result);
  if (c.model == ContactModelKind::hertz && (c.vx != 0 || c.omega_y != 0))
    o.explanation +=
        ". The errors plateau (order ~0) rather than converge: a difference in the tangential law or its "
        "kinematics, not in the integration. Unconfirmed candidate: the lever arm of the tangential force "
        "and "
        "of the contact-point velocity (ours: the radius, docs/conventions.md; LIGGGHTS: the distance to the "
        "contact point), a relative difference of order delta/R";
}
} // namespace

LiggghtsCaseOutcome verify_case_in_liggghts(const Case& k, const LiggghtsRunOptions& options) {
  LiggghtsCaseOutcome o;
  o.k = &k;
  const LiggghtsExpressibility e = liggghts_expressibility(k.c);
  if (!e.expressible) {
    o.expressible = false;
    o.not_run_reason = e.reason;
    return o;
  }
  // A quantity that cannot be evaluated on LIGGGHTS' trajectory (e.g. "the contact did not end") is a
  // finding, not a failed run: its value becomes NaN (error not finite: fails) and the reason is kept.
  Case guarded = k;
  auto notes = std::make_shared<std::vector<std::string>>();
  for (Quantity& q : guarded.quantities)
    q.engine = [f = q.engine, name = q.name, notes](const Run& r) {
      try {
        return f(r);
      } catch (const std::runtime_error& failure) {
        notes->push_back(name + ": " + failure.what());
        return std::numeric_limits<double>::quiet_NaN();
      }
    };
  o.result = run_case(guarded, nullptr, liggghts_runner(k, options));
  o.ran = true;
  for (const std::string& n : *notes)
    if (o.quantity_notes.find(n) == std::string::npos)
      o.quantity_notes += (o.quantity_notes.empty() ? "" : "; ") + n;
  if (!o.result.pass()) explain(o, guarded, options);
  return o;
}

} // namespace dosator::verification
