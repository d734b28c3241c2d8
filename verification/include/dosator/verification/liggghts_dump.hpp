// Reading back the trajectory a single-contact LIGGGHTS deck dumps (liggghts_deck.hpp): LAMMPS `dump custom`
// text, one frame per step:
//   ITEM: TIMESTEP / step / ITEM: NUMBER OF ATOMS / n / ITEM: BOX BOUNDS ... (3 lines) /
//   ITEM: ATOMS id x z vx vz omegay fx fz mass / n lines
// and its conversion into the rows of our runner (dosator::ContactTraceRow), so the verification quantities
// judge LIGGGHTS exactly as they judge the engine.
#pragma once
#include "dosator/process/contact_runner.hpp"

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace dosator::verification {

struct LiggghtsDumpFrame {
  long step = 0;
  std::map<long, std::vector<double>> atoms; // id -> the values of the ATOMS columns after id
};
struct LiggghtsDump {
  std::vector<std::string> columns; // the ATOMS columns after id, e.g. {"x", "z", "vx", ...}
  std::vector<LiggghtsDumpFrame> frames;
};

// Throws std::runtime_error "FILE:LINE: what is wrong" for a file that cannot be read or a malformed frame
// (a missing item, a wrong count, a value that is not a number, columns that change between frames).
LiggghtsDump read_liggghts_dump(const std::filesystem::path& file);

// One row per frame: t = step dt; delta_n, f_n, f_t as run_contact_case defines them (contact forces only:
// LIGGGHTS' f includes fix gravity, m g is added back along +z with the dumped mass); delta_t (the spring)
// is not dumped and is NaN. Needs the columns x z vx vz omegay fx fz mass, atom 1 (and 2 for a particle
// partner) in every frame; std::runtime_error naming `file` otherwise.
std::vector<ContactTraceRow> liggghts_contact_rows(const LiggghtsDump& dump, const ContactCase& c,
                                                   const std::filesystem::path& file);

} // namespace dosator::verification
