// Walls: anything a sphere can touch that is not a particle. A wall reports up to max_contacts() contact
// points for a sphere, each in a fixed slot so that contact history stays attached to the same surface
// feature (a plane has one slot; the dosator tube of process/tube.hpp has six: inner and outer face, rim,
// piston face and the two rim edges).
#pragma once
#include "dosator/core/vec3.hpp"

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

namespace dosator {

struct WallContact {
  Vec3 normal;            // unit, from the wall towards the sphere centre
  double overlap = 0.0;   // [m], > 0 in contact
  Vec3 surface_velocity;  // velocity of the wall material at the contact point [m/s]
};

class Wall {
public:
  virtual ~Wall() = default;
  virtual int max_contacts() const = 0; // at most 8: Simulation keeps one bit per slot in a byte
  // Cheap bounding test: false guarantees that no slot touches the sphere (skips the per-slot tests).
  virtual bool may_touch(const Vec3& /*centre*/, double /*radius*/) const { return true; }
  // Writes the contact of slot `slot` for a sphere (centre, radius); returns false when not touching.
  virtual bool contact(int slot, const Vec3& centre, double radius, WallContact& out) const = 0;
  // Prescribed motion: place the wall where it is at time t (a function of t alone, so that a run resumed
  // from a checkpoint sees exactly the same wall).
  virtual void move_to(double t) = 0;
  // The wall's place as a translation of a fixed reference shape: between two times the wall moved by the
  // difference of the two values and in no other way; nullopt for any other motion.
  // The wall loop lists the particles a translating wall may reach (core/wall_candidates.hpp); a wall
  // without a translation has every particle tested every step.
  virtual std::optional<Vec3> translation() const { return std::nullopt; }

  std::uint16_t material = 0; // index into the material table; the particles' material by default
  std::string name = "wall";
};

// Infinite plane through `point` with unit `normal` (pointing into the domain), translating at `velocity`.
class PlaneWall final : public Wall {
public:
  PlaneWall(const Vec3& point, const Vec3& normal, const Vec3& velocity = {});
  int max_contacts() const override { return 1; }
  // Exactly contact()'s test, so that a particle is skipped only when contact() would say no.
  bool may_touch(const Vec3& centre, double radius) const override {
    return radius - dot(centre - point_, normal_) > 0.0;
  }
  bool contact(int /*slot*/, const Vec3& centre, double radius, WallContact& out) const override {
    const double distance = dot(centre - point_, normal_);
    const double overlap = radius - distance;
    if (!(overlap > 0.0)) return false;
    out.normal = normal_;
    out.overlap = overlap;
    out.surface_velocity = velocity_;
    return true;
  }
  void move_to(double t) override { point_ = origin_ + t * velocity_; }
  std::optional<Vec3> translation() const override { return point_ - origin_; }
  const Vec3& point() const { return point_; }
  const Vec3& normal() const { return normal_; }

private:
  Vec3 origin_, point_, normal_, velocity_;
};

} // namespace dosator
