#include "scene/obj_reader.h"

#include "scene/file_text.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>

namespace ct {

namespace {

constexpr std::size_t kMaxVertices = 50'000'000;  ///< fails before absurd allocations
/// Room for kMaxVertices vertex lines and their faces, and no more in memory at once.
constexpr std::uintmax_t kMaxFileBytes = std::uintmax_t(4) << 30;

std::string format(const std::string& file, int line, const std::string& message) {
  return line > 0 ? file + ":" + std::to_string(line) + ": " + message : file + ": " + message;
}

/// Splits on spaces and tabs.
std::vector<std::string> words(const std::string& line) {
  std::vector<std::string> w;
  std::istringstream s(line);
  std::string word;
  while (s >> word) w.push_back(word);
  return w;
}

bool parseDouble(const std::string& s, double& out) {
  errno = 0;
  char* end = nullptr;
  out = std::strtod(s.c_str(), &end);
  return end != s.c_str() && *end == '\0' && errno != ERANGE && std::isfinite(out);
}

}  // namespace

ObjError::ObjError(std::string file, int line, const std::string& message)
    : std::runtime_error(format(file, line, message)), m_line(line), m_detail(message) {}

TriangleMesh parseObj(const std::string& text, const std::string& file) {
  TriangleMesh mesh;
  std::istringstream in(text);
  std::string line;
  int lineNo = 0;
  while (std::getline(in, line)) {
    ++lineNo;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (const std::size_t hash = line.find('#'); hash != std::string::npos) line.erase(hash);
    const std::vector<std::string> w = words(line);
    if (w.empty()) continue;
    if (w[0] == "v") {
      // x y z [w]; the optional weight is ignored (no rational geometry here).
      if (w.size() < 4 || w.size() > 5)
        throw ObjError(
            file, lineNo,
            "a vertex needs 3 coordinates (`v x y z`), got " + std::to_string(w.size() - 1));
      Vec3 p;
      for (int k = 0; k < 3; ++k) {
        if (!parseDouble(w[static_cast<std::size_t>(k) + 1], p[k]))
          throw ObjError(file, lineNo,
                         "vertex coordinate `" + w[static_cast<std::size_t>(k) + 1] +
                             "` is not a finite number");
      }
      if (mesh.vertices.size() >= kMaxVertices)
        throw ObjError(file, lineNo, "more than " + std::to_string(kMaxVertices) + " vertices");
      mesh.vertices.push_back(p);
    } else if (w[0] == "f") {
      if (w.size() < 4)
        throw ObjError(file, lineNo,
                       "a face needs at least 3 vertices, got " + std::to_string(w.size() - 1));
      std::vector<std::uint32_t> face;
      for (std::size_t k = 1; k < w.size(); ++k) {
        const std::string idx = w[k].substr(0, w[k].find('/'));
        errno = 0;
        char* end = nullptr;
        const long long v = std::strtoll(idx.c_str(), &end, 10);
        if (idx.empty() || *end != '\0' || errno == ERANGE || v == 0)
          throw ObjError(file, lineNo, "bad vertex index `" + w[k] + "`");
        // Positive indices are 1-based; negative ones count back from the last vertex so far.
        const long long count = static_cast<long long>(mesh.vertices.size());
        const long long resolved = v > 0 ? v - 1 : count + v;
        if (resolved < 0 || resolved >= count)
          throw ObjError(file, lineNo,
                         "vertex index " + idx + " is out of range (" + std::to_string(count) +
                             " vertices so far)");
        face.push_back(static_cast<std::uint32_t>(resolved));
      }
      for (std::size_t k = 1; k + 1 < face.size(); ++k)
        mesh.triangles.push_back({face[0], face[k], face[k + 1]});
    }
  }
  return mesh;
}

TriangleMesh readObj(const std::string& path) {
  const FileText file = readFileText(path, kMaxFileBytes);
  if (file.status != FileText::Status::Ok) throw ObjError(path, 0, file.problem("mesh file"));
  return parseObj(file.text, path);
}

}  // namespace ct
