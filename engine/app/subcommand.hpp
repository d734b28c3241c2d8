// The program's subcommands: each file of engine/app/ (one per subcommand) defines one `add_...` function
// that adds its subcommand and options to the CLI11 app and returns what to run if it was chosen. main.cpp
// calls them in the order of `subcommands` below, which is the order `dosator --help` lists them.
// A new subcommand: its file, and its line here.
#pragma once
#include <array>
#include <functional>

namespace CLI {
class App;
}

namespace dosator::app {

struct Subcommand {
  CLI::App* command = nullptr; // true after parsing if this subcommand was chosen
  std::function<int()> run;    // returns the exit code; throws InputError for bad input (exit 2)
};

Subcommand add_contact(CLI::App& app);
Subcommand add_bed(CLI::App& app);
Subcommand add_dose(CLI::App& app);
Subcommand add_export(CLI::App& app);
Subcommand add_plot(CLI::App& app);
Subcommand add_import_liggghts(CLI::App& app);
Subcommand add_export_liggghts(CLI::App& app);
Subcommand add_export_liggghts_run(CLI::App& app);
Subcommand add_import_liggghts_trace(CLI::App& app);
Subcommand add_step(CLI::App& app);
Subcommand add_tile_bed(CLI::App& app);
Subcommand add_validate(CLI::App& app);
Subcommand add_calibrate(CLI::App& app);
Subcommand add_study(CLI::App& app);
Subcommand add_seal(CLI::App& app);
Subcommand add_compare(CLI::App& app);
Subcommand add_slice(CLI::App& app);
#ifdef DOSATOR_HAVE_VERIFY
Subcommand add_verify(CLI::App& app);
#endif

inline const std::array subcommands = {
    &add_contact,
    &add_bed,
    &add_dose,
    &add_export,
    &add_plot,
    &add_slice,
    &add_import_liggghts,
    &add_export_liggghts,
    &add_export_liggghts_run,
    &add_import_liggghts_trace,
    &add_step,
    &add_tile_bed,
    &add_validate,
    &add_calibrate,
    &add_study,
    &add_compare,
    &add_seal,
#ifdef DOSATOR_HAVE_VERIFY
    &add_verify,
#endif
};

} // namespace dosator::app
