// dosator: command-line front end. Exit codes: 0 success, 2 bad input (message on stderr), 1 other failure.
#include "dosator/contact_runner.hpp"
#include "dosator/error.hpp"
#include "dosator/version.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>

namespace {

int run_contact(const std::string& case_file, const std::vector<std::string>& sets, const std::string& out,
                bool force_dt, bool quiet) {
  const dosator::ContactCase c = dosator::load_contact_case(case_file, sets);
  const dosator::ContactRunResult r = dosator::run_contact_case(c, force_dt);
  dosator::write_contact_trace_csv(out, r.rows);
  if (!quiet) {
    std::cerr << "dosator contact: " << r.time_step.describe() << "\n";
    std::cout << "trace: " << out << " (" << r.rows.size() << " rows)\n";
  }
  return 0;
}

} // namespace

int main(int argc, char** argv) try {
  CLI::App app{"dosator: DEM simulation of the dosator capsule-filling process"};
  app.set_version_flag("--version", std::string("dosator ") + dosator::version);
  app.require_subcommand(1);

  CLI::App* contact = app.add_subcommand(
      "contact", "Run a single contact (particle on a wall or on a partner particle) and write its trace");
  std::string case_file, out;
  std::vector<std::string> sets;
  bool force_dt = false, quiet = false;
  contact->add_option("CASE", case_file, "case file (TOML), see docs/contact-runner.md")->required();
  contact->add_option("--set", sets, "override a key, e.g. --set luding.k1=200 (repeatable)");
  contact->add_option("--out", out, "trace CSV: t,delta_n,f_n,v_z,delta_t,f_t,v_x,omega_y")->required();
  contact->add_flag("--force-dt", force_dt, "run even if dt is above the safe fraction of the collision time");
  contact->add_flag("--quiet", quiet, "print nothing on success");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    if (*contact) return run_contact(case_file, sets, out, force_dt, quiet);
  } catch (const dosator::InputError& e) {
    std::cerr << "dosator: error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "dosator: failure: " << e.what() << "\n";
    return 1;
  }
  return 1;
} catch (...) {
  std::cerr << "dosator: failure: unexpected exception\n";
  return 1;
}
