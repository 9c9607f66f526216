// The scene file's top level: camera, film, integrator, background, lights,
// materials, objects (curves are in curve_parser.cpp). Every key of every
// object is checked; docs/scene-format.md documents each with its default.

#include "scene/scene_parser.h"

#include "curves/check.h"
#include "scene/curve_file_parser.h"
#include "scene/curve_parser.h"
#include "scene/file_text.h"
#include "scene/json_document.h"
#include "scene/json_reader.h"
#include "scene/motion_parser.h"
#include "scene/obj_reader.h"
#include "scene/suggest.h"

#include <glm/geometric.hpp>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <exception>
#include <filesystem>
#include <optional>
#include <unordered_map>

namespace ct {

namespace {

std::string formatError(const SourceLoc& loc, const std::string& message) {
  std::string s = loc.file.empty() ? std::string("<scene>") : loc.file.str();
  if (loc.line > 0) s += ":" + std::to_string(loc.line) + ":" + std::to_string(loc.column);
  s += ": ";
  if (!loc.path.empty()) s += loc.path + ": ";
  return s + message;
}

}  // namespace

SceneError::SceneError(SourceLoc loc, const std::string& message)
    : std::runtime_error(formatError(loc, message)), m_loc(std::move(loc)), m_detail(message) {}

SceneOverride parseSceneOverride(const std::string& argument) {
  const std::size_t eq = argument.find('=');
  if (eq == std::string::npos)
    throw SceneError(SourceLoc{"--set", "", 0, 0},
                     "expected /json/pointer=value, got `" + argument + "`");
  return SceneOverride{argument.substr(0, eq), argument.substr(eq + 1)};
}

namespace {

using json::Node;
using json::ObjectReader;

// Limits that fail early, before allocations that large input would cause.
constexpr std::int64_t kMaxResolution = kMaxFilmSide;
constexpr std::int64_t kMaxPixels = kMaxFilmPixels;
constexpr std::int64_t kMaxSpp = kMaxFilmSpp;
constexpr std::int64_t kMaxDepth = 1024;
constexpr std::size_t kMaxCurves = 1'000'000;
constexpr std::size_t kMaxObjects = 100'000;
constexpr std::size_t kMaxLights = 10'000;
constexpr std::size_t kMaxMaterials = 10'000;
constexpr std::size_t kMaxOutputs = 64;
constexpr std::uintmax_t kMaxFileBytes = 512u * 1024u * 1024u;

/// Everything the section parsers share.
struct Context {
  const json::Document& doc;
  std::filesystem::path baseDir;  ///< relative file names are resolved against the scene's folder
  std::vector<std::string> materialNames;

  std::string resolve(const std::string& file) const {
    const std::filesystem::path p(file);
    return (p.is_absolute() ? p : (baseDir / p)).lexically_normal().string();
  }

