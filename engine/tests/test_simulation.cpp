// Simulation-level properties of the contact loop: Newton's third law, torque / angular-momentum balance,
// frame invariance, contacts across periodic faces and bitwise determinism across thread counts.
#include "dosator/contact/contact_law.hpp"
#include "dosator/core/simulation.hpp"
#include "dosator/process/packing.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <memory>
#include <numbers>
#include <utility>
#include <vector>

using namespace dosator;

namespace {

Material luding_material() {
  Material m; // Table 3-like defaults: k1 100, k2max 800, kc 33, f0 -1e-5 N, e 0.8, mu_s 0.8, mu_d 0.3
  m.density = 1539.0;
  return m;
}
Material hertz_material() {
  Material m; // Table 2-like defaults: Y 25 MPa, nu 0.3, e 0.45, mu 0.5, Bo 400
  m.density = 1539.0;
  return m;
}
Material material_for(ContactModelKind model) {
  return model == ContactModelKind::luding ? luding_material() : hertz_material();
}

// One thread (the 2-core test machine is shared: see Determinism for 2 threads), dt = 1e-8 s, `gravity`.
SimulationSettings serial_settings(ContactModelKind model, const Vec3& gravity = {}) {
  SimulationSettings s;
  s.threads = 1;
  s.model = model;
  s.dt = 1e-8;
  s.gravity = gravity;
  return s;
}

Box open_box() {
  Box b;
  b.periodic = {false, false, false};
  return b;
}

// Index of each id in the current (spatially sorted) particle order.
std::vector<std::size_t> index_by_id(const Particles& p) {
  std::vector<std::size_t> idx(p.size());
  for (std::size_t k = 0; k < p.size(); ++k)
    idx[p.id[k]] = k;
  return idx;
}

double max_norm(const std::vector<Vec3>& v) {
  double m = 0.0;
  for (const Vec3& x : v)
    m = std::max(m, norm(x));
  return m;
}

// 3x3 rotation about a unit axis (Rodrigues), written out by hand.
struct Rotation {
  std::array<double, 9> m{};
  Rotation(Vec3 axis, double angle) {
    axis = (1.0 / norm(axis)) * axis;
    const double c = std::cos(angle), s = std::sin(angle), t = 1.0 - c;
    const double x = axis.x, y = axis.y, z = axis.z;
    // The rows of the rotation matrix, one a line.
    // clang-format off
    m = {t * x * x + c,     t * x * y - s * z, t * x * z + s * y,
         t * x * y + s * z, t * y * y + c,     t * y * z - s * x,
         t * x * z - s * y, t * y * z + s * x, t * z * z + c};
    // clang-format on
  }
  Vec3 operator()(const Vec3& v) const {
    return {m[0] * v.x + m[1] * v.y + m[2] * v.z, m[3] * v.x + m[4] * v.y + m[5] * v.z,
            m[6] * v.x + m[7] * v.y + m[8] * v.z};
  }
};

} // namespace

// ---------------------------------------------------------------------------------------------------
// Newton's third law and torque balance
// ---------------------------------------------------------------------------------------------------

