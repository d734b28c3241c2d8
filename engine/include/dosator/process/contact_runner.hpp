// Runs a ContactCase through the full simulation code path (Simulation, its kernels, walls and
// integrator) and records the trace of `dosator contact`.
#pragma once
#include "dosator/process/contact_case.hpp"
#include "dosator/core/timestep.hpp"

#include <filesystem>
#include <vector>

namespace dosator {

struct ContactTraceRow {
  double t, delta_n, f_n, v_z, delta_t, f_t, v_x, omega_y;
};

struct ContactRunResult {
  std::vector<ContactTraceRow> rows;
  TimeStepReport time_step;
};

// force_dt: run even when dt is above the safe fraction of the collision/Rayleigh time.
ContactRunResult run_contact_case(const ContactCase& c, bool force_dt);

// Columns exactly t,delta_n,f_n,v_z,delta_t,f_t,v_x,omega_y; written atomically.
void write_contact_trace_csv(const std::filesystem::path& path, const std::vector<ContactTraceRow>& rows);

} // namespace dosator