  int material(const Node& n) const {
    const std::string name = n.string();
    for (std::size_t i = 0; i < materialNames.size(); ++i)
      if (materialNames[i] == name) return static_cast<int>(i);
    n.fail("unknown material `" + name + "`" + didYouMean(name, materialNames) +
           " (defined: " + quotedList(materialNames, ", ") + ")");
  }
};

Vec3 nonZero(const Node& n, const char* what) {
  const Vec3 v = n.vec3();
  if (glm::length(v) == 0.0) n.fail(std::string(what) + " must be a non-zero vector");
  return v;
}

/// The camera's `path` and `look` (motion_parser.cpp); false when it has no path.
bool parseCameraMotion(const ObjectReader& r, CameraDesc& c) {
  if (!r.has("path")) {
    for (const char* key : {"path_time", "path_range", "look"})
      if (auto k = r.get(key)) k->fail(std::string("`") + key + "` applies only to a camera with a `path`");
    return false;
  }
  if (auto eye = r.get("eye")) eye->fail("a camera with a `path` takes its eye from the path; remove `eye`");
  c.path = json::parseCameraPath(r);
  if (auto look = r.get("look")) {
    if (r.has("look_at")) look->fail("give either `look` or `look_at`, not both");
    if (look->isString()) {
      look->choice({"velocity"}, "camera look mode");
      c.look = CameraDesc::Look::Velocity;
    } else {
      c.lookAt = look->vec3();
    }
  }
  return true;
}

CameraDesc parseCamera(const Node& n) {
  const ObjectReader r(
      n,
      {"type", "eye", "look_at", "up", "fov", "height", "aperture", "focus_distance", "path", "path_time",
       "path_range", "look", "shutter"},
      "the camera");
  CameraDesc c;
  c.type = static_cast<CameraDesc::Type>(
      r.choice("type", {"perspective", "orthographic"}, 0, "camera type"));
  c.eye = r.vec3("eye", c.eye);
  c.lookAt = r.vec3("look_at", c.lookAt);
  if (auto up = r.get("up")) c.up = nonZero(*up, "`up`");
  if (auto fov = r.get("fov")) {
    c.fov = fov->number();
    if (!(c.fov > 0.0 && c.fov < 180.0))
      fov->fail("a field of view must be between 0 and 180 degrees (exclusive), got " +
                std::to_string(c.fov));
  }
  if (auto h = r.get("height")) c.height = h->positive();
  c.aperture = r.number("aperture", c.aperture, 0.0);
  c.focusDistance = r.number("focus_distance", c.focusDistance, 0.0);
  if (auto sh = r.get("shutter")) {
    const std::vector<double> v = sh->numbers(2, 2);
    if (!(v[0] <= v[1])) sh->fail("expected [open, close] with open <= close");
    c.shutter = {v[0], v[1]};
  }
  if (parseCameraMotion(r, c)) return c;  // the view is checked per frame (render/camera.cpp)
  const Vec3 view = c.lookAt - c.eye;
  if (glm::length(view) == 0.0) {
    const Node at = r.has("look_at") ? r.require("look_at") : n;
    at.fail("`look_at` must differ from `eye`");
  }
  if (glm::length(glm::cross(glm::normalize(view), glm::normalize(c.up))) < 1e-9) {
    const Node at = r.has("up") ? r.require("up") : n;
    at.fail("`up` must not be parallel to the viewing direction (look_at - eye)");
  }
  return c;
}

AnimationDesc parseAnimation(const Node& n) {
  const ObjectReader r(n, {"fps", "frame"}, "the animation");
  AnimationDesc a;
  if (auto fps = r.get("fps")) a.fps = fps->positive(1e6);
  a.frame = r.number("frame", a.frame, -1e9, 1e9);
  return a;
}

FilmDesc parseFilm(const Node& n) {
  const ObjectReader r(n,
                       {"resolution", "spp", "seed", "exposure", "tonemap", "transparent", "filter",
                        "filter_radius", "outputs", "aovs", "half_float"},
                       "the film");
  FilmDesc f;
  if (auto res = r.get("resolution")) {
    res->requireArray(2, 2);
    f.width = static_cast<int>(res->at(0).integer(1, kMaxResolution));
    f.height = static_cast<int>(res->at(1).integer(1, kMaxResolution));
    if (static_cast<std::int64_t>(f.width) * f.height > kMaxPixels)
      res->fail("a " + std::to_string(f.width) + "x" + std::to_string(f.height) +
                " film has too many pixels (at most " + std::to_string(kMaxPixels) + ")");
  }
  f.spp = static_cast<int>(r.integer("spp", f.spp, 1, kMaxSpp));
  if (auto seed = r.get("seed")) f.seed = seed->unsignedInteger();
  f.exposure = r.number("exposure", f.exposure, -64.0, 64.0);
  f.tonemap =
      static_cast<Tonemap>(r.choice("tonemap", {"none", "clamp", "filmic"}, 2, "tone mapping"));
  f.transparent = r.boolean("transparent", f.transparent);
  f.filter = static_cast<PixelFilter>(
      r.choice("filter", {"box", "gaussian", "blackman_harris"}, 2, "pixel filter"));
  f.filterRadius = f.filter == PixelFilter::Box ? 0.5 : 1.5;
  if (auto fr = r.get("filter_radius")) f.filterRadius = fr->positive(16.0);
  if (auto out = r.get("outputs")) {
    if (out->isString()) {
      f.outputs.push_back(out->string());
    } else {
      out->requireArray(0, kMaxOutputs);
      for (std::size_t i = 0; i < out->size(); ++i) f.outputs.push_back(out->at(i).string());
    }
    for (std::size_t i = 0; i < f.outputs.size(); ++i)
      if (f.outputs[i].empty())
        (out->isString() ? *out : out->at(i)).fail("empty output file name");
  }
  if (auto aovs = r.get("aovs")) {
    aovs->requireArray(0, 16);
    for (std::size_t i = 0; i < aovs->size(); ++i) {
      const auto a = static_cast<Aov>(
          aovs->at(i).choice({"depth", "normal", "albedo", "curve_id", "t", "variance"}, "AOV"));
      if (std::find(f.aovs.begin(), f.aovs.end(), a) != f.aovs.end())
        aovs->at(i).fail("this AOV is listed twice");
      f.aovs.push_back(a);
    }
  }
  f.halfFloat = r.boolean("half_float", f.halfFloat);
  return f;
}

IntegratorDesc parseIntegrator(const Node& n) {
  const ObjectReader r(n, {"type", "max_depth", "debug", "ao_distance"}, "the integrator");
  IntegratorDesc d;
  d.type = static_cast<IntegratorDesc::Type>(
      r.choice("type", {"path", "ao", "debug"}, 0, "integrator type"));
  d.maxDepth = static_cast<int>(r.integer("max_depth", d.maxDepth, 0, kMaxDepth));
  d.debug = static_cast<IntegratorDesc::Debug>(
      r.choice("debug", {"normal", "curve_id", "t", "speed", "curvature"}, 0, "debug mode"));
  if (auto ao = r.get("ao_distance")) d.aoDistance = ao->positive();
  return d;
}

GeometryDesc parseGeometry(const Node& n) {
  const ObjectReader r(n,
                       {"split", "split_length_ratio", "split_max_turn", "split_max_pieces", "split_pieces_per_ray",
                        "split_refine_pieces_per_ray", "chord_tolerance", "chord_pixel_tolerance", "chords_per_ray"},
                       "the geometry settings");
  GeometryDesc g;
  g.split = r.boolean("split", g.split);
  // A ratio the scene chooses is used as given, unless the scene also asks for refinement.
  if (r.get("split_length_ratio")) g.splitRefinePiecesPerRay = 0.0;
  g.splitLengthRatio = r.number("split_length_ratio", g.splitLengthRatio, 0.5, 1e6);
  g.splitMaxTurnDegrees = r.number("split_max_turn", g.splitMaxTurnDegrees, 1.0, 180.0);
  g.splitMaxPieces = static_cast<int>(r.integer("split_max_pieces", g.splitMaxPieces, 1, 64));
  g.splitPiecesPerRay = r.number("split_pieces_per_ray", g.splitPiecesPerRay, 0.0, 1e6);
  if (r.get("split_refine_pieces_per_ray")) {
    g.splitRefinePiecesPerRay = r.number("split_refine_pieces_per_ray", 0.0, 0.0, 1e6);
  }
  g.chordTolerance = r.number("chord_tolerance", g.chordTolerance, 0.0, 1.0);
  g.chordPixelTolerance = r.number("chord_pixel_tolerance", g.chordPixelTolerance, 0.0, 100.0);
  g.chordsPerRay = r.number("chords_per_ray", g.chordsPerRay, 0.0, 1e6);
  return g;
}

const std::vector<std::string> kLightTypes = {"distant", "point", "sphere",
                                              "quad",    "sky",   "environment"};
const std::vector<std::vector<std::string>> kLightKeys = {
    {"direction", "angle"},
    {"position"},
    {"position", "radius"},
    {"position", "edge1", "edge2"},
    {"horizon_color", "zenith_color"},
    {"file", "rotation"},
};

LightDesc parseLight(const Node& n, const Context& ctx, std::size_t defaultType = SIZE_MAX) {
  n.requireObject();
  LightDesc l;
  l.loc = n.loc();
  std::size_t type = defaultType;
  if (auto it = n.json().find("type"); it != n.json().end()) {
    type = Node(n.document(), *it, n.pointer() + "/type").choice(kLightTypes, "light type");
  } else if (type == SIZE_MAX) {
    n.fail("missing key `type` (one of " + quotedList(kLightTypes) + ")");
  }
  std::vector<std::string> allowed = {"type", "color", "intensity"};
  allowed.insert(allowed.end(), kLightKeys[type].begin(), kLightKeys[type].end());
  std::vector<std::string> foreign;
  for (const auto& keys : kLightKeys)
    for (const auto& k : keys)
      if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) foreign.push_back(k);
  const ObjectReader r(n, allowed, "a `" + kLightTypes[type] + "` light", foreign);

