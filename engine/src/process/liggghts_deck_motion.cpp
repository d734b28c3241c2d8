// The tube's motion (process/motion.hpp, Eq. 26-30) as LIGGGHTS equal-style variable formulas in `time`.
// LIGGGHTS' formulas: + - * / with the usual precedence, comparisons (< <= > >=) give 1 or 0 and bind less
// tightly than + and -, so every product of a window and a value is parenthesised.
#include "dosator/process/liggghts_deck.hpp"

namespace dosator {

// velocity(t) = 0 for t < 0 and t >= duration (motion.cpp); time >= 0 in a run.
std::string liggghts_velocity_formula(const MotionProfile& m) {
  const std::string d = deck_number(m.duration());
  if (m.kind == MotionKind::sinusoidal) // Eq. 26
    return "(time<" + d + ")*(" + deck_number(m.v_hat) + "*sin(" + deck_number(m.omega) + "*time+" +
           deck_number(m.theta) + "))";
  const std::string tb = deck_number(m.bottom_time()), s = deck_number(m.speed);
  return "(time<" + tb + ")*(-" + s + ")+(time>=" + tb + ")*(time<" + d + ")*(" + s + ")";
}

// z(t) = z0 for t <= 0 and t >= duration (motion.cpp).
std::string liggghts_position_formula(const MotionProfile& m) {
  const std::string d = deck_number(m.duration()), z0 = deck_number(m.z0), ze = deck_number(m.z_e);
  const std::string outside = "(time<=0)*(" + z0 + ")+(time>=" + d + ")*(" + z0 + ")";
  const std::string inside = "(time>0)*(time<" + d + ")*";
  if (m.kind == MotionKind::sinusoidal) // Eq. 27
    return outside + "+" + inside + "(" + ze + "-" + deck_number(m.v_hat / m.omega) + "*(cos(" +
           deck_number(m.omega) + "*time+" + deck_number(m.theta) + ")-1))";
  const std::string tb = deck_number(m.bottom_time()), s = deck_number(m.speed);
  return outside + "+" + inside + "((time<" + tb + ")*(" + z0 + "-" + s + "*time)+(time>=" + tb + ")*(" + ze +
         "+" + s + "*(time-" + tb + ")))";
}

} // namespace dosator
