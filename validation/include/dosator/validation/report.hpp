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

struct Suite;
// The section that reads each computed deviation against the bed-to-bed scatter of the suite's [[scatter]]
// entries (suite.hpp): the measurements (masses, mean, relative sample sd, the runs each is applied to), then
// per computed run its deviation, the sd that applies, |dev| / sd and the reading: outside the scatter when
// |dev| > 2 sd. Empty when the suite has no [[scatter]].
std::string scatter_section(const Suite& suite, const std::vector<ReportRow>& rows);

} // namespace dosator::validation