  l.type = static_cast<LightDesc::Type>(type);
  l.color = r.color("color", l.color);
  l.intensity = r.number("intensity", l.intensity, 0.0);
  switch (l.type) {
    case LightDesc::Type::Distant:
      if (auto d = r.get("direction")) l.direction = glm::normalize(nonZero(*d, "`direction`"));
      l.angle = r.number("angle", l.angle, 0.0, 180.0);
      break;
    case LightDesc::Type::Point:
      l.position = r.vec3("position", l.position);
      break;
    case LightDesc::Type::Sphere:
      l.position = r.vec3("position", l.position);
      if (auto rad = r.get("radius")) l.radius = rad->positive();
      break;
    case LightDesc::Type::Quad: {
      l.position = r.vec3("position", l.position);
      if (auto e = r.get("edge1")) l.edge1 = nonZero(*e, "`edge1`");
      if (auto e = r.get("edge2")) l.edge2 = nonZero(*e, "`edge2`");
      if (glm::length(glm::cross(l.edge1, l.edge2)) == 0.0)
        n.fail("a quad light's `edge1` and `edge2` must not be parallel");
      break;
    }
    case LightDesc::Type::Sky:
      l.horizonColor = r.color("horizon_color", l.horizonColor);
      l.zenithColor = r.color("zenith_color", l.zenithColor);
      break;
    case LightDesc::Type::Environment: {
      const Node file = r.require("file");
      l.file = ctx.resolve(file.string());
      if (!std::filesystem::is_regular_file(l.file))
        file.fail("environment map `" + file.string() + "` not found (looked for " + l.file + ")");
      l.rotation = r.number("rotation", l.rotation);
      break;
    }
  }
  return l;
}

const std::vector<std::string> kMaterialTypes = {"diffuse", "conductor", "plastic", "emissive", "hair"};
const std::vector<std::vector<std::string>> kMaterialKeys = {
    {}, {"roughness"}, {"roughness", "ior"}, {"emission"},
    {"eumelanin", "pheomelanin", "absorption", "beta_m", "beta_n", "alpha", "ior"}};

/// The fibre keys of a `hair` material (render/hair_bsdf.h); absorption from one of
/// melanin (missing concentrations are 0; none given: eumelanin 1.3), `absorption` or `color`.
void parseHair(const ObjectReader& r, MaterialDesc& m) {
  HairDesc& h = m.hair;
  const bool melanin = r.has("eumelanin") || r.has("pheomelanin");
  if (melanin + r.has("absorption") + r.has("color") > 1)
    r.node().fail("a hair material takes its absorption from one of `eumelanin`/`pheomelanin`, "
                  "`absorption` or `color`, not from several");
  if (melanin) {
    h.eumelanin = r.number("eumelanin", 0.0, 0.0, 100.0);
    h.pheomelanin = r.number("pheomelanin", 0.0, 0.0, 100.0);
  } else if (auto a = r.get("absorption")) {
    h.absorption = HairDesc::Absorption::Coefficient;
    h.sigmaA = a->color();
  } else if (auto c = r.get("color")) {
    h.absorption = HairDesc::Absorption::Color;
    for (int k = 0; k < 3; ++k)
      if (!(m.color[k] >= 1e-3 && m.color[k] <= 1.0))
        c->fail("hair `color` components must be in [0.001, 1], got " + std::to_string(m.color[k]));
  }
  h.betaM = r.number("beta_m", h.betaM, 0.0, 1.0);
  h.betaN = r.number("beta_n", h.betaN, 0.0, 1.0);
  h.alpha = r.number("alpha", h.alpha, -45.0, 45.0);
  h.ior = r.number("ior", h.ior, 1.0, 4.0);
}

MaterialDesc parseMaterial(const Node& n, const std::string& name) {
  n.requireObject();
  std::size_t type = 0;
  if (auto it = n.json().find("type"); it != n.json().end())
    type = Node(n.document(), *it, n.pointer() + "/type").choice(kMaterialTypes, "material type");
  std::vector<std::string> allowed = {"type", "color"};
  allowed.insert(allowed.end(), kMaterialKeys[type].begin(), kMaterialKeys[type].end());
  std::vector<std::string> foreign;
  for (const auto& keys : kMaterialKeys)
    for (const auto& k : keys)
      if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) foreign.push_back(k);
  const ObjectReader r(n, allowed, "a `" + kMaterialTypes[type] + "` material", foreign);
  MaterialDesc m;
  m.name = name;
  m.type = static_cast<MaterialDesc::Type>(type);
  m.color = r.color("color", m.color);
  if (m.type == MaterialDesc::Type::Conductor || m.type == MaterialDesc::Type::Plastic)
    m.roughness = r.number("roughness", m.roughness, 0.0, 1.0);
  if (m.type == MaterialDesc::Type::Plastic) m.ior = r.number("ior", m.ior, 1.0, 4.0);
  if (m.type == MaterialDesc::Type::Emissive) m.emission = r.number("emission", m.emission, 0.0);
  if (m.type == MaterialDesc::Type::Hair) parseHair(r, m);
  return m;
}

