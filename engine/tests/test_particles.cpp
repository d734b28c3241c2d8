// Particles::for_each_field, the one list of the per-particle arrays: it visits every array exactly once
// under its file name, and add / permute (which go through it) keep every array aligned.
#include "dosator/core/particles.hpp"

#include <gtest/gtest.h>

#include <numbers>

#include <cstring>
#include <limits>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

using namespace dosator;

namespace {

// A particle's entry in every array as raw bytes, one string per array in visiting order.
std::vector<std::string> entry_bytes(const Particles& p, std::size_t i) {
  std::vector<std::string> bytes;
  p.for_each_field([&](const char*, const char*, const auto& values) {
    bytes.emplace_back(reinterpret_cast<const char*>(&values.at(i)), sizeof(values[i]));
  });
  return bytes;
}

Particles three_particles() {
  Particles p;
  p.add({1e-3, 2e-3, 3e-3}, 100e-6, 1500.0, 1, {0.1, 0.2, 0.3}, {10, 20, 30});
  p.add({4e-3, 5e-3, 6e-3}, 120e-6, 1600.0, 2, {-0.1, 0, 0}, {0, -5, 0}, true);
  p.add({7e-3, 8e-3, 9e-3}, 140e-6, 1700.0, 3);
  p.force[0] = {1, 2, 3};
  p.torque[2] = {-4, -5, -6};
  return p;
}

} // namespace

TEST(Particles, ForEachFieldVisitsEveryArrayOnceUnderItsFileName) {
  Particles p;
  std::vector<std::string> names;
  std::set<std::ptrdiff_t> offsets;
  p.for_each_field([&](const char* name, const char*, auto& values) {
    names.emplace_back(name);
    offsets.insert(reinterpret_cast<const char*>(&values) - reinterpret_cast<const char*>(&p));
  });
  // The names and their order are the state file format (docs/file-formats.md): existing bed files must
  // keep reading back.
  EXPECT_EQ(names,
            (std::vector<std::string>{"position", "velocity", "angular_velocity", "force", "torque", "radius",
                                      "mass", "inverse_mass", "inverse_inertia", "material", "id"}));
  // field_count distinct members of the struct; with the static_assert on sizeof(Particles) in the header
  // (field_count arrays + next_id), no array can be missing from the list.
  EXPECT_EQ(names.size(), Particles::field_count);
  EXPECT_EQ(offsets.size(), Particles::field_count);
  for (std::ptrdiff_t o : offsets) {
    EXPECT_GE(o, 0);
    EXPECT_LT(o, static_cast<std::ptrdiff_t>(sizeof(Particles)));
  }
  // The const overload visits the same arrays.
  const Particles& c = p;
  std::size_t visited = 0;
  c.for_each_field([&](const char* name, const char* unit, const auto& values) {
    EXPECT_EQ(name, names.at(visited));
    EXPECT_TRUE(offsets.count(reinterpret_cast<const char*>(&values) - reinterpret_cast<const char*>(&p)));
    EXPECT_NE(unit, nullptr);
    ++visited;
  });
  EXPECT_EQ(visited, Particles::field_count);
}

TEST(Particles, AddGrowsEveryArrayAndKeepsTheValues) {
  const Particles p = three_particles();
  p.for_each_field(
      [&](const char* name, const char*, const auto& values) { EXPECT_EQ(values.size(), 3u) << name; });
  // Solid sphere: m = rho 4/3 pi R^3, I = 2/5 m R^2 (exact to rounding); fixed: inverse mass and inertia 0.
  const double m0 = 1500.0 * (4.0 / 3.0) * std::numbers::pi * 1e-12;
  EXPECT_NEAR(p.mass[0], m0, 1e-15 * m0);
  EXPECT_NEAR(p.inverse_inertia[0], 1.0 / (0.4 * m0 * 1e-8), 1e-12 / (0.4 * m0 * 1e-8));
  EXPECT_EQ(p.inverse_mass[1], 0.0);
  EXPECT_EQ(p.inverse_inertia[1], 0.0);
  EXPECT_EQ(p.velocity[1], Vec3{}); // a fixed particle does not move
  EXPECT_EQ(p.velocity[0], (Vec3{0.1, 0.2, 0.3}));
  EXPECT_EQ(p.angular_velocity[0], (Vec3{10, 20, 30}));
  EXPECT_EQ(p.material, (std::vector<std::uint16_t>{1, 2, 3}));
  EXPECT_EQ(p.id, (std::vector<std::uint64_t>{0, 1, 2}));
  EXPECT_EQ(p.next_id, 3u);
}

