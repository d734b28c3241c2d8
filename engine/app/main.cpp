// dosator: command-line front end; one file per subcommand (subcommand.hpp). Exit codes: 0 success, 2 bad
// input (message on stderr), 1 other failure, 130 interrupted by SIGINT/SIGTERM (a checkpoint and a valid
// partial trace were written).
#include "subcommand.hpp"

#include "dosator/error.hpp"
#include "dosator/version.hpp"

#include <CLI/CLI.hpp>

#include <cstdlib>
#include <exception>
#include <iostream>
#include <string>
#include <unistd.h>
#include <vector>

namespace {

// OpenMP threads that spin at barriers collapse when another process shares the cores, both with libgomp's
// default long spin and with OMP_WAIT_POLICY=active; sleeping at once (passive) is safe but costs each
// parallel region of a step a futex wake-up, which a short spin avoids on an idle machine and which next to
// busy processes was no slower than passive (bench/RESULTS.md, "OpenMP waiting"). So dosator spins briefly,
// then sleeps (GOMP_SPINCOUNT=10000), unless the user set either variable. libgomp reads them when it is
// loaded, before main(), hence the re-exec; if that fails we go on.
void default_to_short_spin(char** argv) {
  if (std::getenv("OMP_WAIT_POLICY") != nullptr || std::getenv("GOMP_SPINCOUNT") != nullptr) return;
  if (::setenv("GOMP_SPINCOUNT", "10000", 1) != 0) return;
  ::execv("/proc/self/exe", argv);
}

// Runs the chosen subcommand; bad input is exit 2, any other failure exit 1.
int run_chosen(const std::vector<dosator::app::Subcommand>& commands) {
  try {
    for (const dosator::app::Subcommand& c : commands)
      if (*c.command) return c.run();
  } catch (const dosator::InputError& e) {
    std::cerr << "dosator: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "dosator: failure: " << e.what() << "\n";
    return 1;
  }
  return 1;
}

} // namespace

int main(int argc, char** argv) try {
  default_to_short_spin(argv);
  CLI::App app{"dosator: DEM simulation of the dosator capsule-filling process"};
  app.set_version_flag("--version", std::string("dosator ") + dosator::version);
  app.require_subcommand(1);
  std::vector<dosator::app::Subcommand> commands;
  commands.reserve(dosator::app::subcommands.size());
  for (const auto add : dosator::app::subcommands)
    commands.push_back(add(app));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  return run_chosen(commands);
} catch (...) {
  std::cerr << "dosator: failure: unexpected exception\n";
  return 1;
}