/// Index 0 is always the material named "default": the file's, or diffuse 0.8.
std::vector<MaterialDesc> parseMaterials(const std::optional<Node>& n) {
  std::vector<MaterialDesc> materials(1);
  materials[0].name = "default";
  if (!n) return materials;
  n->requireObject();
  if (n->json().size() > kMaxMaterials)
    n->fail("too many materials: at most " + std::to_string(kMaxMaterials));
  for (const auto& [name, value] : n->json().items()) {
    const Node m(n->document(), value, n->pointer() + "/" + json::escapeToken(name));
    if (name.empty()) n->document().fail(m.pointer(), "a material name must not be empty", true);
    if (name == "default")
      materials[0] = parseMaterial(m, name);
    else
      materials.push_back(parseMaterial(m, name));
  }
  return materials;
}

const std::vector<std::string> kObjectTypes = {"sphere", "quad", "mesh"};
const std::vector<std::vector<std::string>> kObjectKeys = {
    {"center", "radius"}, {"corner", "edge1", "edge2"}, {"file", "transform"}};

ObjectDesc parseObject(const Node& n, const Context& ctx) {
  n.requireObject();
  const auto it = n.json().find("type");
  if (it == n.json().end()) n.fail("missing key `type` (one of " + quotedList(kObjectTypes) + ")");
  const std::size_t type =
      Node(n.document(), *it, n.pointer() + "/type").choice(kObjectTypes, "object type");
  std::vector<std::string> allowed = {"type", "material", "motion"};
  allowed.insert(allowed.end(), kObjectKeys[type].begin(), kObjectKeys[type].end());
  std::vector<std::string> foreign;
  for (const auto& keys : kObjectKeys)
    for (const auto& k : keys)
      if (std::find(allowed.begin(), allowed.end(), k) == allowed.end()) foreign.push_back(k);
  const ObjectReader r(n, allowed, "a `" + kObjectTypes[type] + "` object", foreign);

  ObjectDesc o;
  o.loc = n.loc();
  o.type = static_cast<ObjectDesc::Type>(type);
  if (auto m = r.get("material")) o.material = ctx.material(*m);
  switch (o.type) {
    case ObjectDesc::Type::Sphere:
      o.center = r.point("center", o.center);
      if (auto rad = r.get("radius")) o.radius = rad->positive();
      break;
    case ObjectDesc::Type::Quad:
      o.corner = r.vec3("corner", o.corner);
      if (auto e = r.get("edge1")) o.edge1 = nonZero(*e, "`edge1`");
      if (auto e = r.get("edge2")) o.edge2 = nonZero(*e, "`edge2`");
      if (glm::length(glm::cross(o.edge1, o.edge2)) == 0.0)
        n.fail("a quad's `edge1` and `edge2` must not be parallel");
      break;
    case ObjectDesc::Type::Mesh: {
      const Node file = r.require("file");
      const std::string name = file.string();
      const std::string path = ctx.resolve(name);
      if (!std::filesystem::is_regular_file(path))
        file.fail("mesh file `" + name + "` not found (looked for " + path + ")");
      TriangleMesh mesh;
      try {
        mesh = readObj(path);
      } catch (const ObjError& e) {
        file.fail(std::string("in mesh file `") + name + "`: " + e.what());
      }
      if (mesh.triangles.empty()) file.fail("mesh file `" + name + "` has no faces");
      if (auto t = r.get("transform")) {
        const Affine a = json::parseTransform(*t);
        for (Vec3& v : mesh.vertices) v = a.applyPoint(v);
      }
      o.vertices = std::move(mesh.vertices);
      o.triangles = std::move(mesh.triangles);
      break;
    }
  }
  if (auto m = r.get("motion")) o.motion = json::parseMotion(*m);
  return o;
}

