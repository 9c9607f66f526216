// Curves from a file inside a scene: {"file": "model.hair", "format": "hair",
// "name", "shape", "material", "radius", "radius_scale", "scale", "max_strands",
// "end_caps", "up", "tolerance", "transform", "motion"}. The file's curves are built
// directly (no JSON round trip), which keeps a 10^5-strand model quick to load.

#include "scene/curve_file_parser.h"

#include "curves/check.h"
#include "scene/hair_file.h"
#include "scene/imported_curves.h"
#include "scene/motion_parser.h"
#include "scene/pbrt_file.h"

#include <glm/geometric.hpp>

#include <filesystem>

namespace ct::json {

bool isCurveFileEntry(const Node& node) { return node.isObject() && node.json().contains("file"); }

std::vector<CurveDesc> parseCurveFile(const Node& node, std::size_t index,
                                      const MaterialResolver& materials,
                                      const std::function<std::string(const std::string&)>& resolve,
                                      std::vector<MaterialDesc>& sceneMaterials,
                                      std::size_t maxCurves) {
  const ObjectReader r(node,
                       {"file", "format", "name", "shape", "material", "radius", "radius_scale",
                        "scale", "max_strands", "end_caps", "up", "tolerance", "transform",
                        "motion"},
                       "a curve file entry");
  const Node fileNode = r.require("file");
  const std::string fileName = fileNode.string();
  if (fileName.empty()) fileNode.fail("empty file name");
  const std::string path = resolve(fileName);
  ImportFormat format = ImportFormat::Hair;
  if (auto f = r.get("format")) {
    format = static_cast<ImportFormat>(f->choice({"hair", "pbrt"}, "curve file format"));
  } else {
    try {
      format = importFormatFromPath(fileName);
    } catch (const std::invalid_argument& e) {
      fileNode.fail(std::string(e.what()) + " (`format`: \"hair\" or \"pbrt\")");
    }
  }
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    fileNode.fail("curve file `" + fileName + "` not found (looked for " + path + ")");

  ImportOptions options;
  if (auto m = r.get("max_strands"))
    options.maxStrands = static_cast<std::size_t>(m->integer(1, static_cast<std::int64_t>(maxCurves)));
  if (auto s = r.get("scale")) options.scale = s->positive();
  if (auto s = r.get("radius_scale")) options.radiusScale = s->positive();
  if (auto s = r.get("radius")) options.radius = s->positive();

  ImportedCurves imported;
  try {
    imported = importCurves(path, format, options);
  } catch (const HairFileError& e) {
    fileNode.fail(std::string("in curve file: ") + e.what());
  } catch (const PbrtError& e) {
    fileNode.fail(std::string("in curve file: ") + e.what());
  } catch (const std::invalid_argument& e) {
    fileNode.fail(e.what());
  }
  if (imported.curves.size() > maxCurves)
    fileNode.fail("curve file `" + fileName + "` has " + std::to_string(imported.curves.size()) +
                  " curves, more than the " + std::to_string(maxCurves) +
                  " a scene may hold (use `max_strands`)");

  const std::string base = r.string("name", "curve" + std::to_string(index));
  if (base.empty()) r.require("name").fail("a curve name must not be empty");
  std::optional<CurveDesc::Shape> shape;
  if (r.has("shape"))
    shape = static_cast<CurveDesc::Shape>(
        r.choice("shape", {"round", "flat", "ribbon", "polyline"}, 0, "curve shape"));
  std::optional<int> material;
  if (auto m = r.get("material")) material = materials(*m);
  const bool endCaps = r.boolean("end_caps", true);
  std::optional<Vec3> up;
  if (auto u = r.get("up")) {
    up = u->vec3();
    if (glm::length(*up) == 0.0) u->fail("`up` must be non-zero (omit it for a rotation-minimising frame)");
  }
  const double tolerance = r.number("tolerance", 0.0, 0.0);
  std::optional<Affine> transform;
  if (auto t = r.get("transform")) transform = parseTransform(*t);
  // One trajectory for the whole model: every strand moves with the same rigid frame (their
  // points, after `transform`, are local to it), so they share it.
  std::shared_ptr<const MotionPath> motion;
  if (auto m = r.get("motion")) motion = parseMotion(*m);

  // Strand colours -> one diffuse material each (the importer already merged equal ones).
  const int firstColor = static_cast<int>(sceneMaterials.size());
  if (!material) {
    for (std::size_t i = 0; i < imported.colors.size(); ++i) {
      MaterialDesc m;
      m.name = base + "/color" + std::to_string(i);
      m.color = imported.colors[i];
      sceneMaterials.push_back(std::move(m));
    }
  }

  const SourceLoc loc = node.loc();
  std::vector<CurveDesc> out;
  out.reserve(imported.curves.size());
  for (std::size_t k = 0; k < imported.curves.size(); ++k) {
    ImportedCurve& ic = imported.curves[k];
    if (transform) {
      for (Vec3& p : ic.points) p = transform->applyPoint(p);
      if (ic.up != Vec3(0.0)) ic.up = glm::normalize(transform->applyVector(ic.up));
    }
    CurveDesc d;
    d.name = base + "/" + std::to_string(k);
    try {
      d.curve = buildImportedCurve(ic);
    } catch (const CurveError& e) {
      fileNode.fail("curve " + std::to_string(k) + " of `" + fileName + "`" +
                    (ic.line > 0 ? " (line " + std::to_string(ic.line) + ")" : std::string()) +
                    ": " + e.what());
    }
    CT_CHECK(d.curve != nullptr);
    std::vector<Vec3>().swap(ic.points);  // the curve holds its own copy; keep the peak low
    d.shape = shape.value_or(ic.shape);
    d.radius = std::move(ic.radius);
    d.endCaps = endCaps;
    d.ribbonUp = up.value_or(ic.up);
    d.material = material ? *material : (ic.color >= 0 ? firstColor + ic.color : 0);
    d.tolerance = tolerance;
    d.motion = motion;
    d.loc = loc;
    out.push_back(std::move(d));
  }
  return out;
}

}  // namespace ct::json
