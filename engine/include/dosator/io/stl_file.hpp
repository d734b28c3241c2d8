// ASCII STL files (the triangle meshes LIGGGHTS reads with `fix mesh/surface file`): one `solid`, facets
// with their unit normal and three vertices. Written atomically with %.17g (reads back exactly).
//
//   solid <name>
//   facet normal nx ny nz / outer loop / vertex x y z (3x) / endloop / endfacet      per facet
//   endsolid <name>
#pragma once
#include "dosator/core/vec3.hpp"

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace dosator {

struct StlFacet {
  Vec3 normal; // unit normal; the vertices wind counter-clockwise seen from its side
  std::array<Vec3, 3> vertices;
};

struct StlSolid {
  std::string name; // one word
  std::vector<StlFacet> facets;
};

// Atomic; std::runtime_error naming the file on I/O failure.
void write_stl(const std::filesystem::path& path, const StlSolid& solid);
// InputError "file:line: what is wrong" for anything that is not the layout above.
StlSolid read_stl(const std::filesystem::path& path);

} // namespace dosator
