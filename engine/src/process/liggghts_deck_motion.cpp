// The tube's motion (process/motion.hpp, Eq. 26-30) as LIGGGHTS equal-style variable formulas in `time`.
// LIGGGHTS' formulas: + - * / with the usual precedence, comparisons (< <= > >=) give 1 or 0 and bind less
// tightly than + and -, so every product of a window and a value is parenthesised.
#include "dosator/process/liggghts_deck.hpp"

#include <cstdio>

namespace dosator {

namespace {

std::string g17(double v) {
  char s[40];
  std::snprintf(s, sizeof s, "%.17g", v);
  return s;
}

} // namespace

// velocity(t) = 0 for t < 0 and t >= duration (motion.cpp); time >= 0 in a run.
std::string liggghts_velocity_formula(const MotionProfile& m) {
  const std::string d = g17(m.duration());
  if (m.kind == MotionKind::sinusoidal) // Eq. 26
    return "(time<" + d + ")*(" + g17(m.v_hat) + "*sin(" + g17(m.omega) + "*time+" + g17(m.theta) + "))";
  const std::string tb = g17(m.bottom_time()), s = g17(m.speed);
  return "(time<" + tb + ")*(-" + s + ")+(time>=" + tb + ")*(time<" + d + ")*(" + s + ")";
}

// z(t) = z0 for t <= 0 and t >= duration (motion.cpp).
std::string liggghts_position_formula(const MotionProfile& m) {
  const std::string d = g17(m.duration()), z0 = g17(m.z0), ze = g17(m.z_e);
  const std::string outside = "(time<=0)*(" + z0 + ")+(time>=" + d + ")*(" + z0 + ")";
  const std::string inside = "(time>0)*(time<" + d + ")*";
  if (m.kind == MotionKind::sinusoidal) // Eq. 27
    return outside + "+" + inside + "(" + ze + "-" + g17(m.v_hat / m.omega) + "*(cos(" + g17(m.omega) +
           "*time+" + g17(m.theta) + ")-1))";
  const std::string tb = g17(m.bottom_time()), s = g17(m.speed);
  return outside + "+" + inside + "((time<" + tb + ")*(" + z0 + "-" + s + "*time)+(time>=" + tb + ")*(" + ze +
         "+" + s + "*(time-" + tb + ")))";
}

} // namespace dosator
