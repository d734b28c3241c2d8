#include "dosator/io/vtk_output.hpp"

#include "dosator/io/atomic_file.hpp"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace dosator {
namespace {

// Numbers are formatted with snprintf (locale-independent for %g in the "C" locale the program runs in,
// and independent of stream state).
void put_real(std::ostream& out, double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", v);
  out << buffer;
}

void put_vec3(std::ostream& out, const Vec3& v) {
  put_real(out, v.x);
  out << ' ';
  put_real(out, v.y);
  out << ' ';
  put_real(out, v.z);
}

std::string xml_escape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
    case '&':
      out += "&amp;";
      break;
    case '<':
      out += "&lt;";
      break;
    case '>':
      out += "&gt;";
      break;
    case '"':
      out += "&quot;";
      break;
    case '\'':
      out += "&apos;";
      break;
    default:
      out += c;
    }
  }
  return out;
}

constexpr std::size_t values_per_line = 6;

template <class T, class Put>
void data_array(std::ostream& out, const char* type, const char* name, int components,
                const std::vector<T>& v, Put put) {
  out << "        <DataArray type=\"" << type << "\"";
  if (name != nullptr) out << " Name=\"" << name << "\"";
  if (components != 1) out << " NumberOfComponents=\"" << components << "\"";
  out << " format=\"ascii\">\n";
  const std::size_t per_line = components == 1 ? values_per_line : 2;
  for (std::size_t k = 0; k < v.size(); ++k) {
    out << (k % per_line == 0 ? "          " : " ");
    put(out, v[k]);
    if (k % per_line == per_line - 1 || k + 1 == v.size()) out << '\n';
  }
  out << "        </DataArray>\n";
}

void header(std::ostream& out, std::size_t points, std::size_t cells) {
  out << "<?xml version=\"1.0\"?>\n"
         "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
         "header_type=\"UInt64\">\n"
         "  <UnstructuredGrid>\n"
         "    <Piece NumberOfPoints=\""
      << points << "\" NumberOfCells=\"" << cells << "\">\n";
}

void points_and_cells(std::ostream& out, const std::vector<Vec3>& points,
                      const std::vector<std::int64_t>& connectivity, const std::vector<std::int64_t>& offsets,
                      const std::vector<std::uint8_t>& types) {
  out << "      <Points>\n";
  data_array(out, "Float64", "Points", 3, points, put_vec3);
  out << "      </Points>\n"
         "      <Cells>\n";
  auto put_int = [](std::ostream& o, auto v) { o << static_cast<long long>(v); };
  data_array(out, "Int64", "connectivity", 1, connectivity, put_int);
  data_array(out, "Int64", "offsets", 1, offsets, put_int);
  data_array(out, "UInt8", "types", 1, types, put_int);
  out << "      </Cells>\n"
         "    </Piece>\n"
         "  </UnstructuredGrid>\n"
         "</VTKFile>\n";
}

constexpr std::uint8_t vtk_vertex = 1, vtk_triangle = 5;

} // namespace

void write_particles_vtu(const std::filesystem::path& path, const Particles& p) {
  const std::size_t n = p.size();
  if (p.radius.size() != n || p.velocity.size() != n || p.angular_velocity.size() != n || p.id.size() != n ||
      p.material.size() != n)
    throw std::invalid_argument(path.string() + ": particle arrays of different lengths");
  std::vector<double> diameter(n);
  for (std::size_t i = 0; i < n; ++i)
    diameter[i] = 2.0 * p.radius[i];
  std::vector<std::int64_t> connectivity(n), offsets(n);
  for (std::size_t i = 0; i < n; ++i) {
    connectivity[i] = static_cast<std::int64_t>(i);
    offsets[i] = static_cast<std::int64_t>(i + 1);
  }
  const std::vector<std::uint8_t> types(n, vtk_vertex);
  write_file_atomically(path, [&](std::ostream& out) {
    header(out, n, n);
    out << "      <PointData Scalars=\"radius\" Vectors=\"velocity\">\n";
    data_array(out, "Float64", "radius", 1, p.radius, put_real);
    data_array(out, "Float64", "diameter", 1, diameter, put_real);
    data_array(out, "Float64", "velocity", 3, p.velocity, put_vec3);
    data_array(out, "Float64", "angular_velocity", 3, p.angular_velocity, put_vec3);
    data_array(out, "UInt64", "id", 1, p.id, [](std::ostream& o, std::uint64_t v) { o << v; });
    data_array(out, "UInt16", "material", 1, p.material, [](std::ostream& o, std::uint16_t v) { o << v; });
    out << "      </PointData>\n";
    points_and_cells(out, p.position, connectivity, offsets, types);
  });
}