// Protects Newton's third law for one pair: the partner receives exactly the negated force (the loop
// adds +F to i and -F to j), so equality is bitwise; the torques follow -r n x F on both; 1e-14 relative
// to r|F| covers the recomputed cross product (a few roundings).
TEST(NewtonThirdLaw, PairForcesAreExactlyOpposite) {
  for (ContactModelKind model : {ContactModelKind::luding, ContactModelKind::hertz}) {
    const SimulationSettings s = serial_settings(model);
    Simulation sim(open_box(), s, {material_for(model)});
    const double ra = 1e-4, rb = 0.8e-4;
    const Vec3 dir = (1.0 / std::sqrt(1.0 + 0.04 + 0.09)) * Vec3{1.0, 0.2, -0.3};
    sim.particles().add({0, 0, 0}, ra, 1539.0, 0, {0.03, -0.02, 0.01}, {300.0, -200.0, 500.0});
    sim.particles().add((ra + rb - 3e-6) * dir, rb, 1539.0, 0, {-0.02, 0.04, 0.0}, {-100.0, 0.0, 250.0});
    sim.prepare();
    for (int step = 0; step < 30; ++step) {
      const Particles& p = sim.particles();
      ASSERT_EQ(sim.contact_count(), 1u);
      EXPECT_EQ(p.force[1].x, -p.force[0].x);
      EXPECT_EQ(p.force[1].y, -p.force[0].y);
      EXPECT_EQ(p.force[1].z, -p.force[0].z);
      const Vec3 d = p.position[0] - p.position[1];
      const Vec3 n = (1.0 / norm(d)) * d; // from 1 to 0
      const Vec3 t0 = -p.radius[0] * cross(n, p.force[0]);
      const Vec3 t1 = -p.radius[1] * cross(n, p.force[0]); // -r_j n x F_t, F on i
      const double tol = 1e-14 * p.radius[0] * norm(p.force[0]);
      for (int a = 0; a < 3; ++a) {
        EXPECT_NEAR(p.torque[0][a], t0[a], tol) << "step " << step;
        EXPECT_NEAR(p.torque[1][a], t1[a], tol) << "step " << step;
      }
      EXPECT_GT(norm(p.torque[0]), 0.0); // there is tangential load to balance
      sim.step();
    }
  }
}

// Protects force and angular-momentum balance with several contacts per particle (a hub touched by six
// spokes that touch nothing else, so every contact force is readable): sum F = 0 to 1e-14 of the largest
// force (each particle sums <= 6 terms), torques = -a n x F with the radii as lever arms, and
// sum (x x F + tau) = -sum_c delta_c n_c x F_c, the residual that lever arms a_i = R_i imply (the contact
// points of i and j are delta apart); 1e-13 relative to sum R|F|.
TEST(NewtonThirdLaw, StarClusterForceAndAngularMomentumBalance) {
  for (ContactModelKind model : {ContactModelKind::luding, ContactModelKind::hertz}) {
    const SimulationSettings s = serial_settings(model);
    Simulation sim(open_box(), s, {material_for(model)});
    Random rng(42);
    auto u = [&] { return 2.0 * rng.uniform() - 1.0; };
    const double rh = 1e-4, rs = 8e-5;
    sim.particles().add({1e-5, -2e-5, 3e-5}, rh, 1539.0, 0, {0.01, 0.0, -0.02}, {100.0, 0.0, -50.0});
    const Vec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (const Vec3& a : axes) {
      Vec3 dir = a + 0.15 * Vec3{u(), u(), u()};
      dir = (1.0 / norm(dir)) * dir;
      const double overlap = (2.0 + 3.0 * rng.uniform()) * 1e-6;
      sim.particles().add(Vec3{1e-5, -2e-5, 3e-5} + (rh + rs - overlap) * dir, rs, 1539.0, 0,
                          0.05 * Vec3{u(), u(), u()}, 800.0 * Vec3{u(), u(), u()});
    }
    sim.prepare();
    for (int step = 0; step < 20; ++step) {
      const Particles& p = sim.particles();
      ASSERT_EQ(sim.contact_count(), 6u) << "spokes must touch only the hub";
      const std::vector<std::size_t> idx = index_by_id(p);
      const std::size_t hub = idx[0];
      Vec3 sum_f{}, angular{}, residual{}, hub_torque{};
      double scale = 0.0;
      for (std::size_t k = 0; k < p.size(); ++k) {
        sum_f += p.force[k];
        angular += cross(p.position[k], p.force[k]) + p.torque[k];
      }
      for (std::uint64_t id = 1; id <= 6; ++id) {
        const std::size_t k = idx[id];
        const Vec3 d = p.position[k] - p.position[hub];
        const double dist = norm(d);
        const Vec3 n = (1.0 / dist) * d; // from hub to spoke
        const double delta = p.radius[k] + p.radius[hub] - dist;
        const Vec3& f = p.force[k]; // the spoke's only contact
        residual -= delta * cross(n, f);
        hub_torque -= p.radius[hub] * cross(n, f); // force on hub -F, normal seen from hub -n
        const Vec3 spoke_torque = -p.radius[k] * cross(n, f);
        scale += (p.radius[k] + p.radius[hub]) * norm(f);
        for (int a = 0; a < 3; ++a)
          EXPECT_NEAR(p.torque[k][a], spoke_torque[a], 1e-14 * p.radius[k] * norm(f)) << "spoke " << id;
      }
      const double fmax = max_norm(p.force);
      for (int a = 0; a < 3; ++a) {
        EXPECT_NEAR(sum_f[a], 0.0, 1e-14 * fmax) << "sum of forces, step " << step;
        EXPECT_NEAR(p.torque[hub][a], hub_torque[a], 1e-13 * scale) << "hub torque, step " << step;
        EXPECT_NEAR(angular[a], residual[a], 1e-13 * scale) << "angular momentum, step " << step;
      }
      EXPECT_GT(norm(residual), 1e-6 * scale); // the residual is real (delta/R ~ 2e-2 of the torques)
      sim.step();
    }
  }
}

