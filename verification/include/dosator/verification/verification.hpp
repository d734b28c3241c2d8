// Verification gate: the engine's own path (run_contact_case -> Simulation, kernels, walls, integrator)
// against the independent references of analytic/ (closed forms and the CVODE solver).
//
// Tolerances come from the method. Every case runs the engine at dt0/2^k, k = 0..levels-1 (the same output
// times). For each quantity q with error E_k = |q_k - q_ref| / scale:
//   * observed order p (least-squares slope of -log2 E_k over k) must lie in the band expected (the OrderBand
//     constants below: smooth undamped [1.7, 2.3]; damping terms with the half-step velocity [0.8, 2.3];
//     Hertz damping >= 0.5; contact start/end inside a step, Luding branch switches, stick/slip events >= 0.8);
//   * the error at the finest dt must not exceed the envelope max_k E_k 2^(-p_lo (levels-1-k)) that the
//     lowest acceptable order predicts from the coarser runs, plus the reference floor (CVODE rtol 1e-10:
//     1e-8 of the scale). A bug that moves the limit (a wrong R_eff, a flipped sign) leaves E_k ~ constant
//     and fails both;
//   * where a published code's tolerance exists (Kratos: Chung & Ooi test 1 3e-3, test 3 1e-3 on e) the
//     tolerance is the smaller of the two.
#pragma once
#include "dosator/analytic/analytic.hpp"
#include "dosator/process/contact_runner.hpp"

#include <filesystem>
#include <functional>
#include <limits>
#include <string>
#include <vector>

namespace dosator::verification {

struct OrderBand {
  double lo, hi;
  std::string_view name;
};
inline constexpr OrderBand smooth{1.7, 2.3, "smooth (2)"};
// A symmetric (time-reversible) scheme gives odd error terms that cancel in an elastic restitution.
inline constexpr OrderBand reversible{1.7, std::numeric_limits<double>::infinity(), "reversible (>=2)"};
// Damping with the half-step velocity: O(dt) lag; contact events on top, so "at least 1".
inline constexpr OrderBand damped{0.8, 2.3, "damping (1-2)"};
// Hertz damping gamma_n ~ delta^(1/4): not Lipschitz at delta = 0 (contact start/end), so the O(dt) of
// the half-step lag is degraded there (the measured orders: verification/README.md); asserted >= 0.5.
inline constexpr OrderBand hertz_damped{0.5, 2.3, "Hertz damping (>=0.5)"};
inline constexpr OrderBand event{0.8, std::numeric_limits<double>::infinity(), "event (>=0.8)"};
inline constexpr OrderBand exact{0.0, std::numeric_limits<double>::infinity(), "exact (round-off)"};

// One engine run at one dt, with everything a quantity needs.
// dt levels: dt0, dt0/2, ..., dt0/64
inline constexpr int levels = 7;

struct Run {
  const ContactCase& c;                  // the case at this dt (output_every = 1)
  const std::vector<ContactTraceRow>& rows; // every step
  long stride;                           // rows[k * stride] is at the time of reference sample k
  const analytic::Trace& ref;            // CVODE reference (samples on the common output times)
};

struct Quantity {
  std::string name;
  std::function<double(const Run&)> engine;                                       // engine value
  std::function<double(const ContactCase&, const analytic::Trace&)> reference;    // reference value
  std::function<double(const ContactCase&, const analytic::Trace&)> scale;        // error = |e - r| / scale
  OrderBand band = smooth;
  double cap = std::numeric_limits<double>::infinity(); // published tolerance (relative), if any
  std::string reference_source;                         // "closed form ...", "CVODE", ...
  bool trace_error = false; // engine() returns the error itself (reference 0, scale 1)
  // Benchmark quantities (Chung & Ooi): judged by the published standard alone, error at the finest dt
  // <= cap (no order fit: their errors are at the 1e-6..1e-4 level, dominated by where contact start and
  // stick/slip fall inside a step, far below any published tolerance).
  bool benchmark_standard = false;
  // A priori bound on the relative error at a case's dt (e.g. an event detected one step late moves a
  // sampled extremum by at most |dq/dt| dt). When set, every level must satisfy err_k <= bound_k + floor.
  std::function<double(const ContactCase&)> step_bound;
};

// Quantities whose engine-reference difference is not yet understood: reported as OPEN (not hidden), left
// out of the pass/fail of the gate until resolved. Each entry names its reason; see verification/README.md.
struct OpenQuantity {
  std::string case_id, quantity, reason;
};
const std::vector<OpenQuantity>& open_quantities();

struct Case {
  std::string id;      // unique, [a-z0-9_]
  std::string group;   // "normal", "tangential", "free pair", "Chung & Ooi 1" ...
  std::string title;   // what it checks
  ContactCase c;       // dt = dt0 (coarsest), output_every = sample interval in steps at dt0
  std::vector<Quantity> quantities;
  std::string plot;    // "" | "normal" | "tangential": traces written for the report
  bool force_dt = true; // convergence studies deliberately start coarse
};

// Characterisation (not a pass/fail of accuracy): mean tangential force in sustained sliding.
struct SlidingStudy {
  std::string id, variant;
  double dt[3];
  double mean_ft[3];      // engine, over the sliding window, / (mu_d F_C)
  double reference_mean;  // CVODE over the same samples, / (mu_d F_C)
  double mu_s_over_mu_d;
};

struct QuantityResult {
  std::string case_id, group, quantity, reference_source, band;
  double reference = 0, engine = 0; // at the finest dt
  std::vector<double> err;          // relative errors at dt0, dt0/2, ... dt0/2^(levels-1)
  double order = 0;                 // least-squares slope of -log2(err) per halving (NaN: at the floor)
  double tolerance = 0;
  bool order_ok = true, error_ok = true;
  bool open = false;        // listed in open_quantities(): reported, not gated
  std::string open_reason;
  bool pass() const { return open || (order_ok && error_ok); }
};

struct CaseResult {
  std::string id, group, title;
  std::vector<QuantityResult> quantities;
  double seconds = 0;
  bool pass() const;
};

std::vector<Case> all_cases();
// What produces a case's every-step rows at one dt: by default our engine (run_contact_case); another
// engine (LIGGGHTS, verification/src/liggghts_verify.cpp) is judged by the same quantities and tolerances.
using CaseRunner = std::function<std::vector<ContactTraceRow>(const ContactCase&, bool force_dt)>;
// Runs one case at dt0 ... dt0/2^(levels-1) against its reference. When `trace_dir` is set and the case has
// a plot kind, the finest trace and the reference are written there as CSV. An empty `runner` is the engine.
CaseResult run_case(const Case& k, const std::filesystem::path* trace_dir = nullptr, const CaseRunner& runner = {});
// Luding sustained sliding, liggghts vs hold, at dt, dt/2, dt/4.
std::vector<SlidingStudy> sliding_dt_study();

// Writes DIR/README.md (table of every case and quantity, the sliding study) and DIR/*.csv, then the
// PNGs through /usr/bin/python3 verification/scripts/plot_verification.py. Returns 0 if all pass.
int write_verification_report(const std::filesystem::path& dir);

} // namespace dosator::verification