TEST(Particles, PermuteMovesEveryArrayAndAShorterListKeepsOnlyThoseNamed) {
  const Particles original = three_particles();
  Particles p = original;
  p.permute({2, 0, 1});
  for (std::size_t k = 0; k < 3; ++k)
    EXPECT_EQ(entry_bytes(p, k), entry_bytes(original, std::vector<std::size_t>{2, 0, 1}[k])) << k;
  Particles q = original;
  q.permute({2, 0});
  q.for_each_field(
      [&](const char* name, const char*, const auto& values) { EXPECT_EQ(values.size(), 2u) << name; });
  EXPECT_EQ(entry_bytes(q, 0), entry_bytes(original, 2));
  EXPECT_EQ(entry_bytes(q, 1), entry_bytes(original, 0));
  EXPECT_EQ(q.next_id, original.next_id); // identities are never reused
}

// The rebuild lends its positions at build as the Vec3 scratch (neighbour_list.cpp): whatever it holds and
// however long it is, the particles come out as with a scratch of permute's own, and the lent vector comes
// back holding one of their previous arrays (as many elements as the new order), none of their arrays now.
TEST(Particles, PermuteWithALentScratchGivesTheSameParticles) {
  const Particles original = three_particles();
  Particles expected = original;
  expected.permute({2, 0});
  for (const std::size_t lent_size : {0u, 2u, 7u}) {
    Particles p = original;
    std::vector<Vec3> lent(lent_size, Vec3{-1.0, -2.0, -3.0});
    p.permute({2, 0}, lent);
    for (std::size_t k = 0; k < 2; ++k)
      EXPECT_EQ(entry_bytes(p, k), entry_bytes(expected, k)) << "lent " << lent_size << ", particle " << k;
    EXPECT_EQ(lent.size(), 2u) << lent_size;
    p.for_each_field([&](const char* name, const char*, const auto& values) {
      EXPECT_EQ(values.size(), 2u) << name;
      EXPECT_NE(static_cast<const void*>(values.data()), static_cast<const void*>(lent.data())) << name;
    });
  }
}

// The scalar arrays go through the Vec3 scratch's x lanes as a double's 8 bytes (particles.cpp): every bit
// pattern comes back, those that read as signalling or quiet NaNs, -0 and subnormals included, and each
// scalar array keeps its storage (the permutation allocates none for them: the rebuild's heap holes,
// bench/RESULTS.md "The rebuild's scratch kept").
TEST(Particles, PermuteMovesEveryBitOfTheScalarArraysAndKeepsTheirStorage) {
  Particles original = three_particles();
  original.id = {0x7FF0000000000001u, 0xFFF8000000000000u, 0x8000000000000000u}; // sNaN, -qNaN, -0
  original.material = {0xFFFFu, 0x7FF1u, 1u};
  original.mass[1] = std::numeric_limits<double>::denorm_min();
  std::uint64_t nan_bits = 0x7FF4000000000001u; // a signalling NaN with a payload
  std::memcpy(&original.inverse_inertia[2], &nan_bits, sizeof nan_bits);
  Particles p = original;
  std::vector<const void*> storage;
  p.for_each_field([&](const char*, const char*, const auto& values) {
    if constexpr (!std::is_same_v<std::decay_t<decltype(values)>, std::vector<Vec3>>)
      storage.push_back(values.data());
  });
  std::vector<Vec3> lent;
  p.permute({2, 0, 1}, lent);
  for (std::size_t k = 0; k < 3; ++k)
    EXPECT_EQ(entry_bytes(p, k), entry_bytes(original, std::vector<std::size_t>{2, 0, 1}[k])) << k;
  std::size_t s = 0;
  p.for_each_field([&](const char* name, const char*, const auto& values) {
    if constexpr (!std::is_same_v<std::decay_t<decltype(values)>, std::vector<Vec3>>) {
      EXPECT_EQ(static_cast<const void*>(values.data()), storage[s++]) << name;
    }
  });
  EXPECT_EQ(s, 6u); // radius, mass, inverse_mass, inverse_inertia, material, id
}