/// Reports curve `i`'s name as a duplicate of curve `first`'s, at its `name` (or at the curve).
[[noreturn]] void failDuplicateName(const Node& n, std::size_t i, const std::string& name, std::size_t first) {
  std::optional<json::Document> own;
  const Node entry = json::element(n, i, own);
  const Node at = entry.json().contains("name")
                      ? Node(entry.document(), entry.json()["name"], entry.pointer() + "/name")
                      : entry;
  at.fail("duplicate curve name `" + name + "` (also used by " + n.pointer() + "/" + std::to_string(first) + ")");
}

/// The index i of a name written as curve<i> (the name an unnamed curve i gets), or SIZE_MAX.
std::size_t defaultNameIndex(const std::string& name) {
  constexpr std::string_view prefix = "curve";
  if (name.size() <= prefix.size() || name.size() > prefix.size() + 9 || name.compare(0, prefix.size(), prefix) != 0)
    return SIZE_MAX;
  std::size_t index = 0;
  for (std::size_t k = prefix.size(); k < name.size(); ++k) {
    const char d = name[k];
    if (d < '0' || d > '9' || (k == prefix.size() && d == '0' && name.size() > prefix.size() + 1)) return SIZE_MAX;
    index = index * 10 + static_cast<std::size_t>(d - '0');
  }
  return index;
}

