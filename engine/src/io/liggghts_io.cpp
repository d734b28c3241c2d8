#include "dosator/io/liggghts_io.hpp"

#include "dosator/error.hpp"
#include "dosator/io/atomic_file.hpp"
#include "dosator/io/paths.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string_view>
#include <unordered_map>

namespace dosator {

namespace {

// One line of the file: its number, the text before any '#', split at whitespace.
struct Line {
  int number = 0;
  std::vector<std::string_view> tokens;
};

bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

std::vector<std::string_view> tokenize(std::string_view text) {
  std::vector<std::string_view> out;
  if (const std::size_t hash = text.find('#'); hash != std::string_view::npos) text = text.substr(0, hash);
  std::size_t k = 0;
  while (k < text.size()) {
    while (k < text.size() && is_space(text[k]))
      ++k;
    const std::size_t start = k;
    while (k < text.size() && !is_space(text[k]))
      ++k;
    if (k > start) out.push_back(text.substr(start, k - start));
  }
  return out;
}

class Parser {
public:
  Parser(std::string source, std::string text) : source_(std::move(source)), text_(std::move(text)) {
    std::size_t start = 0;
    int number = 0;
    while (start < text_.size()) {
      std::size_t end = text_.find('\n', start);
      if (end == std::string::npos) end = text_.size();
      lines_.push_back({++number, tokenize(std::string_view(text_).substr(start, end - start))});
      if (number == 1) title_ = text_.substr(start, end - start);
      start = end + 1;
    }
  }

  LiggghtsData parse() {
    if (lines_.empty())
      throw InputError(source_ + ": the file is empty (a LIGGGHTS data file starts with a title line)");
    LiggghtsData d;
    d.title = title_;
    while (!d.title.empty() && (d.title.back() == '\r' || d.title.back() == ' '))
      d.title.pop_back();
    std::size_t k = 1; // line 1 is the title
    bool have_atoms_count = false, have_types = false, have_atoms = false;
    bool have_bounds[3] = {false, false, false};
    std::int64_t atom_count = 0;
    const Line* count_line = nullptr;
    // Header: until the first section keyword.
    for (; k < lines_.size(); ++k) {
      const Line& l = lines_[k];
      const auto& t = l.tokens;
      if (t.empty()) continue;
      if (is_section(t)) break;
      if (t.size() == 2 && t[1] == "atoms") {
        atom_count = integer(l, t[0], "the atom count");
        if (atom_count < 1) fail(l, "the atom count must be at least 1");
        count_line = &l;
        have_atoms_count = true;
      } else if (t.size() == 3 && t[1] == "atom" && t[2] == "types") {
        const std::int64_t n = integer(l, t[0], "the number of atom types");
        if (n < 1 || n > 65535) fail(l, "the number of atom types must be 1 .. 65535");
        d.atom_types = static_cast<int>(n);
        have_types = true;
      } else if (t.size() == 4 && bounds_axis(t) >= 0) {
        const int a = bounds_axis(t);
        const double lo = real(l, t[0], std::string(t[2])), hi = real(l, t[1], std::string(t[3]));
        if (!(hi > lo)) fail(l, std::string(t[3]) + " must be greater than " + std::string(t[2]));
        d.lo[a] = lo;
        d.hi[a] = hi;
        have_bounds[a] = true;
      } else if (t.size() == 6 && t[3] == "xy" && t[4] == "xz" && t[5] == "yz") {
        fail(l, "triclinic boxes (xy xz yz) are not supported: a bed box is orthogonal");
      } else if (t.size() >= 2 && is_count_of_other(t)) {
        if (integer(l, t[0], "a count") != 0)
          fail(l, "'" + joined(t, 1) + "' are not supported: only spheres (atom_style granular) can be read");
      } else {
        fail(l,
             "unrecognised header line '" + joined(t, 0) +
                 "' (expected 'N atoms', 'N atom types', 'lo hi xlo xhi' and the like, or a section name)");
      }
    }
    // Sections.
    std::unordered_map<std::int64_t, std::size_t> index; // id -> atom
    while (k < lines_.size()) {
      const Line& l = lines_[k];
      const auto& t = l.tokens;
      if (t.empty()) {
        ++k;
        continue;
      }
      if (!is_section(t))
        fail(l, "expected a section name (Atoms, Velocities), found '" + joined(t, 0) + "'");
      const std::string name = joined(t, 0);
      if (name == "Atoms") {
        if (have_atoms) fail(l, "a second Atoms section");
        if (!have_atoms_count) fail(l, "the header has no 'N atoms' line before the Atoms section");
        static const char* const bounds[3] = {"xlo xhi", "ylo yhi", "zlo zhi"};
        const int missing = !have_bounds[0] ? 0 : !have_bounds[1] ? 1 : !have_bounds[2] ? 2 : -1;
        if (missing >= 0)
          fail(l, std::string("the header has no '") + bounds[missing] + "' line before the Atoms section");
        check_atom_count(*count_line, atom_count);
        k = read_atoms(k + 1, l, static_cast<std::size_t>(atom_count), have_types ? d.atom_types : 0, d,
                       index);
        have_atoms = true;
      } else if (name == "Velocities") {
        if (!have_atoms) fail(l, "the Velocities section must come after the Atoms section");
        if (d.has_velocities) fail(l, "a second Velocities section");
        k = read_velocities(k + 1, l, d, index);
        d.has_velocities = true;
      } else {
        fail(l, "section '" + name + "' is not supported (only Atoms and Velocities of atom_style granular)");
      }
    }
    if (!have_atoms) {
      if (!have_atoms_count)
        throw InputError(source_ + ": not a LIGGGHTS data file (no 'N atoms' header line)");
      throw InputError(source_ + ": no Atoms section");
    }
    if (!have_types) {
      int max_type = 1;
      for (const LiggghtsAtom& a : d.atoms)
        max_type = std::max(max_type, a.type);
      d.atom_types = max_type;
    }
    return d;
  }

private:
  [[noreturn]] void fail(const Line& l, const std::string& what) const {
    throw InputError(source_ + ":" + std::to_string(l.number) + ": " + what);
  }

