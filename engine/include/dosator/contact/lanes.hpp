// Lane types for the contact kernels: the kernels are templates over a lane type T, T = double for one
// contact (the scalar path and the public API) or Lanes<V, Tag> for W contacts at once (the SIMD pair loop,
// engine/src/core/pair_lanes.hpp). Branches of the physics are written as selects, so that both paths run
// the same operations in the same order: IEEE +, -, *, / and sqrt are correctly rounded in vector and
// scalar units alike, so every lane gives the bits of the scalar evaluation (FMA contraction is off for
// every translation unit, dosator_fp). Computing both sides of a branch and selecting gives the selected
// side's bits; the other side may divide by zero in some lanes, which is harmless (no traps enabled) since
// its value is not used.
#pragma once
#include "dosator/core/vec3.hpp"

#include <bit>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

// The kernels' templates are always inlined into the loop that calls them: passing lanes by value to an
// out-of-line function goes through memory (and GCC declines to inline the larger ones by itself).
#define DOSATOR_KERNEL [[gnu::always_inline]] inline

namespace dosator {

// The scalar lane (T = double): a mask is a bool. The helpers have the exact semantics of the branchy
// code they replace: min(a, b) = std::min(a, b) = (b < a) ? b : a, max(a, b) = std::max(a, b) =
// (a < b) ? b : a (x86 MINPD/MAXPD differ from these for equal zeros and NaN, so they are not used raw).
namespace lane {
inline double select(bool m, double a, double b) {
  return m ? a : b;
}
// Componentwise on values: `m ? a : b` chooses between two objects' addresses, which made GCC keep both
// candidates in memory in the fused loop (stores and reloads of the spring, store-forwarding stalls).
inline Vec3 select(bool m, const Vec3& a, const Vec3& b) {
  return {m ? a.x : b.x, m ? a.y : b.y, m ? a.z : b.z};
}
inline double min(double a, double b) {
  return (b < a) ? b : a;
}
inline double max(double a, double b) {
  return (a < b) ? b : a;
}
inline double sqrt(double x) {
  return std::sqrt(x);
}
inline double abs(double x) {
  return std::fabs(x);
}
// The `sliding` flag of a contact's history as a mask, and back.
inline bool is_set(std::uint8_t flag) {
  return flag != 0;
}
inline std::uint8_t to_flag(bool m) {
  return m ? 1 : 0;
}
// Whether any lane is set: the kernels skip a select's side that no lane takes (for one contact this is
// the branch of the scalar code), which changes no value.
inline bool any(bool m) {
  return m;
}
} // namespace lane

// W doubles in one GCC vector (V = double __attribute__((vector_size(8 W)))). Tag is a type with internal
// linkage defined by the translation unit compiled for one instruction set, so every function instantiated
// over it has internal linkage: no inline function compiled for AVX-512 can be picked by the linker for the
// baseline build (the one-definition hazard of per-target compilation). Tag::sqrt(V) is that unit's
// vector square root (GCC vectors have no generic one); the pair loop also takes its gathers from Tag
// (engine/src/core/pair_evaluate.hpp).
template <class V, class Tag>
struct Lanes {
  using Vector = V;
  using Target = Tag;
  using Bits = decltype(V{} < V{}); // the comparison result: an integer vector, all ones where true
  static constexpr int width = static_cast<int>(sizeof(V) / sizeof(double));

  struct Mask {
    Bits bits{};
    friend Mask operator&(Mask a, Mask b) { return {a.bits & b.bits}; }
    friend Mask operator|(Mask a, Mask b) { return {a.bits | b.bits}; }
    friend Mask operator!(Mask a) { return {~a.bits}; }
    friend Mask is_set(Mask m) { return m; }
    friend Mask to_flag(Mask m) { return m; }
    friend bool any(Mask m) {
      bool set = false;
      for (int w = 0; w < width; ++w)
        set = set || m.bits[w] != 0;
      return set;
    }
    bool lane(int w) const { return bits[w] != 0; }
  };

  V v{};

  template <int... w>
  static V broadcast(double s, std::integer_sequence<int, w...> /*lanes*/) {
    return V{((void)w, s)...};
  }