// Protects Newton's third law in a random cluster with a floor wall: sum of particle forces plus the
// reaction recorded on the wall vanishes to 1e-14 of the largest force (sums of <= ~10 terms each).
TEST(NewtonThirdLaw, RandomClusterWithWallNetForceVanishes) {
  for (ContactModelKind model : {ContactModelKind::luding, ContactModelKind::hertz}) {
    const SimulationSettings s = serial_settings(model, {0, 0, -9.81});
    Simulation sim(open_box(), s, {material_for(model)});
    sim.add_wall(std::make_unique<PlaneWall>(Vec3{0, 0, 0}, Vec3{0, 0, 1}));
    Random rng(7);
    auto u = [&] { return 2.0 * rng.uniform() - 1.0; };
    std::vector<Vec3> x;
    std::vector<double> r;
    x.push_back({0, 0, 0.98e-4});
    r.push_back(1e-4);
    while (x.size() < 20) { // each new sphere touches a random earlier one (and maybe others)
      const std::size_t k = static_cast<std::size_t>(rng.uniform() * static_cast<double>(x.size()));
      const double rn = (0.6 + 0.6 * rng.uniform()) * 1e-4;
      Vec3 dir{u(), u(), std::fabs(u()) + 0.2};
      dir = (1.0 / norm(dir)) * dir;
      const Vec3 c = x[k] + (r[k] + rn) * (1.0 - 0.02 * rng.uniform()) * dir;
      bool ok = c.z > 0.97 * rn;
      for (std::size_t j = 0; j < x.size() && ok; ++j)
        ok = norm(c - x[j]) > 0.9 * (r[j] + rn);
      if (!ok) continue;
      x.push_back(c);
      r.push_back(rn);
    }
    for (std::size_t k = 0; k < x.size(); ++k)
      sim.particles().add(x[k], r[k], 1539.0, 0, 0.05 * Vec3{u(), u(), u()}, 500.0 * Vec3{u(), u(), u()});
    sim.prepare();
    ASSERT_GT(sim.contact_count(), 20u);
    for (int step = 0; step < 50; ++step) {
      const Particles& p = sim.particles();
      Vec3 total = sim.wall_force(0);
      for (const Vec3& f : p.force)
        total += f;
      const double fmax = std::max(max_norm(p.force), norm(sim.wall_force(0)));
      for (int a = 0; a < 3; ++a)
        EXPECT_NEAR(total[a], 0.0, 1e-14 * fmax) << "step " << step;
      sim.step();
    }
  }
}

// ---------------------------------------------------------------------------------------------------
// Frame invariance
// ---------------------------------------------------------------------------------------------------