  // Every atom is a line of at least 7 numbers ("1 1 1 1 1 1 1\n", 14 bytes), so a count the file cannot
  // hold is refused here, before memory for it is reserved (4000000000 atoms: std::bad_alloc otherwise).
  void check_atom_count(const Line& l, std::int64_t count) const {
    constexpr std::int64_t min_line_bytes = 14;
    const auto bytes = static_cast<std::int64_t>(text_.size());
    if (count > bytes / min_line_bytes)
      fail(l, "the header says " + std::to_string(count) + " atoms, more than a file of " +
                  std::to_string(bytes) + " bytes can hold (an atom line has at least " +
                  std::to_string(min_line_bytes) + ")");
  }

  static std::string joined(const std::vector<std::string_view>& t, std::size_t from) {
    std::string s;
    for (std::size_t k = from; k < t.size(); ++k) {
      if (!s.empty()) s += ' ';
      s += t[k];
    }
    return s;
  }

  // A line naming a section: a capitalised word or two ("Atoms", "Velocities", "Pair Coeffs"), not a number.
  static bool is_section(const std::vector<std::string_view>& t) {
    if (t.empty() || t.size() > 3) return false;
    for (std::string_view w : t)
      if (w.empty() || !((w[0] >= 'A' && w[0] <= 'Z') || (w[0] >= 'a' && w[0] <= 'z'))) return false;
    return t[0][0] >= 'A' && t[0][0] <= 'Z';
  }

  static int bounds_axis(const std::vector<std::string_view>& t) {
    static const char* const names[3][2] = {{"xlo", "xhi"}, {"ylo", "yhi"}, {"zlo", "zhi"}};
    for (int a = 0; a < 3; ++a)
      if (t[2] == names[a][0] && t[3] == names[a][1]) return a;
    return -1;
  }

  // "N bonds", "N bond types", "N extra bond per atom", "N ellipsoids", ...: other header counts.
  static bool is_count_of_other(const std::vector<std::string_view>& t) {
    static const std::string_view words[] = {"bonds",    "angles",    "dihedrals", "impropers", "ellipsoids",
                                             "lines",    "triangles", "bodies",    "bond",      "angle",
                                             "dihedral", "improper",  "extra"};
    for (std::string_view w : words)
      if (t[1] == w) return true;
    return false;
  }

  std::int64_t integer(const Line& l, std::string_view s, const std::string& what) const {
    std::int64_t v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc{} || end != s.data() + s.size())
      fail(l, what + " '" + std::string(s) + "' is not an integer");
    return v;
  }

  double real(const Line& l, std::string_view s, const std::string& what) const {
    if (!s.empty() && s[0] == '+') s.remove_prefix(1);
    double v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
    if (ec != std::errc{} || end != s.data() + s.size())
      fail(l, what + " '" + std::string(s) + "' is not a number");
    if (!std::isfinite(v)) fail(l, what + " '" + std::string(s) + "' is not finite");
    return v;
  }

  // Reads `count` non-blank lines from line index k; returns the index after the last one.
  template <class Row>
  std::size_t rows(std::size_t k, const Line& header, std::size_t count, const char* section, Row row) const {
    std::size_t done = 0;
    for (; done < count && k < lines_.size(); ++k) {
      if (lines_[k].tokens.empty()) continue;
      if (is_section(lines_[k].tokens))
        fail(lines_[k], std::string(section) + " section ends after " + std::to_string(done) + " of " +
                            std::to_string(count) + " lines (the header says " + std::to_string(count) +
                            " atoms)");
      row(lines_[k]);
      ++done;
    }
    if (done < count)
      fail(header, std::string(section) + " section has " + std::to_string(done) + " of " +
                       std::to_string(count) + " lines (the file ends)");
    return k;
  }

