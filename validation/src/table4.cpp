// Table 4 of the thesis, read from validation/table4-validation.csv.
#include "dosator/validation/table4.hpp"

#include "dosator/error.hpp"
#include "text.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <string>
#include <string_view>

namespace fs = std::filesystem;

namespace dosator::validation {

namespace {

constexpr std::array<std::string_view, 10> required_columns = {
    "run",           "n_cph",    "d_mm",          "cl_mm",     "h_mm",
    "experiment_mg", "hertz_mg", "hertz_dev_pct", "luding_mg", "luding_dev_pct"};

void check_header(const std::vector<std::string>& header, const std::string& where) {
  for (std::string_view r : required_columns)
    if (std::find(header.begin(), header.end(), r) == header.end())
      throw InputError(cat({where, ": the header lacks the column \"", r, "\""}));
}

// The field of `row` that column `h` fills (nullptr for an unknown column, which is ignored; not "run").
double* column_field(Table4Row& row, const std::string& h) {
  return h == "n_cph"            ? &row.n_cph
         : h == "d_mm"           ? &row.d_mm
         : h == "cl_mm"          ? &row.cl_mm
         : h == "h_mm"           ? &row.h_mm
         : h == "experiment_mg"  ? &row.experiment_mg
         : h == "hertz_mg"       ? &row.hertz_mg
         : h == "hertz_dev_pct"  ? &row.hertz_dev_pct
         : h == "luding_mg"      ? &row.luding_mg
         : h == "luding_dev_pct" ? &row.luding_dev_pct
                                 : nullptr;
}

Table4Row parse_row(const std::vector<std::string>& header, const std::vector<std::string>& cells,
                    const std::string& where) {
  if (cells.size() != header.size())
    throw InputError(where + ": " + std::to_string(cells.size()) + " cells, the header has " +
                     std::to_string(header.size()));
  Table4Row row;
  for (std::size_t k = 0; k < cells.size(); ++k) {
    const std::string& h = header[k];
    const std::string at = cat({where, ": column ", h});
    if (h == "run") {
      const double v = parse_number(cells[k], at);
      if (v != std::floor(v) || v < 1)
        throw InputError(at + ": \"" + cells[k] + "\" is not a run number >= 1");
      row.run = static_cast<int>(v);
      continue;
    }
    if (double* target = column_field(row, h)) *target = parse_number(cells[k], at);
  }
  if (!(row.experiment_mg > 0)) throw InputError(where + ": experiment_mg must be > 0");
  return row;
}

} // namespace

std::vector<Table4Row> read_table4(const fs::path& file) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot open the Table 4 file");
  std::string line;
  std::vector<std::string> header;
  std::vector<Table4Row> rows;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (trim(line).empty() || trim(line)[0] == '#') continue;
    const std::vector<std::string> cells = split(line, ',');
    const std::string where = file.string() + ":" + std::to_string(line_no);
    if (header.empty()) {
      header = cells;
      check_header(header, where);
      continue;
    }
    rows.push_back(parse_row(header, cells, where));
  }
  if (rows.empty()) throw InputError(file.string() + ": no Table 4 rows");
  return rows;
}

double deviation_pct(double mass, double experiment) {
  return 100.0 * (mass - experiment) / experiment;
}

double mean_abs(const std::vector<double>& x) {
  if (x.empty()) return 0;
  double s = 0;
  for (double v : x)
    s += std::fabs(v);
  return s / static_cast<double>(x.size());
}

} // namespace dosator::validation