namespace {

struct KernelCase {
  Vec3 n, v, spring;
  double delta, delta_max;
};

template <class Law>
void check_kernel_frame_invariance(const typename Law::Parameters& pp, const KernelCase& kc) {
  const Rotation rot({1.0, 2.0, 3.0}, 0.7);
  PairKinematics k;
  k.normal = (1.0 / norm(kc.n)) * kc.n;
  k.overlap = kc.delta;
  k.relative_velocity = kc.v;
  k.effective_radius = 5e-5;
  k.effective_mass = 3e-9;
  ContactHistory h;
  h.spring = kc.spring - dot(kc.spring, k.normal) * k.normal;
  h.delta_max = kc.delta_max;
  PairKinematics kr = k;
  kr.normal = rot(k.normal);
  kr.relative_velocity = rot(k.relative_velocity);
  ContactHistory hr = h;
  hr.spring = rot(h.spring);
  const ContactForce c = Law::evaluate(k, pp, h, 1e-7);
  const ContactForce cr = Law::evaluate(kr, pp, hr, 1e-7);
  // A rotation applies ~5 roundings per component: 1e-13 relative to the force magnitude.
  const double f = norm(c.force);
  ASSERT_GT(norm(c.tangential), 1e-3 * f) << "the case must load the tangential spring";
  EXPECT_NEAR(norm(cr.force), f, 1e-13 * f);
  EXPECT_NEAR(cr.normal_force, c.normal_force, 1e-13 * f);
  EXPECT_NEAR(norm(cr.tangential), norm(c.tangential), 1e-13 * f);
  const Vec3 rf = rot(c.force), rs = rot(h.spring);
  for (int a = 0; a < 3; ++a) {
    EXPECT_NEAR(cr.force[a], rf[a], 1e-13 * f);
    EXPECT_NEAR(hr.spring[a], rs[a], 1e-13 * norm(h.spring));
  }
  EXPECT_EQ(cr.tangential == c.tangential, false); // the rotated case is not trivially the same numbers
  EXPECT_EQ(hr.sliding, h.sliding);
  EXPECT_EQ(hr.delta_max, h.delta_max);
}

} // namespace

// Protects frame invariance of both laws: rotating normal, relative velocity and stored spring by the same
// rotation rotates the force and spring and leaves F_n, |F_t|, |F| unchanged, in stick and in slip.
TEST(FrameInvariance, KernelsUnderRotation) {
  const LudingPairParameters lp = mix_luding(LudingParameters{}, LudingParameters{}, false);
  const HertzPairParameters hp = mix_hertz(HertzParameters{}, HertzParameters{}, false, 1539.0);
  const Vec3 n{0.3, -0.5, 0.81}, v{0.02, -0.01, 0.03};
  // stick (spring 1e-7 m: 8e-6 N vs mu_s F_C ~ 2e-4 N), slip (1e-5 m), unloading branch with slip
  for (const KernelCase& kc :
       {KernelCase{n, v, {1e-7, 2e-7, 0.0}, 2e-6, 0.0}, KernelCase{n, v, {1e-5, -4e-6, 2e-6}, 2e-6, 0.0},
        KernelCase{n, -1.0 * v, {-3e-6, 1e-6, 0.0}, 3.5e-6, 4e-6}}) {
    check_kernel_frame_invariance<LudingLaw>(lp, kc);
    check_kernel_frame_invariance<HertzLaw>(hp, kc);
  }
}