  Lanes() = default;
  // Broadcast. Not written as V{} + s: 0.0 + (-0.0) is +0.0, and the bits of s must be kept. An
  // initialiser of W copies, not a loop of lane stores: GCC compiles the loop into W masked broadcasts.
  Lanes(double s) // NOLINT(google-explicit-constructor): kernels mix constants and lanes freely
      : v(broadcast(s, std::make_integer_sequence<int, width>{})) {}
  explicit Lanes(V x) : v(x) {}
  double operator[](int w) const { return v[w]; }

  friend Lanes operator+(Lanes a, Lanes b) { return Lanes(a.v + b.v); }
  friend Lanes operator-(Lanes a, Lanes b) { return Lanes(a.v - b.v); }
  friend Lanes operator*(Lanes a, Lanes b) { return Lanes(a.v * b.v); }
  friend Lanes operator/(Lanes a, Lanes b) { return Lanes(a.v / b.v); }
  friend Lanes operator-(Lanes a) { return Lanes(-a.v); }
  Lanes& operator+=(Lanes o) {
    v += o.v;
    return *this;
  }
  Lanes& operator-=(Lanes o) {
    v -= o.v;
    return *this;
  }
  Lanes& operator*=(Lanes o) {
    v *= o.v;
    return *this;
  }
  friend Mask operator<(Lanes a, Lanes b) { return {a.v < b.v}; }
  friend Mask operator>(Lanes a, Lanes b) { return {a.v > b.v}; }
  friend Mask operator<=(Lanes a, Lanes b) { return {a.v <= b.v}; }
  friend Mask operator>=(Lanes a, Lanes b) { return {a.v >= b.v}; }

  friend Lanes select(Mask m, Lanes a, Lanes b) { return Lanes(m.bits ? a.v : b.v); }
  friend Lanes min(Lanes a, Lanes b) { return select(b < a, b, a); }
  friend Lanes max(Lanes a, Lanes b) { return select(a < b, b, a); }
  friend Lanes sqrt(Lanes a) { return Lanes(Tag::sqrt(a.v)); }
  friend Lanes abs(Lanes a) { // clears the sign bit, as std::fabs does
    Bits magnitude{};
    for (int w = 0; w < width; ++w)
      magnitude[w] = std::numeric_limits<std::int64_t>::max();
    return Lanes(std::bit_cast<V>(std::bit_cast<Bits>(a.v) & magnitude));
  }
};

// A 3-vector of lanes: the kernels' Vec3 for T = Lanes. Every operation is the componentwise one of Vec3
// (vec3.hpp), in the same order.
template <class L>
struct Lane3 {
  L x, y, z;

  Lane3& operator+=(const Lane3& o) {
    x += o.x;
    y += o.y;
    z += o.z;
    return *this;
  }
  Lane3& operator-=(const Lane3& o) {
    x -= o.x;
    y -= o.y;
    z -= o.z;
    return *this;
  }
  Lane3& operator*=(L s) {
    x *= s;
    y *= s;
    z *= s;
    return *this;
  }
  friend Lane3 operator+(Lane3 a, const Lane3& b) { return a += b; }
  friend Lane3 operator-(Lane3 a, const Lane3& b) { return a -= b; }
  friend Lane3 operator-(const Lane3& a) { return {-a.x, -a.y, -a.z}; }
  friend Lane3 operator*(L s, const Lane3& a) { return {s * a.x, s * a.y, s * a.z}; }
  friend Lane3 operator*(const Lane3& a, L s) { return {a.x * s, a.y * s, a.z * s}; }
  friend L dot(const Lane3& a, const Lane3& b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
  friend Lane3 cross(const Lane3& a, const Lane3& b) {
    return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
  }
  friend Lane3 select(typename L::Mask m, const Lane3& a, const Lane3& b) {
    return {select(m, a.x, b.x), select(m, a.y, b.y), select(m, a.z, b.z)};
  }
};

// The kernels' types for lane type T: a 3-vector, a mask and the history's sliding flag.
template <class T>
struct LaneTypes {
  using Vector3 = Lane3<T>;
  using Mask = typename T::Mask;
  using Flag = typename T::Mask;
};
template <>
struct LaneTypes<double> {
  using Vector3 = Vec3;
  using Mask = bool;
  using Flag = std::uint8_t;
};
template <class T>
using Vec3Of = typename LaneTypes<T>::Vector3;
template <class T>
using MaskOf = typename LaneTypes<T>::Mask;

} // namespace dosator
