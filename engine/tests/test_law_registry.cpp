// The registry of contact laws (contact/laws.hpp), run over the list: every law's name parses, every
// parameter is rejected by name through the reader when out of range, mixing two identical materials
// gives the constants of a single material, and the time-step report gives the law's closed-form
// collision time. A test-only third law (linear_law.hpp) registered in a test-only list shows that one
// header plus one list entry give it the parse, the reading, the storage and the dispatch.
#include "linear_law.hpp"

#include "dosator/contact/laws.hpp"
#include "dosator/core/simulation.hpp"
#include "dosator/core/timestep.hpp"
#include "dosator/error.hpp"
#include "dosator/io/law_config.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

namespace dosator {
namespace {

using testing::LinearModel;
using testing::LinearParameters;

// The shipped laws plus the test-only one: the "one line" of adding a law.
using TestLaws = LawList<HertzModel, LudingModel, LinearModel>;

std::string number_text(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

std::string thrown(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no InputError)";
}

// A value outside `range` (bounds that name another parameter take that parameter's value in p).
template <class Model>
double out_of_range_value(const NumberParameter<typename Model::Parameters>& n,
                          const typename Model::Parameters& p) {
  auto value = [&](const Bound& b) {
    return b.parameter.empty() ? b.value : p.*(find_number(Model::numbers, b.parameter)->member);
  };
  const bool has_lo = !n.range.lo.parameter.empty() || n.range.lo.value != -Range::inf;
  return has_lo ? value(n.range.lo) - 1.0 : value(n.range.hi) + 1.0;
}

// Reads and validates law Model's table "<prefix><name>" as the engine's readers do (for the shipped
// list through read_material_tables, for the test list through the generic templates).
template <class List, class Model>
void read_and_validate(ConfigReader& r, typename List::Tables& tables, const std::string& prefix) {
  const std::string table = prefix + std::string(Model::name);
  if constexpr (std::is_same_v<List, ContactLaws>) {
    Material m;
    read_material_tables(r, contact_model<Model>(), m, prefix);
    law_parameters<Model>(tables) = law_parameters<Model>(m);
  } else {
    read_law_table<Model>(r, law_parameters<Model>(tables), table);
    validate_parameters<Model>(law_parameters<Model>(tables), r.context(table));
  }
  r.finish();
}

template <class List>
void names_parse() {
  List::for_each([]<class M>(LawTag<M>) {
    SCOPED_TRACE(std::string(M::name));
    EXPECT_EQ(List::parse(M::name, "case.toml"), List::template index_of<M>);
    ConfigReader r(toml::table{}, "case.toml", {"model=" + std::string(M::name)});
    EXPECT_EQ(read_model_index<List>(r, 0), List::template index_of<M>);
  });
  const std::string e = thrown([] { (void)List::parse("spring", "case.toml"); });
  EXPECT_NE(e.find("case.toml: model = 'spring': must be one of \"hertz\", \"luding\""), std::string::npos)
      << e;
  ConfigReader bad(toml::table{}, "case.toml", {"model=spring"});
  EXPECT_NE(
      thrown([&] { (void)read_model_index<List>(bad, 0); }).find("must be one of \"hertz\", \"luding\""),
      std::string::npos);
}

TEST(LawRegistry, EveryNameParses) {
  names_parse<ContactLaws>();
  names_parse<TestLaws>();
  ContactLaws::for_each([]<class M>(LawTag<M>) {
    EXPECT_EQ(parse_contact_model(M::name, "x"), contact_model<M>());
    EXPECT_EQ(to_string(contact_model<M>()), M::name);
  });
  EXPECT_EQ(contact_model_names(), (std::vector<std::string>{"hertz", "luding"}));
  EXPECT_EQ(TestLaws::parse("linear", "x"), 2u);
  EXPECT_NE(thrown([] {
              (void)parse_contact_model("linear", "step --model");
            }).find("step --model: model = 'linear': must be one of \"hertz\", \"luding\""),
            std::string::npos);
}

template <class List>
void bad_values_rejected_by_name() {
  List::for_each([]<class M>(LawTag<M>) {
    const typename M::Parameters defaults{};
    for (const std::string prefix : {"", "floor."}) {
      const std::string table = prefix + std::string(M::name);
      for (const auto& n : M::numbers) {
        const double bad = out_of_range_value<M>(n, defaults);
        const std::string key = table + "." + std::string(n.name);
        SCOPED_TRACE(key + " = " + number_text(bad));
        ConfigReader r(toml::table{}, "test.toml", {key + "=" + number_text(bad)});
        typename List::Tables tables;
        const std::string e = thrown([&] { read_and_validate<List, M>(r, tables, prefix); });
        const std::string expected = "test.toml: [" + table + "]: " + std::string(n.name) + " = " +
                                     number_text(bad) + " is out of range: must be ";
        EXPECT_EQ(e.rfind(expected, 0), 0u) << e;
        // The same value in range (the default) is accepted.
        ConfigReader ok(toml::table{}, "test.toml", {key + "=" + number_text(defaults.*n.member)});
        EXPECT_NO_THROW((read_and_validate<List, M>(ok, tables, prefix)));
      }
      for (const auto& c : M::choices) {
        const std::string key = table + "." + std::string(c.name);
        ConfigReader r(toml::table{}, "test.toml", {key + "=sideways"});
        typename List::Tables tables;
        const std::string e = thrown([&] { read_and_validate<List, M>(r, tables, prefix); });
        EXPECT_EQ(
            e.rfind("test.toml: " + key + " = 'sideways': must be one of \"" + std::string(c.names[0]), 0),
            0u)
            << e;
      }
    }
  });
}

TEST(LawRegistry, EveryParameterRejectsABadValueByName) {
  bad_values_rejected_by_name<ContactLaws>();
  bad_values_rejected_by_name<TestLaws>();
}

// Two identical materials: the pair mean of every coefficient and the series combination of the
// moduli must give what a wall of the same material gives (the wall case takes the partner's own values).
template <class List>
void identical_materials_mix_to_single_material() {
  List::for_each([]<class M>(LawTag<M>) {
    SCOPED_TRACE(std::string(M::name));
    const typename M::Parameters p{};
    EXPECT_TRUE(M::mix(p, p, false, 1539.0) == M::mix(p, p, true, 1539.0));
  });
}

TEST(LawRegistry, IdenticalMaterialsMixToTheSingleMaterialConstants) {
  identical_materials_mix_to_single_material<ContactLaws>();
  identical_materials_mix_to_single_material<TestLaws>();
  // The single-material constants themselves, for the moduli that mix in series (Eq. 9-10).
  const HertzParameters h{};
  const HertzPairParameters hp = HertzModel::mix(h, h, false, 1539.0);
  const double nu = h.poisson_ratio, y = h.youngs_modulus;
  EXPECT_NEAR(hp.youngs_eff / (y / (2.0 * (1.0 - nu * nu))), 1.0, 1e-15);
  EXPECT_NEAR(hp.shear_eff / (y / (4.0 * (2.0 - nu) * (1.0 + nu))), 1.0, 1e-15);
  const LudingPairParameters lp = LudingModel::mix(LudingParameters{}, LudingParameters{}, false, 1539.0);
  EXPECT_EQ(lp.k1, LudingParameters{}.k1);
  EXPECT_EQ(lp.k2max, LudingParameters{}.k2max);
}

// Closed-form collision times of two of the lightest particles (m* = m/2, R* = r/2) at speed v.
double closed_form_collision_time(const HertzParameters& p, double m_eff, double r_eff, double v) {
  const double e_star = p.youngs_modulus / (2.0 * (1.0 - p.poisson_ratio * p.poisson_ratio));
  const double delta_max = std::pow(15.0 * m_eff * v * v / (16.0 * e_star * std::sqrt(r_eff)), 2.0 / 5.0);
  return 2.94328 * delta_max / v; // Johnson 1985 (NOTES.md)
}
double closed_form_collision_time(const LudingParameters& p, double m_eff, double /*r_eff*/, double /*v*/) {
  return std::numbers::pi * std::sqrt(m_eff / p.k2max); // half period on the k2max branch
}
double closed_form_collision_time(const LinearParameters& p, double m_eff, double /*r_eff*/, double /*v*/) {
  const double eta = p.damping / (2.0 * m_eff);
  return std::numbers::pi / std::sqrt(p.stiffness / m_eff - eta * eta); // NOTES.md
}

template <class List>
void time_step_reports_collision_time() {
  const double r_min = 50e-6, rho = 1539.0, v = 0.8, dt = 1e-7;
  const double m_eff = 0.5 * rho * 4.0 / 3.0 * std::numbers::pi * r_min * r_min * r_min;
  List::for_each([&]<class M>(LawTag<M>) {
    SCOPED_TRACE(std::string(M::name));
    const typename M::Parameters p{};
    TimeStepReport r = law_time_step_report<M>(p, r_min, rho, v, dt);
    if constexpr (std::is_same_v<List, ContactLaws>) {
      Material material;
      law_parameters<M>(material) = p;
      r = time_step_report(contact_model<M>(), material, r_min, rho, v, dt);
    }
    const double t_c = closed_form_collision_time(p, m_eff, 0.5 * r_min, v);
    EXPECT_NEAR(r.collision_time / t_c, 1.0, 1e-12);
    EXPECT_GE(r.limiting_fraction, dt / t_c / max_collision_fraction * (1.0 - 1e-12));
  });
}

TEST(LawRegistry, TimeStepReportGivesTheClosedFormCollisionTime) {
  time_step_reports_collision_time<ContactLaws>();
  time_step_reports_collision_time<TestLaws>();
  // Hertz also limits dt by the Rayleigh time, pi R sqrt(rho/G) / (0.1631 nu + 0.8766) (Li, Xu & Thornton
  // 2005).
  const HertzParameters h{};
  Material material;
  const TimeStepReport r = time_step_report(ContactModelKind::hertz, material, 50e-6, 1539.0, 0.0, 1e-7);
  const double g = h.youngs_modulus / (2.0 * (1.0 + h.poisson_ratio));
  EXPECT_NEAR(r.rayleigh_time / (std::numbers::pi * 50e-6 * std::sqrt(1539.0 / g) / (0.1631 * 0.3 + 0.8766)),
              1.0, 1e-12);
  EXPECT_EQ(r.collision_time, 0.0); // no speed given: the Rayleigh time alone
  EXPECT_EQ(time_step_report(ContactModelKind::luding, material, 50e-6, 1539.0, 0.8, 1e-7).rayleigh_time,
            0.0);
}

// The test-only law end to end: a case file names it, its table is read into the generated storage, a
// table of another law is rejected, and the dispatch from the parsed name runs its kernel.
TEST(LawRegistry, AThirdLawIsOneHeaderAndOneListEntry) {
  ConfigReader r(toml::table{}, "case.toml",
                 {"model=linear", "linear.stiffness=2000", "linear.damping=2e-4"});
  const std::size_t law = read_model_index<TestLaws>(r, 0);
  TestLaws::Tables tables; // has tables.hertz, tables.luding and tables.linear
  TestLaws::visit(law, [&]<class M>(LawTag<M>) {
    read_law_table<M>(r, law_parameters<M>(tables), std::string(M::name));
  });
  EXPECT_NO_THROW(r.finish());
  EXPECT_EQ(tables.linear.stiffness, 2000.0);
  EXPECT_EQ(tables.linear.damping, 2e-4);
  EXPECT_EQ(tables.linear.friction, LinearParameters{}.friction);

  ConfigReader mixed(toml::table{}, "case.toml", {"model=linear", "hertz.friction=0.2"});
  TestLaws::visit(read_model_index<TestLaws>(mixed, 0), [&]<class M>(LawTag<M>) {
    read_law_table<M>(mixed, law_parameters<M>(tables), std::string(M::name));
  });
  EXPECT_NE(thrown([&] { mixed.finish(); }).find("unknown key(s) 'hertz.friction'"), std::string::npos);

  // A sphere (m = 1e-6 kg) dropped on a wall at 0.1 m/s: contact time and restitution of the kernel
  // reached through the dispatch, against t_c = pi / omega and e = exp(-eta t_c) (NOTES.md). Velocity
  // Verlet at dt = t_c / 20000 with the exit time interpolated: errors O(dt / t_c).
  const double mass = 1e-6, v0 = 0.1;
  const LinearParameters& p = tables.linear;
  const double eta = p.damping / (2.0 * mass), omega = std::sqrt(p.stiffness / mass - eta * eta);
  const double t_c = std::numbers::pi / omega, e = std::exp(-eta * t_c);
  double contact_time = 0.0, v_after = 0.0;
  TestLaws::visit(law, [&]<class M>(LawTag<M>) {
    const typename M::PairParameters pair =
        M::mix(law_parameters<M>(tables), law_parameters<M>(tables), true, 1539.0);
    const double dt = t_c / 20000.0;
    ContactHistory history;
    PairKinematics k;
    k.normal = {0, 0, 1};
    k.effective_radius = 1e-4;
    k.effective_mass = mass;
    double overlap = 0.0, v = -v0, f = 0.0, t = 0.0;
    while (true) {
      v += 0.5 * dt * f / mass;
      const double previous = overlap;
      overlap -= dt * v;
      t += dt;
      if (overlap <= 0.0) {
        contact_time = t - dt * (-overlap) / (previous - overlap);
        v_after = v;
        break;
      }
      k.overlap = overlap;
      k.relative_velocity = {0, 0, v};
      f = LawOf<M>::evaluate(k, pair, history, dt).normal_force;
      v += 0.5 * dt * f / mass;
    }
  });
  EXPECT_NEAR(contact_time / t_c, 1.0, 1e-3);
  EXPECT_NEAR(v_after / v0 / e, 1.0, 1e-3);
}

} // namespace
} // namespace dosator