// Protects frame invariance through the whole simulation path (kinematics, lever arms, integrator):
// a rotated pair gives the same |F|, F.n, |torque| over 100 steps; 1e-10 relative allows rounding
// differences of the rotated positions (1e-16 of |x|) amplified by the overlap cancellation and 100 steps.
TEST(FrameInvariance, SimulatedPairUnderRotation) {
  const Rotation rot({-0.4, 1.0, 0.25}, 2.1);
  for (ContactModelKind model : {ContactModelKind::luding, ContactModelKind::hertz}) {
    const SimulationSettings s = serial_settings(model);
    Simulation a(open_box(), s, {material_for(model)}), b(open_box(), s, {material_for(model)});
    const Vec3 xa{1e-5, 2e-5, -1e-5}, xb{1e-5 + 1.7e-4, 2e-5 + 2e-5, -1e-5 + 1e-5};
    const Vec3 va{0.05, -0.03, 0.02}, vb{-0.01, 0.04, 0.0}, wa{400.0, -300.0, 100.0}, wb{0.0, 200.0, -500.0};
    a.particles().add(xa, 1e-4, 1539.0, 0, va, wa);
    a.particles().add(xb, 0.9e-4, 1539.0, 0, vb, wb);
    b.particles().add(rot(xa), 1e-4, 1539.0, 0, rot(va), rot(wa));
    b.particles().add(rot(xb), 0.9e-4, 1539.0, 0, rot(vb), rot(wb));
    a.prepare();
    b.prepare();
    int touching = 0;
    for (int step = 0; step < 100; ++step) {
      const Particles& pa = a.particles();
      const Particles& pb = b.particles();
      const std::vector<std::size_t> ia = index_by_id(pa), ib = index_by_id(pb);
      for (std::uint64_t id = 0; id < 2; ++id) {
        const Vec3 fa = pa.force[ia[id]], fb = pb.force[ib[id]];
        const Vec3 da = pa.position[ia[id]] - pa.position[ia[1 - id]];
        const Vec3 db = pb.position[ib[id]] - pb.position[ib[1 - id]];
        const double f = norm(fa);
        EXPECT_NEAR(norm(fb), f, 1e-10 * f + 1e-300);
        EXPECT_NEAR(dot(fb, db) / norm(db), dot(fa, da) / norm(da), 1e-10 * f + 1e-300);
        EXPECT_NEAR(norm(pb.torque[ib[id]]), norm(pa.torque[ia[id]]), 1e-10 * 1e-4 * f + 1e-300);
        const Vec3 rfa = rot(fa);
        for (int k = 0; k < 3; ++k)
          EXPECT_NEAR(fb[k], rfa[k], 1e-10 * f + 1e-300);
      }
      touching += a.contact_count() > 0 ? 1 : 0;
      a.step();
      b.step();
    }
    EXPECT_GT(touching, 50);
  }
}

// ---------------------------------------------------------------------------------------------------
// Periodic boundaries
// ---------------------------------------------------------------------------------------------------

// Protects contacts across periodic faces: a pair straddling the x face, the y face, the x-y corner, or
// placed outside the box (wrapped at the first build) gets bitwise the force of the same pair inside the
// box. Positions are dyadic (multiples of 2^-16 m) so every separation and +-L image is exact; the list
// must find the pair (one pair, one contact).
TEST(Periodic, ContactAcrossFacesEqualsInteriorContact) {
  const double L = std::ldexp(1.0, -9), q = std::ldexp(1.0, -14); // L = 1.95 mm, q = 61 um
  const double R = std::ldexp(1.0, -13);                          // 2R = 4q
  const Vec3 sep{3.0 * q, 2.0 * q, 1.5 * q};                      // |sep| = 3.905 q: overlap 0.095 q
  Box box;
  box.lo = {0, 0, 0};
  box.hi = {L, L, L};
  box.periodic = {true, true, false};
  struct Placement {
    const char* name;
    Vec3 a, b;
  };
  const Vec3 mid{L / 2, L / 2, L / 2};
  const Vec3 lo_corner{q, q, L / 2};
  const Placement cases[] = {
      {"interior", mid, mid - sep},
      {"x face", {q, L / 2, L / 2}, Vec3{q, L / 2, L / 2} - sep + Vec3{L, 0, 0}},
      {"y face", {L / 2, q, L / 2}, Vec3{L / 2, q, L / 2} - sep + Vec3{0, L, 0}},
      {"corner", lo_corner, lo_corner - sep + Vec3{L, L, 0}},
      {"outside, wrapped", lo_corner, lo_corner - sep},
  };
  for (ContactModelKind model : {ContactModelKind::luding, ContactModelKind::hertz}) {
    const SimulationSettings s = serial_settings(model);
    std::vector<Vec3> reference;
    for (const Placement& pl : cases) {
      Simulation sim(box, s, {material_for(model)});
      sim.particles().add(pl.a, R, 1539.0, 0, {0.02, -0.01, 0.03}, {100.0, 200.0, -300.0});
      sim.particles().add(pl.b, R, 1539.0, 0, {-0.01, 0.03, 0.0}, {0.0, -400.0, 50.0});
      sim.prepare();
      EXPECT_EQ(sim.neighbour_list().pair_count(), 1u) << pl.name;
      EXPECT_EQ(sim.contact_count(), 1u) << pl.name;
      const std::vector<std::size_t> idx = index_by_id(sim.particles());
      const Particles& p = sim.particles();
      const std::vector<Vec3> got = {p.force[idx[0]], p.force[idx[1]], p.torque[idx[0]], p.torque[idx[1]]};
      EXPECT_GT(norm(got[0]), 0.0) << pl.name;
      if (reference.empty()) {
        reference = got;
        continue;
      }
      for (std::size_t k = 0; k < got.size(); ++k)
        for (int a = 0; a < 3; ++a)
          EXPECT_EQ(got[k][a], reference[k][a]) << pl.name << " quantity " << k;
      // and it stays in contact, across the face, over further steps
      sim.run(20);
      EXPECT_EQ(sim.contact_count(), 1u) << pl.name;
    }
  }
}