/// Errors in file order, and duplicate names, as a pass over the curves with a map of every
/// name would report them. Unnamed curves are called curve<i> after their index, so they
/// cannot clash with one another: only the names written in the file go into the map, and a
/// written name is also checked against the one unnamed curve it could be. (For 10^6 unnamed
/// curves the pass with a map of every name took 0.43 s and 46 MiB more at the peak; this one
/// takes 0.02 s.)
void checkCurveNames(const Node& n, const std::vector<CurveDesc>& curves,
                     const std::vector<std::exception_ptr>& errors) {
  std::unordered_map<std::string, std::size_t> written;
  for (std::size_t i = 0; i < curves.size(); ++i) {
    if (errors[i]) std::rethrow_exception(errors[i]);
    const std::string& name = curves[i].name;
    const std::size_t index = defaultNameIndex(name);
    if (index == i) {  // its own default name (given or not): only a written name can clash
      if (written.empty()) continue;
      if (const auto it = written.find(name); it != written.end()) failDuplicateName(n, i, name, it->second);
      continue;
    }
    if (const auto it = written.find(name); it != written.end()) failDuplicateName(n, i, name, it->second);
    if (index < i && curves[index].name == name) failDuplicateName(n, i, name, index);
    written.emplace(name, i);
  }
}

