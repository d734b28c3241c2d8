#include "dosator/io/stl_file.hpp"

#include "dosator/error.hpp"
#include "dosator/io/atomic_file.hpp"

#include <cstdio>
#include <fstream>
#include <sstream>

namespace dosator {

namespace {

void put(std::ostream& out, const char* keyword, const Vec3& v) {
  char line[128];
  std::snprintf(line, sizeof line, "%s %.17g %.17g %.17g\n", keyword, v.x, v.y, v.z);
  out << line;
}

// Reads the STL line by line, expecting keywords in order.
class StlReader {
public:
  explicit StlReader(const std::filesystem::path& path) : path_(path), in_(path) {
    if (!in_) throw InputError(path.string() + ": cannot be opened");
  }
  // The next non-blank line split into words; `expected` is its first word.
  std::vector<std::string> next(const std::string& expected) {
    std::string text;
    while (std::getline(in_, text)) {
      ++line_;
      std::istringstream s(text);
      std::vector<std::string> words;
      for (std::string w; s >> w;)
        words.push_back(w);
      if (words.empty()) continue;
      if (words[0] != expected && !(expected == "facet" && words[0] == "endsolid"))
        fail("'" + words[0] + "' where '" + expected + "' was expected");
      return words;
    }
    fail("the file ends where '" + expected + "' was expected");
  }
  Vec3 vector(const std::vector<std::string>& words, std::size_t first) {
    if (words.size() != first + 3) fail("expected 3 numbers after '" + words[first - 1] + "'");
    double v[3];
    for (std::size_t k = 0; k < 3; ++k) {
      std::size_t used = 0;
      try {
        v[k] = std::stod(words[first + k], &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != words[first + k].size()) fail("'" + words[first + k] + "' is not a number");
    }
    return {v[0], v[1], v[2]};
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw InputError(path_.string() + ":" + std::to_string(line_) + ": " + what);
  }

private:
  std::filesystem::path path_;
  std::ifstream in_;
  int line_ = 0;
};

} // namespace

void write_stl(const std::filesystem::path& path, const StlSolid& solid) {
  write_file_atomically(path, [&](std::ostream& out) {
    out << "solid " << solid.name << "\n";
    for (const StlFacet& f : solid.facets) {
      put(out, "facet normal", f.normal);
      out << "outer loop\n";
      for (const Vec3& v : f.vertices)
        put(out, "vertex", v);
      out << "endloop\nendfacet\n";
    }
    out << "endsolid " << solid.name << "\n";
  });
}

StlSolid read_stl(const std::filesystem::path& path) {
  StlReader r(path);
  StlSolid solid;
  const auto head = r.next("solid");
  if (head.size() > 1) solid.name = head[1];
  for (;;) {
    const auto facet = r.next("facet");
    if (facet[0] == "endsolid") break;
    if (facet.size() < 2 || facet[1] != "normal") r.fail("expected 'facet normal'");
    StlFacet f;
    f.normal = r.vector(facet, 2);
    r.next("outer");
    for (Vec3& v : f.vertices)
      v = r.vector(r.next("vertex"), 1);
    r.next("endloop");
    r.next("endfacet");
    solid.facets.push_back(f);
  }
  return solid;
}

} // namespace dosator
