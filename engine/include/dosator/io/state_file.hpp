// State files: a bed or a checkpoint, the complete Simulation::State in HDF5 (/particles/<field> in the
// order of Particles::for_each_field, /neighbour_list, /wall_history). Layout: docs/file-formats.md.
//
// Writers are atomic (atomic_file.hpp). Readers throw InputError (naming the file) for anything that is not
// a readable, consistent dosator state file.
#pragma once
#include "dosator/core/simulation.hpp"
#include "dosator/io/hdf5.hpp"

#include <filesystem>
#include <functional>
#include <map>
#include <string>

namespace dosator {

// Adds groups of the caller's own to a state file's root while it is written, or reads them back (a dose
// checkpoint's partial trace): the state and those groups are then one file, replaced atomically together.
using StateFileExtra = std::function<void(const h5::Group& root)>;

// Stores every member of the state exactly: restore(read_state(path)) continues bitwise identically to
// the simulation that wrote it. `storage` h5::Storage::plain for a checkpoint (hdf5.hpp), compressed for a
// file that is kept; read_state reads both. Root attributes "format", "format_version", "time", "steps" are
// reserved (std::invalid_argument); "program_version" defaults to dosator's version.
void write_state(const std::filesystem::path& path, const Simulation::State& s,
                 const std::map<std::string, std::string>& text_attributes = {},
                 const std::map<std::string, double>& number_attributes = {},
                 const StateFileExtra& extra = {}, h5::Storage storage = h5::Storage::compressed);
// The same from a state the caller gives up: each array is freed once it is in the file (the state and the
// file's image are not both whole in memory). `s` is left empty, also when writing fails.
void write_state(const std::filesystem::path& path, Simulation::State&& s,
                 const std::map<std::string, std::string>& text_attributes = {},
                 const std::map<std::string, double>& number_attributes = {},
                 const StateFileExtra& extra = {}, h5::Storage storage = h5::Storage::compressed);
// The same from a simulation's own arrays, without a copy of its state (a checkpoint during a run): the
// file is what write_state(sim.state()) writes; the wall histories are taken one slot at a time, sparse
// (core/slot_histories.hpp: never 40 B per particle for a slot).
void write_state(const std::filesystem::path& path, const Simulation& sim,
                 const std::map<std::string, std::string>& text_attributes = {},
                 const std::map<std::string, double>& number_attributes = {},
                 const StateFileExtra& extra = {}, h5::Storage storage = h5::Storage::compressed);
// Throws InputError naming the file if it is missing, not HDF5, not a dosator state file, or inconsistent
// (array lengths, CSR indices). The attributes other than the reserved ones go to *_out when given; `extra`
// (when given) reads the caller's groups from the open file.
Simulation::State read_state(const std::filesystem::path& path,
                             std::map<std::string, std::string>* text_out = nullptr,
                             std::map<std::string, double>* numbers_out = nullptr,
                             const StateFileExtra& extra = {});

} // namespace dosator
