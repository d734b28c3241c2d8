// dosator seal: gives HDF5 files the integrity seal that every reader of dosator checks
// (docs/file-formats.md, "Integrity"): files written by dosator before seals existed, or by other programs
// (h5py, LIGGGHTS tools).
#include "subcommand.hpp"

#include "dosator/error.hpp"
#include "dosator/io/hdf5.hpp"

#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>
#include <string>
#include <vector>

namespace dosator::app {

namespace {

// Seals each file in turn; a refused one (damaged, not HDF5) is reported and the others are still sealed.
int run_seal(const std::vector<std::string>& files) {
  int refused = 0;
  for (const std::string& file : files) {
    try {
      const bool sealed = seal_hdf5_file(file);
      std::cout << file << (sealed ? ": sealed\n" : ": sealed already, intact (left as it is)\n");
    } catch (const InputError& e) {
      std::cerr << "dosator: error: " << e.what() << "\n";
      ++refused;
    }
  }
  return refused == 0 ? 0 : 2;
}

} // namespace

Subcommand add_seal(CLI::App& app) {
  auto files = std::make_shared<std::vector<std::string>>();
  CLI::App* seal = app.add_subcommand(
      "seal", "Check HDF5 files without an integrity seal object by object and rewrite them sealed");
  seal->add_option("FILE", *files, "HDF5 files (sealed ones are verified and left as they are)")->required();
  return {seal, [files] { return run_seal(*files); }};
}

} // namespace dosator::app
