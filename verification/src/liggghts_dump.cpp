// LAMMPS `dump custom` text of a single-contact LIGGGHTS run, and its rows (see liggghts_dump.hpp).
#include "dosator/verification/liggghts_dump.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace dosator::verification {

namespace {
struct LineReader {
  std::ifstream in;
  std::filesystem::path file;
  long line = 0;
  std::string text;

  bool next() {
    if (!std::getline(in, text)) return false;
    ++line;
    return true;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw std::runtime_error(file.string() + ":" + std::to_string(line) + ": " + what);
  }
  void expect(const std::string& prefix) {
    if (!next()) fail("truncated frame: expected '" + prefix + "'");
    if (text.rfind(prefix, 0) != 0) fail("expected '" + prefix + "', found '" + text + "'");
  }
  long integer() {
    if (!next()) fail("truncated frame: expected an integer");
    char* end = nullptr;
    errno = 0;
    const long v = std::strtol(text.c_str(), &end, 10);
    if (end == text.c_str() || errno != 0 || *end != '\0') fail("not an integer: '" + text + "'");
    return v;
  }
};

std::vector<std::string> words(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> w;
  for (std::string x; in >> x;)
    w.push_back(x);
  return w;
}

double number(const LineReader& r, const std::string& w) {
  char* end = nullptr;
  const double v = std::strtod(w.c_str(), &end);
  if (end == w.c_str() || *end != '\0' || !std::isfinite(v)) r.fail("not a finite number: '" + w + "'");
  return v;
}

void read_atoms(LineReader& r, LiggghtsDump& d, LiggghtsDumpFrame& f, long n) {
  r.expect("ITEM: ATOMS");
  std::vector<std::string> cols = words(r.text.substr(std::strlen("ITEM: ATOMS")));
  if (cols.empty() || cols.front() != "id") r.fail("the first ATOMS column must be 'id'");
  cols.erase(cols.begin());
  if (d.frames.empty())
    d.columns = cols;
  else if (cols != d.columns)
    r.fail("the ATOMS columns changed between frames");
  for (long a = 0; a < n; ++a) {
    if (!r.next())
      r.fail("truncated frame: " + std::to_string(n) + " atoms announced, " + std::to_string(a) + " found");
    const std::vector<std::string> w = words(r.text);
    if (w.size() != cols.size() + 1)
      r.fail("expected " + std::to_string(cols.size() + 1) + " values, found " + std::to_string(w.size()));
    std::vector<double> v;
    v.reserve(cols.size());
    for (std::size_t k = 1; k < w.size(); ++k)
      v.push_back(number(r, w[k]));
    const long id = std::lround(number(r, w[0]));
    if (!f.atoms.emplace(id, std::move(v)).second)
      r.fail("atom " + std::to_string(id) + " twice in one frame");
  }
}
} // namespace

LiggghtsDump read_liggghts_dump(const std::filesystem::path& file) {
  LineReader r{std::ifstream(file), file, 0, {}};
  if (!r.in)
    throw std::runtime_error(file.string() + ": cannot open the LIGGGHTS dump: " + std::strerror(errno));
  LiggghtsDump d;
  while (r.next()) {
    if (r.text.empty()) continue;
    if (r.text.rfind("ITEM: TIMESTEP", 0) != 0) r.fail("expected 'ITEM: TIMESTEP', found '" + r.text + "'");
    LiggghtsDumpFrame f;
    f.step = r.integer();
    r.expect("ITEM: NUMBER OF ATOMS");
    const long n = r.integer();
    if (n < 0) r.fail("negative atom count");
    r.expect("ITEM: BOX BOUNDS");
    for (int k = 0; k < 3; ++k)
      if (!r.next()) r.fail("truncated frame: box bounds");
    read_atoms(r, d, f, n);
    if (!d.frames.empty() && f.step <= d.frames.back().step) r.fail("time steps do not increase");
    d.frames.push_back(std::move(f));
  }
  if (d.frames.empty()) throw std::runtime_error(file.string() + ": no frame in the LIGGGHTS dump");
  return d;
}

namespace {
struct Columns {
  std::size_t x, z, vx, vz, wy, fx, fz, m;
};
Columns find_columns(const LiggghtsDump& d, const std::filesystem::path& file) {
  auto at = [&](const char* name) {
    const auto i = std::find(d.columns.begin(), d.columns.end(), name);
    if (i == d.columns.end())
      throw std::runtime_error(file.string() + ": the dump has no column '" + name + "'");
    return static_cast<std::size_t>(i - d.columns.begin());
  };
  return {at("x"), at("z"), at("vx"), at("vz"), at("omegay"), at("fx"), at("fz"), at("mass")};
}
const std::vector<double>& atom(const LiggghtsDumpFrame& f, long id, const std::filesystem::path& file) {
  const auto i = f.atoms.find(id);
  if (i == f.atoms.end())
    throw std::runtime_error(file.string() + ": atom " + std::to_string(id) + " missing at step " +
                             std::to_string(f.step) + " (it left the box?)");
  return i->second;
}
} // namespace

std::vector<ContactTraceRow> liggghts_contact_rows(const LiggghtsDump& dump, const ContactCase& c,
                                                   const std::filesystem::path& file) {
  const Columns k = find_columns(dump, file);
  const bool wall = c.partner == PartnerKind::wall;
  std::vector<ContactTraceRow> rows;
  rows.reserve(dump.frames.size());
  for (const LiggghtsDumpFrame& f : dump.frames) {
    const std::vector<double>& a = atom(f, 1, file);
    double nx = 0, nz = 1, delta = c.radius - a[k.z];
    if (!wall) { // the normal from the partner's centre to the mover's (y = 0 by symmetry)
      const std::vector<double>& b = atom(f, 2, file);
      const double dx = a[k.x] - b[k.x], dz = a[k.z] - b[k.z], dist = std::hypot(dx, dz);
      nx = dx / dist, nz = dz / dist;
      delta = c.radius + c.partner_radius - dist;
    }
    // LIGGGHTS' f holds fix gravity's m g (post_force); our rows hold contact forces only.
    const double fx = a[k.fx], fz = a[k.fz] + a[k.m] * c.gravity;
    ContactTraceRow row{};
    row.t = static_cast<double>(f.step) * c.dt;
    row.delta_n = std::max(0.0, delta);
    row.f_n = fx * nx + fz * nz;
    row.f_t = fx - row.f_n * nx;
    row.delta_t = std::numeric_limits<double>::quiet_NaN();
    row.v_z = a[k.vz];
    row.v_x = a[k.vx];
    row.omega_y = a[k.wy];
    rows.push_back(row);
  }
  return rows;
}

} // namespace dosator::verification
