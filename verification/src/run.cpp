// Running a case at dt0, dt0/2, dt0/4 and judging each quantity (see verification.hpp).
#include "dosator/verification/verification.hpp"

#include "dosator/io/atomic_file.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <limits>

namespace dosator::verification {

namespace {
constexpr double nan = std::numeric_limits<double>::quiet_NaN();
// CVODE runs at rtol 1e-10 (analytic/ shows ~1e-9 relative on its closed forms): below 1e-8 of the
// scale an engine error is indistinguishable from the reference's own.
constexpr double reference_floor = 1e-8;

void write_rows(std::ostream& o, const Run& r) {
  o << "t,delta_n,f_n,v_z,delta_t,f_t,v_x,omega_y,ref_delta_n,ref_f_n,ref_v_z,ref_delta_t,ref_f_t,ref_v_x,"
       "ref_omega_y\n";
  o << std::setprecision(10);
  // engine at every step (for the hysteresis branches), reference where it has samples
  const std::size_t ns = r.ref.samples.size();
  const long every = r.stride * std::max<long>(1, static_cast<long>(r.rows.size()) / (r.stride * 1000));
  for (std::size_t k = 0; k < r.rows.size(); k += static_cast<std::size_t>(every)) {
    const ContactTraceRow& e = r.rows[k];
    o << e.t << ',' << e.delta_n << ',' << e.f_n << ',' << e.v_z << ',' << e.delta_t << ',' << e.f_t << ','
      << e.v_x << ',' << e.omega_y;
    const std::size_t s = k / static_cast<std::size_t>(r.stride);
    if (k % static_cast<std::size_t>(r.stride) == 0 && s < ns) {
      const analytic::Sample& q = r.ref.samples[s];
      o << ',' << q.delta_n << ',' << q.f_n << ',' << q.v_z << ',' << q.delta_t << ',' << q.f_t << ','
        << q.v_x << ',' << q.omega_y << '\n';
    } else {
      o << ",,,,,,,\n";
    }
  }
}

void write_csv(const std::filesystem::path& file, const Run& r) {
  write_file_atomically(file, [&](std::ostream& o) { write_rows(o, r); });
}
} // namespace

const std::vector<OpenQuantity>& open_quantities() {
  // Resolved (verification/README.md, "Resolved open quantities"): the Luding damped contact time, the
  // Hertz cohesion restitution on the wall and luding_jump_hold_fixed. None is open at present.
  static const std::vector<OpenQuantity> list = {};
  return list;
}

bool CaseResult::pass() const {
  return std::all_of(quantities.begin(), quantities.end(), [](const QuantityResult& q) { return q.pass(); });
}

CaseResult run_case(const Case& k, const std::filesystem::path* trace_dir, const CaseRunner& runner) {
  const auto t0 = std::chrono::steady_clock::now();
  CaseResult out{k.id, k.group, k.title, {}, 0.0};
  const analytic::Trace ref = analytic::solve_contact(k.c);
  const int L = levels;
  std::vector<std::vector<double>> values(k.quantities.size(), std::vector<double>(L, nan));
  for (int level = 0; level < L; ++level) {
    ContactCase c = k.c;
    const long f = 1L << level;
    c.dt = k.c.dt / static_cast<double>(f);
    c.output_every = 1;
    const std::vector<ContactTraceRow> rows = runner ? runner(c, k.force_dt) : run_contact_case(c, k.force_dt).rows;
    const Run run{c, rows, k.c.output_every * f, ref};
    for (std::size_t q = 0; q < k.quantities.size(); ++q)
      values[q][level] = k.quantities[q].engine(run);
    if (level == L - 1 && trace_dir && !k.plot.empty()) write_csv(*trace_dir / (k.id + ".csv"), run);
  }
  for (std::size_t q = 0; q < k.quantities.size(); ++q) {
    const Quantity& Q = k.quantities[q];
    QuantityResult r;
    r.case_id = k.id;
    r.group = k.group;
    r.quantity = Q.name;
    r.reference_source = Q.reference_source;
    r.band = std::string(Q.band.name);
    const double refv = Q.trace_error ? 0.0 : Q.reference(k.c, ref);
    const double scale = Q.trace_error ? 1.0 : (Q.scale ? Q.scale(k.c, ref) : std::fabs(refv));
    r.reference = refv;
    r.engine = values[q][L - 1];
    r.err.resize(L);
    for (int l = 0; l < L; ++l)
      r.err[l] = Q.trace_error ? values[q][l] : std::fabs(values[q][l] - refv) / scale;
    // Observed order: least-squares slope of log2(err) over the levels above the reference floor.
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int n = 0;
    for (int l = 0; l < L; ++l) {
      if (!(r.err[l] > 10.0 * reference_floor)) continue;
      const double x = l, y = -std::log2(r.err[l]);
      sx += x, sy += y, sxx += x * x, sxy += x * y, ++n;
    }
    r.order = n >= 3 ? (n * sxy - sx * sy) / (n * sxx - sx * sx) : nan;
    // Tolerance: the finest error may not exceed what the lowest acceptable order predicts from any
    // coarser run (the envelope err_k 2^-p_lo (L-1-k)), plus the reference floor; capped by a published one.
    double tol = 0;
    for (int l = 0; l < L - 1; ++l)
      tol = std::max(tol, r.err[l] * std::pow(2.0, -Q.band.lo * (L - 1 - l)));
    if (Q.band.lo <= 0.0) tol = 0.0; // exact quantities: round-off only
    tol = std::min(tol + reference_floor, Q.cap);
    r.tolerance = tol;
    r.error_ok = std::isfinite(r.err[L - 1]) && r.err[L - 1] <= tol;
    r.order_ok = std::isnan(r.order) ? r.err[L - 1] <= 10.0 * reference_floor || r.error_ok
                                     : (r.order >= Q.band.lo && r.order <= Q.band.hi);
    if (Q.benchmark_standard) {
      r.tolerance = Q.cap;
      r.error_ok = std::isfinite(r.err[L - 1]) && r.err[L - 1] <= Q.cap;
      r.order_ok = true;
    }
    if (Q.step_bound) {
      r.error_ok = true;
      for (int l = 0; l < L; ++l) {
        ContactCase c = k.c;
        c.dt = k.c.dt / static_cast<double>(1L << l);
        const double bound = Q.step_bound(c) + reference_floor;
        if (l == L - 1) r.tolerance = bound;
        r.error_ok = r.error_ok && std::isfinite(r.err[l]) && r.err[l] <= bound;
      }
      r.order_ok = true;
      r.band = "a priori one-step bound; order not judged";
    }
    for (const OpenQuantity& o : open_quantities())
      if (o.case_id == k.id && o.quantity == Q.name) {
        r.open = true;
        r.open_reason = o.reason;
      }
    out.quantities.push_back(r);
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

} // namespace dosator::verification