// ---------------------------------------------------------------------------------------------------
// Bitwise determinism across thread counts
// ---------------------------------------------------------------------------------------------------

namespace {

double draw_diameter(const SizeDistribution& psd, Random& rng) {
  double total = 0.0;
  for (double f : psd.number_fractions)
    total += f;
  double u = rng.uniform() * total;
  for (std::size_t k = 0; k < psd.diameters.size(); ++k) {
    if (u < psd.number_fractions[k]) return psd.diameters[k];
    u -= psd.number_fractions[k];
  }
  return psd.diameters.back();
}

// Random sequential loose packing of the thesis PSD over a floor at z = 0, overlaps up to 3% of the
// radius sum (so that contacts exist from the start), random velocities and spins.
void fill_loose_bed(Particles& p, std::size_t n, double lx, double ly, double height, std::uint64_t seed) {
  Random rng(seed);
  const SizeDistribution psd = thesis_size_distribution();
  std::vector<Vec3> x;
  std::vector<double> r;
  while (x.size() < n) {
    const double rn = 0.5 * draw_diameter(psd, rng);
    const Vec3 c{lx * rng.uniform(), ly * rng.uniform(), 0.97 * rn + (height - 2 * rn) * rng.uniform()};
    bool ok = true;
    for (std::size_t j = 0; j < x.size() && ok; ++j) {
      Vec3 d = c - x[j];
      d.x -= lx * std::round(d.x / lx);
      d.y -= ly * std::round(d.y / ly);
      ok = dot(d, d) > std::pow(0.97 * (rn + r[j]), 2);
    }
    if (!ok) continue;
    x.push_back(c);
    r.push_back(rn);
  }
  auto u = [&] { return 2.0 * rng.uniform() - 1.0; };
  for (std::size_t k = 0; k < n; ++k)
    p.add(x[k], r[k], 1539.0, 0, Vec3{0, 0, -0.1} + 0.1 * Vec3{u(), u(), u()}, 2000.0 * Vec3{u(), u(), u()});
}

struct RunState {
  std::vector<Vec3> x, v, w;
  Vec3 wall, wall_sum;           // last and summed-over-steps wall force
  std::size_t contact_steps = 0; // contacts summed over the steps
  std::size_t slabs = 0;
  long builds = 0;
};

// release_every > 0: Simulation::release_rebuild_scratch() every that many steps (a dose's checkpoints).
RunState run_bed(ContactModelKind model, int threads, const Particles& initial, double lx, double ly,
                 long steps, long release_every = 0) {
  Box box;
  box.lo = {0, 0, 0};
  box.hi = {lx, ly, 1.0};
  box.periodic = {true, true, false};
  SimulationSettings s;
  s.model = model;
  s.dt = 1e-7;
  s.threads = threads;
  s.skin = 2e-6; // small skin: several rebuilds (and re-sorts) within the run
  Simulation sim(box, s, {material_for(model)});
  sim.particles() = initial;
  sim.add_wall(std::make_unique<PlaneWall>(Vec3{0, 0, 0}, Vec3{0, 0, 1}));
  RunState out;
  for (long k = 0; k < steps; ++k) {
    if (release_every > 0 && k % release_every == 0) sim.release_rebuild_scratch();
    sim.step();
    out.contact_steps += sim.contact_count();
    out.wall_sum += sim.wall_force(0);
  }
  const Particles& p = sim.particles();
  const std::vector<std::size_t> idx = index_by_id(p);
  for (std::size_t id = 0; id < p.size(); ++id) {
    out.x.push_back(p.position[idx[id]]);
    out.v.push_back(p.velocity[idx[id]]);
    out.w.push_back(p.angular_velocity[idx[id]]);
  }
  out.wall = sim.wall_force(0);
  out.slabs = sim.neighbour_list().slab_count();
  out.builds = sim.neighbour_list().builds;
  return out;
}

} // namespace