  std::size_t read_atoms(std::size_t k, const Line& header, std::size_t count, int types, LiggghtsData& d,
                         std::unordered_map<std::int64_t, std::size_t>& index) const {
    d.atoms.reserve(count);
    return rows(k, header, count, "Atoms", [&](const Line& l) {
      const auto& t = l.tokens;
      if (t.size() != 7 && t.size() != 10)
        fail(l, "Atoms: expected 7 values (id type diameter density x y z) or 10 (with image flags ix iy "
                "iz), found " +
                    std::to_string(t.size()));
      LiggghtsAtom a;
      a.line = l.number;
      a.id = integer(l, t[0], "atom id");
      if (a.id < 1) fail(l, "atom id " + std::to_string(a.id) + " must be positive");
      const std::int64_t type = integer(l, t[1], "atom type");
      if (type < 1 || (types > 0 && type > types) || type > 65535)
        fail(l, "atom type " + std::to_string(type) + " is outside 1 .. " +
                    std::to_string(types > 0 ? types : 65535));
      a.type = static_cast<int>(type);
      a.diameter = real(l, t[2], "diameter");
      if (!(a.diameter > 0)) fail(l, "diameter " + std::string(t[2]) + " must be positive");
      a.density = real(l, t[3], "density");
      if (!(a.density > 0)) fail(l, "density " + std::string(t[3]) + " must be positive");
      for (int c = 0; c < 3; ++c)
        a.position[c] = real(l, t[4 + static_cast<std::size_t>(c)], std::string(1, "xyz"[c]));
      if (t.size() == 10)
        for (std::size_t c = 7; c < 10; ++c)
          (void)integer(l, t[c], "image flag");
      if (!index.emplace(a.id, d.atoms.size()).second)
        fail(l, "atom id " + std::to_string(a.id) + " appears twice (first on line " +
                    std::to_string(d.atoms[index[a.id]].line) + ")");
      d.atoms.push_back(a);
    });
  }

  std::size_t read_velocities(std::size_t k, const Line& header, LiggghtsData& d,
                              const std::unordered_map<std::int64_t, std::size_t>& index) const {
    std::vector<int> seen(d.atoms.size(), 0);
    return rows(k, header, d.atoms.size(), "Velocities", [&](const Line& l) {
      const auto& t = l.tokens;
      if (t.size() != 7)
        fail(l, "Velocities: expected 7 values (id vx vy vz wx wy wz), found " + std::to_string(t.size()));
      const std::int64_t id = integer(l, t[0], "atom id");
      const auto it = index.find(id);
      if (it == index.end()) fail(l, "atom id " + std::to_string(id) + " is not in the Atoms section");
      if (seen[it->second] != 0)
        fail(l, "atom id " + std::to_string(id) + " has a second velocity (first on line " +
                    std::to_string(seen[it->second]) + ")");
      seen[it->second] = l.number;
      LiggghtsAtom& a = d.atoms[it->second];
      static const char* const names[6] = {"vx", "vy", "vz", "wx", "wy", "wz"};
      for (int c = 0; c < 3; ++c) {
        a.velocity[c] = real(l, t[1 + static_cast<std::size_t>(c)], names[c]);
        a.angular_velocity[c] = real(l, t[4 + static_cast<std::size_t>(c)], names[3 + c]);
      }
    });
  }

  std::string source_, text_, title_;
  std::vector<Line> lines_;
};

} // namespace

LiggghtsData read_liggghts_data(const std::filesystem::path& path) {
  require_regular_if_exists(path, "the LIGGGHTS data file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string() + ": cannot open the file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) throw InputError(path.string() + ": cannot read the file");
  Parser p(path.string(), buffer.str());
  return p.parse();
}

void write_liggghts_data(const std::filesystem::path& path, const LiggghtsData& d) {
  if (d.title.find('\n') != std::string::npos)
    throw std::invalid_argument("LIGGGHTS data file title must be one line");
  write_file_atomically(path, [&](std::ostream& out) {
    char b[512];
    out << d.title << "\n\n" << d.atoms.size() << " atoms\n" << d.atom_types << " atom types\n\n";
    static const char* const names[3][2] = {{"xlo", "xhi"}, {"ylo", "yhi"}, {"zlo", "zhi"}};
    for (int a = 0; a < 3; ++a) {
      std::snprintf(b, sizeof b, "%.17g %.17g %s %s\n", d.lo[a], d.hi[a], names[a][0], names[a][1]);
      out << b;
    }
    out << "\nAtoms\n\n";
    for (const LiggghtsAtom& a : d.atoms) {
      std::snprintf(b, sizeof b, "%lld %d %.17g %.17g %.17g %.17g %.17g 0 0 0\n",
                    static_cast<long long>(a.id), a.type, a.diameter, a.density, a.position.x, a.position.y,
                    a.position.z);
      out << b;
    }
    if (d.has_velocities) {
      out << "\nVelocities\n\n";
      for (const LiggghtsAtom& a : d.atoms) {
        std::snprintf(b, sizeof b, "%lld %.17g %.17g %.17g %.17g %.17g %.17g\n", static_cast<long long>(a.id),
                      a.velocity.x, a.velocity.y, a.velocity.z, a.angular_velocity.x, a.angular_velocity.y,
                      a.angular_velocity.z);
        out << b;
      }
    }
  });
}

} // namespace dosator
