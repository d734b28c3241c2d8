// dosator contact: one particle on a wall or on a partner particle (docs/contact-runner.md).
#include "subcommand.hpp"

#include "dosator/io/paths.hpp"
#include "dosator/process/contact_runner.hpp"

#include <CLI/CLI.hpp>

#include <iostream>
#include <memory>
#include <string>
#include <vector>

namespace dosator::app {

namespace {

struct ContactArguments {
  std::string case_file, out;
  std::vector<std::string> sets;
  bool force_dt = false, quiet = false;
};

int run_contact(const ContactArguments& a) {
  check_files({{"CASE", a.case_file}}, {{"--out", a.out}});
  const ContactCase c = load_contact_case(a.case_file, a.sets);
  const ContactRunResult r = run_contact_case(c, a.force_dt);
  write_contact_trace_csv(a.out, r.rows);
  if (!a.quiet) {
    std::cerr << "dosator contact: " << r.time_step.describe() << "\n";
    std::cout << "trace: " << a.out << " (" << r.rows.size() << " rows)\n";
  }
  return 0;
}

} // namespace

Subcommand add_contact(CLI::App& app) {
  auto a = std::make_shared<ContactArguments>();
  CLI::App* contact = app.add_subcommand(
      "contact", "Run a single contact (particle on a wall or on a partner particle) and write its trace");
  contact->add_option("CASE", a->case_file, "case file (TOML), see docs/contact-runner.md")->required();
  contact->add_option("--set", a->sets, "override a key, e.g. --set luding.k1=200 (repeatable)");
  contact->add_option("--out", a->out, "trace CSV: t,delta_n,f_n,v_z,delta_t,f_t,v_x,omega_y")->required();
  contact->add_flag("--force-dt", a->force_dt,
                    "run even if dt is above the safe fraction of the collision time");
  contact->add_flag("--quiet", a->quiet, "print nothing on success");
  return {contact, [a] { return run_contact(*a); }};
}

} // namespace dosator::app