// Protects the slab-ordered force loop and block-summed wall force: 2500 particles falling onto a floor
// (Luding and Hertz, 150 steps, several rebuilds) give bit-identical positions, velocities, spins and
// wall forces on 1 and 2 threads. Tolerance: none (memcmp). (150 steps, not more: on a loaded 2-core
// machine every OpenMP barrier of the 2-thread run can cost a scheduler slice.)
TEST(Determinism, BitwiseIdenticalForOneAndTwoThreads) {
  const double lx = 2.0e-3, ly = 1.6e-3;
  const long steps = 150;
  Particles initial;
  fill_loose_bed(initial, 2500, lx, ly, 6.0e-3, 2024);
  for (ContactModelKind model : {ContactModelKind::luding, ContactModelKind::hertz}) {
    const RunState one = run_bed(model, 1, initial, lx, ly, steps);
    const RunState two = run_bed(model, 2, initial, lx, ly, steps);
    ASSERT_GE(one.slabs, 4u) << "several slabs are needed for the thread split to matter";
    EXPECT_GT(one.contact_steps, 50u * static_cast<std::size_t>(steps)) << "the run must exercise contacts";
    EXPECT_GT(one.builds, 2);
    EXPECT_EQ(one.builds, two.builds);
    EXPECT_EQ(one.contact_steps, two.contact_steps);
    const std::size_t bytes = one.x.size() * sizeof(Vec3);
    EXPECT_EQ(std::memcmp(one.x.data(), two.x.data(), bytes), 0) << "positions";
    EXPECT_EQ(std::memcmp(one.v.data(), two.v.data(), bytes), 0) << "velocities";
    EXPECT_EQ(std::memcmp(one.w.data(), two.w.data(), bytes), 0) << "angular velocities";
    EXPECT_EQ(std::memcmp(&one.wall, &two.wall, sizeof(Vec3)), 0) << "wall force";
    EXPECT_EQ(std::memcmp(&one.wall_sum, &two.wall_sum, sizeof(Vec3)), 0) << "wall force history";
    EXPECT_GT(norm(one.wall_sum), 0.0) << "the floor must be touched";
    // the run moved the particles (the comparison is not of an untouched initial state)
    double moved = 0.0;
    for (std::size_t k = 0; k < one.x.size(); ++k) {
      Vec3 d = one.x[k] - initial.position[k];
      d.x -= lx * std::round(d.x / lx);
      d.y -= ly * std::round(d.y / ly);
      moved = std::max(moved, norm(d));
    }
    EXPECT_GT(moved, 2e-6);
  }
}

// A dose frees the rebuild's kept arrays before each checkpoint (dose.cpp): the next rebuild starts from
// none, as after a restore, and must give the same bits. 2500 particles falling onto a floor, Luding, 2
// threads, released every 5 steps (the rebuilds of the run follow releases) against never: positions,
// velocities, spins and the floor's force bit for bit. Tolerance: none (memcmp).
TEST(Determinism, ReleasingTheRebuildScratchChangesNoBit) {
  const double lx = 2.0e-3, ly = 1.6e-3;
  const long steps = 150;
  Particles initial;
  fill_loose_bed(initial, 2500, lx, ly, 6.0e-3, 2024);
  const RunState kept = run_bed(ContactModelKind::luding, 2, initial, lx, ly, steps);
  const RunState released = run_bed(ContactModelKind::luding, 2, initial, lx, ly, steps, 5);
  EXPECT_GT(kept.builds, 2) << "the releases must be followed by rebuilds";
  EXPECT_EQ(kept.builds, released.builds);
  EXPECT_EQ(kept.contact_steps, released.contact_steps);
  EXPECT_GT(kept.contact_steps, 50u * static_cast<std::size_t>(steps)) << "the run must exercise contacts";
  const std::size_t bytes = kept.x.size() * sizeof(Vec3);
  EXPECT_EQ(std::memcmp(kept.x.data(), released.x.data(), bytes), 0) << "positions";
  EXPECT_EQ(std::memcmp(kept.v.data(), released.v.data(), bytes), 0) << "velocities";
  EXPECT_EQ(std::memcmp(kept.w.data(), released.w.data(), bytes), 0) << "angular velocities";
  EXPECT_EQ(std::memcmp(&kept.wall_sum, &released.wall_sum, sizeof(Vec3)), 0) << "wall force history";
  EXPECT_GT(norm(kept.wall_sum), 0.0) << "the floor must be touched";
}

