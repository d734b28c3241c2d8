// The thesis' Table 4 (validation/table4-validation.csv): settings, experiment and the thesis' masses.
#pragma once
#include <filesystem>
#include <vector>

namespace dosator::validation {

struct Table4Row {
  int run = 0;
  double n_cph = 0, d_mm = 0, cl_mm = 0, h_mm = 0;
  double experiment_mg = 0, hertz_mg = 0, hertz_dev_pct = 0, luding_mg = 0, luding_dev_pct = 0;
};

// Reads validation/table4-validation.csv ('#' comment lines, a header naming the columns of Table4Row in
// any order). Throws InputError naming the file, line and column.
std::vector<Table4Row> read_table4(const std::filesystem::path& file);

// Deviation from the experiment in percent: 100 (mass - experiment) / experiment.
double deviation_pct(double mass, double experiment);
// Mean of |x| (0 for an empty list).
double mean_abs(const std::vector<double>& x);

} // namespace dosator::validation
