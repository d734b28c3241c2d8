// The tables and the report folder of `dosator validate` (private to dosator_validation).
#pragma once
#include "dosator/validation/suite.hpp"

#include <filesystem>
#include <string>
#include <vector>

namespace dosator::validation {

// Markdown table of the beds `names` of the suite as written under `bed_dir` (<name>.h5; `-` where missing).
std::string bed_table(const Suite& suite, const std::vector<std::string>& names,
                      const std::filesystem::path& bed_dir);

// The full suite's report: README.md with the Table 4 table, the beds, the traces and plots (made by
// `program plot`) in `report_dir`, from the traces under `work`; prints the table and the README's path.
void write_full_report(const Suite& suite, const std::filesystem::path& work,
                       const std::filesystem::path& report_dir, const std::filesystem::path& program);

} // namespace dosator::validation