// The Hertz cohesion range (hertz.cohesion_range) in the simulation: a pair and a sphere above a plane,
// apart by half the range, feel F_0 alone (|F_0| = Bo rho g 4/3 pi R_eff^3, Eq. 15 with R_eff = R/2 for the
// pair, R at the wall) and are not counted as contacts; beyond the range nothing acts; a state saved with
// a list for no range (a bed settled without it) is rebuilt for the range when restored. F_0 is one product
// of the constants: 1e-12 relative.
TEST(CohesionRange, PairsAndWallsAttractApartWithinTheRange) {
  const double r = 1e-4, range = 1e-6, bond = 400.0, rho = 1539.0;
  auto weight = [&](double r_eff) {
    return rho * 9.81 * 4.0 / 3.0 * std::numbers::pi * r_eff * r_eff * r_eff;
  };
  auto make = [&](double s_c, double gap) {
    Material m = hertz_material();
    m.hertz.bond_number = bond;
    m.hertz.cohesion_range = s_c;
    auto sim = std::make_unique<Simulation>(open_box(), serial_settings(ContactModelKind::hertz),
                                            std::vector<Material>{m});
    sim->particles().add({0.0, 0.0, 0.0}, r, rho, 0); // the pair, along x
    sim->particles().add({2.0 * r + gap, 0.0, 0.0}, r, rho, 0);
    sim->particles().add({0.0, 0.0, -4.0 * r + gap}, r, rho, 0); // above the plane z = -5 R
    sim->add_wall(std::make_unique<PlaneWall>(Vec3{0.0, 0.0, -5.0 * r}, Vec3{0.0, 0.0, 1.0}));
    sim->prepare();
    return sim;
  };
  auto forces = [](const Simulation& s) {
    std::array<Vec3, 3> f{};
    const std::vector<std::size_t> at = index_by_id(s.particles());
    for (std::size_t k = 0; k < 3; ++k)
      f[k] = s.particles().force[at[k]];
    return f;
  };
  {
    const auto sim = make(range, 0.5 * range);
    const std::array<Vec3, 3> f = forces(*sim);
    EXPECT_NEAR(f[0].x, bond * weight(0.5 * r), 1e-12 * bond * weight(0.5 * r))
        << "pulled towards the partner";
    EXPECT_EQ(f[1].x, -f[0].x);
    EXPECT_NEAR(f[2].z, -bond * weight(r), 1e-12 * bond * weight(r))
        << "pulled towards the plane (wall R_eff = R)";
    EXPECT_EQ(sim->contact_count(), 0u) << "apart: not contacts";
    EXPECT_EQ(sim->neighbour_list().reach, range);
  }
  for (const auto& [s_c, gap] : {std::pair{range, 1.5 * range}, std::pair{0.0, 0.5 * range}}) {
    const std::array<Vec3, 3> f = forces(*make(s_c, gap));
    EXPECT_EQ(f[0].x, 0.0) << "beyond the range, or no range";
    EXPECT_EQ(f[2].z, 0.0);
  }
  // A state whose list was built for no range, restored into a run with one: rebuilt, the attraction found.
  const auto plain = make(0.0, 0.5 * range);
  const auto ranged = make(range, 0.5 * range);
  ranged->restore(plain->state());
  EXPECT_EQ(ranged->neighbour_list().reach, range);
  ranged->reevaluate_forces();
  EXPECT_NEAR(forces(*ranged)[0].x, bond * weight(0.5 * r), 1e-12 * bond * weight(0.5 * r));
}