void parseCurves(const Node& n, const Context& ctx, SceneDesc& scene) {
  n.requireArray(0, kMaxCurves);
  const json::MaterialResolver materials = [&ctx](const Node& m) { return ctx.material(m); };
  // Plain entries only read the document, so they are parsed in parallel (10^5 curves
  // on 2 cores: 0.6 s of 1.2 s); names, file entries (which add materials) and
  // errors are then taken in file order, so the result and the first error reported are
  // those of a sequential parse. A deferred entry (json::Deferral) is parsed here, on
  // its own, and freed once its CurveDesc is made.
  const std::size_t count = n.size();
  // Parsed in place: without file entries this becomes scene.curves as it is (at 10^6
  // curves a second array of them was 0.3 GB more at the peak).
  std::vector<CurveDesc> parsed(count);
  std::vector<char> fileEntry(count, 0);
  std::vector<std::exception_ptr> errors(count);
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 64), [&](const tbb::blocked_range<std::size_t>& range) {
    for (std::size_t i = range.begin(); i != range.end(); ++i) {
      try {
        std::optional<json::Document> own;
        const Node entry = json::element(n, i, own);
        if (json::isCurveFileEntry(entry))
          fileEntry[i] = 1;
        else
          parsed[i] = json::parseCurve(entry, i, materials);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  });
  const bool anyFileEntry = std::find(fileEntry.begin(), fileEntry.end(), 1) != fileEntry.end();
  if (!anyFileEntry) {
    checkCurveNames(n, parsed, errors);
    scene.curves = std::move(parsed);
    return;
  }
  std::unordered_map<std::string, std::size_t> names;
  names.reserve(count);
  std::vector<CurveDesc> curves;
  curves.reserve(count);
  for (std::size_t i = 0; i < count; ++i) {
    if (errors[i]) std::rethrow_exception(errors[i]);
    if (fileEntry[i]) {  // {"file": ...}: one curve per strand of the file
      std::optional<json::Document> own;
      const Node entry = json::element(n, i, own);
      const auto resolve = [&ctx](const std::string& f) { return ctx.resolve(f); };
      for (CurveDesc& c : json::parseCurveFile(entry, i, materials, resolve, scene.materials,
                                               kMaxCurves - curves.size())) {
        if (!names.emplace(c.name, i).second) entry.fail("duplicate curve name `" + c.name + "`");
        curves.push_back(std::move(c));
      }
      continue;
    }
    CurveDesc& c = parsed[i];
    auto [it, inserted] = names.emplace(c.name, i);
    if (!inserted) failDuplicateName(n, i, c.name, it->second);
    curves.push_back(std::move(c));
  }
  // A scene has one list of curves (its `curves`, or the whole file as a bare array).
  scene.curves = std::move(curves);
}

