#pragma once
// A small Wavefront OBJ reader: `v` and `f` lines only (faces may be polygons,
// triangulated as fans; indices may be negative, i.e. relative to the end;
// `v/t/n` forms are accepted and only the vertex index is used). Every other
// statement (vn, vt, o, g, s, usemtl, mtllib, l, ...) is ignored.

#include "curves/types.h"

#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace ct {

/// An OBJ problem; what() is "file.obj:LINE: message".
class ObjError : public std::runtime_error {
 public:
  ObjError(std::string file, int line, const std::string& message);
  int line() const { return m_line; }
  const std::string& detail() const { return m_detail; }

 private:
  int m_line;
  std::string m_detail;
};

struct TriangleMesh {
  std::vector<Vec3> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

/// Parses OBJ text; `file` is used in messages only.
TriangleMesh parseObj(const std::string& text, const std::string& file);

/// Reads and parses an OBJ file; ObjError (line 0) when it cannot be opened.
TriangleMesh readObj(const std::string& path);

}  // namespace ct