void write_mesh_vtu(const std::filesystem::path& path, const std::vector<Vec3>& vertices,
                    const std::vector<std::array<int, 3>>& triangles) {
  std::vector<std::int64_t> connectivity, offsets;
  connectivity.reserve(3 * triangles.size());
  offsets.reserve(triangles.size());
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    for (int v : triangles[t]) {
      if (v < 0 || static_cast<std::size_t>(v) >= vertices.size())
        throw std::invalid_argument(path.string() + ": triangle " + std::to_string(t) + " refers to vertex " +
                                    std::to_string(v) + " of " + std::to_string(vertices.size()));
      connectivity.push_back(v);
    }
    offsets.push_back(static_cast<std::int64_t>(connectivity.size()));
  }
  const std::vector<std::uint8_t> types(triangles.size(), vtk_triangle);
  write_file_atomically(path, [&](std::ostream& out) {
    header(out, vertices.size(), triangles.size());
    points_and_cells(out, vertices, connectivity, offsets, types);
  });
}

// ---- .pvd collections -------------------------------------------------------------------------------------

std::string pvd_text(const std::vector<PvdCollection::Entry>& entries) {
  std::string s = "<?xml version=\"1.0\"?>\n"
                  "<VTKFile type=\"Collection\" version=\"1.0\" byte_order=\"LittleEndian\">\n"
                  "  <Collection>\n";
  char time[32];
  for (const auto& e : entries) {
    std::snprintf(time, sizeof time, "%.17g", e.time);
    s += "    <DataSet timestep=\"" + std::string(time) + "\" group=\"\" part=\"0\" file=\"" +
         xml_escape(e.file) + "\"/>\n";
  }
  s += "  </Collection>\n"
       "</VTKFile>\n";
  return s;
}

namespace {

std::string xml_unescape(const std::string& s) {
  static const std::pair<const char*, char> names[] = {
      {"&amp;", '&'}, {"&lt;", '<'}, {"&gt;", '>'}, {"&quot;", '"'}, {"&apos;", '\''}};
  std::string out;
  for (std::size_t k = 0; k < s.size(); ++k) {
    bool named = false;
    for (const auto& [name, c] : names)
      if (s.compare(k, std::char_traits<char>::length(name), name) == 0) {
        out += c;
        k += std::char_traits<char>::length(name) - 1;
        named = true;
        break;
      }
    if (!named) out += s[k];
  }
  return out;
}

// The value of attribute `name="..."` in `line`, or false.
bool attribute(const std::string& line, const std::string& name, std::string& value) {
  const std::string key = " " + name + "=\"";
  const std::size_t start = line.find(key);
  if (start == std::string::npos) return false;
  const std::size_t end = line.find('"', start + key.size());
  if (end == std::string::npos) return false;
  value = line.substr(start + key.size(), end - start - key.size());
  return true;
}

std::vector<PvdCollection::Entry> read_entries(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) return {};
  std::ostringstream text;
  text << in.rdbuf();
  return pvd_entries(text.str());
}

} // namespace

std::vector<PvdCollection::Entry> pvd_entries(const std::string& text) {
  std::vector<PvdCollection::Entry> entries;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    std::string time, file;
    if (line.find("<DataSet ") == std::string::npos || !attribute(line, "timestep", time) ||
        !attribute(line, "file", file) || line.find("/>") == std::string::npos)
      continue;
    char* end = nullptr;
    const double t = std::strtod(time.c_str(), &end);
    if (end == time.c_str() || *end != '\0') continue;
    entries.push_back({t, xml_unescape(file)});
  }
  return entries;
}

PvdCollection::PvdCollection(std::filesystem::path directory) : directory_(std::move(directory)) {}

std::string PvdCollection::record(const std::filesystem::path& file) const {
  const std::filesystem::path relative = file.lexically_relative(directory_);
  if (!relative.empty() && *relative.begin() != ".." && relative != ".") return relative.generic_string();
  return file.generic_string();
}

void PvdCollection::add_particles(double time, const std::filesystem::path& file) {
  std::vector<Entry> next = particles_;
  next.push_back({time, record(file)});
  const std::string text = pvd_text(next);
  write_file_atomically(particles_pvd(), [&](std::ostream& out) { out << text; });
  particles_ = std::move(next); // recorded only once it is on disk
}

void PvdCollection::continue_until(double time) {
  const auto earlier = [time](std::vector<Entry> entries) {
    std::erase_if(entries, [time](const Entry& e) { return !(e.time <= time); });
    return entries;
  };
  particles_ = earlier(read_entries(particles_pvd()));
  tube_ = earlier(read_entries(tube_pvd()));
}

void PvdCollection::add_tube(double time, const std::filesystem::path& file) {
  std::vector<Entry> next = tube_;
  next.push_back({time, record(file)});
  const std::string text = pvd_text(next);
  write_file_atomically(tube_pvd(), [&](std::ostream& out) { out << text; });
  tube_ = std::move(next);
}

} // namespace dosator
