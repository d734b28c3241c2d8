// The full suite's report: a Markdown table like Table 4 with this engine's masses.
#pragma once
#include "dosator/validation/table4.hpp"

#include <optional>
#include <string>
#include <vector>

namespace dosator::validation {

// One row of the report: a Table 4 row and this engine's dosed masses (absent = not run).
struct ReportRow {
  Table4Row table4;
  std::optional<double> hertz_mg, luding_mg;
};

// Markdown table like Table 4: settings, experiment, thesis Hertz and Luding masses and deviations,
// this engine's masses and deviations, and a last row with the mean |deviation| of each deviation column
// (over the rows that have a value).
std::string report_table(const std::vector<ReportRow>& rows);

} // namespace dosator::validation