SceneDesc parseDocument(const json::Document& doc) {
  SceneDesc scene;
  scene.file = doc.file();
  Context ctx{doc, std::filesystem::path(doc.file()).parent_path(), {}};
  const Node root(doc, doc.root(), "");
  if (root.isArray()) {  // a bare array of curves
    scene.materials = parseMaterials(std::nullopt);
    ctx.materialNames = {"default"};
    parseCurves(root, ctx, scene);
    return scene;
  }
  if (!root.isObject())
    root.fail("expected a scene object (or an array of curves), got " + root.describe());
  const ObjectReader r(
      root,
      {"camera", "film", "integrator", "geometry", "background", "lights", "materials", "curves",
       "objects", "animation"},
      "the scene");
  scene.materials = parseMaterials(r.get("materials"));
  for (const MaterialDesc& m : scene.materials) ctx.materialNames.push_back(m.name);
  if (auto c = r.get("camera")) scene.camera = parseCamera(*c);
  if (auto a = r.get("animation")) scene.animation = parseAnimation(*a);
  if (auto f = r.get("film")) scene.film = parseFilm(*f);
  if (auto i = r.get("integrator")) scene.integrator = parseIntegrator(*i);
  if (auto g = r.get("geometry")) scene.geometry = parseGeometry(*g);
  if (auto b = r.get("background")) {
    if (b->isObject()) {
      // A sky or environment written as the background is shorthand for that light.
      LightDesc sky = parseLight(*b, ctx, 4);
      if (sky.type != LightDesc::Type::Sky && sky.type != LightDesc::Type::Environment)
        b->fail("a background object must be a `sky` or `environment` light");
      scene.lights.push_back(std::move(sky));
    } else {
      scene.background = b->color();
    }
  }
  if (auto l = r.get("lights")) {
    l->requireArray(0, kMaxLights);
    for (std::size_t i = 0; i < l->size(); ++i) scene.lights.push_back(parseLight(l->at(i), ctx));
  }
  if (auto c = r.get("curves")) parseCurves(*c, ctx, scene);
  if (auto o = r.get("objects")) {
    o->requireArray(0, kMaxObjects);
    for (std::size_t i = 0; i < o->size(); ++i) {
      scene.objects.push_back(parseObject(o->at(i), ctx));
      const MaterialDesc& m = scene.materials[static_cast<std::size_t>(scene.objects.back().material)];
      if (m.type == MaterialDesc::Type::Hair)  // the fibre model needs a curve's tangent and offset
        doc.fail(o->at(i).pointer() + (o->at(i).json().contains("material") ? "/material" : ""),
                 "material `" + m.name + "` is a hair material, which applies to curves only");
    }
  }
  return scene;
}

}  // namespace

SceneDesc parseSceneWith(std::string text, const std::string& path,
                         const std::vector<SceneOverride>& overrides, json::Deferral deferral) {
  json::Document doc(std::move(text), path, deferral);
  try {
    for (const SceneOverride& o : overrides) doc.applyOverride(o);
    return parseDocument(doc);
  } catch (...) {
    // Skimmed curves have their syntax checked only as each is parsed: an error met first
    // (in another section, or in an earlier curve) gives way to the file's first syntax
    // error, which the whole parse would have stopped at.
    doc.confirmSyntax();
    throw;
  }
}

SceneDesc parseScene(std::string text, const std::string& path, const std::vector<SceneOverride>& overrides) {
  const json::Deferral deferral = json::deferralFor(overrides);
  return parseSceneWith(std::move(text), path, overrides, deferral);
}

SceneDesc loadScene(const std::string& path, const std::vector<SceneOverride>& overrides) {
  const SourceLoc where{path, "", 0, 0};
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw SceneError(where, "scene file not found");
  if (std::filesystem::is_directory(path, ec))
    throw SceneError(where, "is a directory, not a scene file");
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (!ec && size > kMaxFileBytes)
    throw SceneError(where, "scene file is too large (" + std::to_string(size) +
                                " bytes, at most " + std::to_string(kMaxFileBytes) + ")");
  FileText file = readFileText(path, kMaxFileBytes);
  if (file.status != FileText::Status::Ok) throw SceneError(where, file.problem("scene file"));
  return parseScene(std::move(file.text), path, overrides);
}

}  // namespace ct
