// The `curves` array. Each curve type is one registry entry below: its JSON
// keys, its builder and how the curve library's argument names map onto its
// keys. Keys per type (docs/scene-format.md has the full reference):
//   polynomial        coefficients (rows x, y[, z], lowest power first), domain
//   lagrange          points, params | parameterization, degree (a check)
//   bezier            points, degree (piecewise when k*degree+1 points)
//   hermite           points [p0, p1], tangents [s0, s1]
//   linear_spline     points, params | parameterization
//   quadratic_spline  points, params | parameterization, start_derivative
//   cubic_spline      points, params | parameterization, boundary,
//                     start_derivative, end_derivative, closed
//   bspline           points, degree, knots (array | "uniform" | "clamped"), closed
//   catmull_rom       points, alpha | parameterization, closed
//   ballistic         p0, v0, gravity, duration
//   drag_trajectory   p0, v0, gravity, drag, duration
//   circle            center, circle_radius, normal
//   helix             center, helix_radius, pitch, turns
//   spiral            domain
// and on every curve the render keys of kCommonKeys.

#include "scene/curve_parser.h"

#include "curves/bspline_curve.h"
#include "curves/catmull_rom.h"
#include "curves/check.h"
#include "curves/lagrange_curve.h"
#include "curves/parameterization.h"
#include "curves/piecewise_bezier_curve.h"
#include "curves/polynomial_curve.h"
#include "curves/presets.h"
#include "curves/splines.h"
#include "curves/trajectories.h"
#include "scene/motion_parser.h"
#include "scene/curve_sanity.h"
#include "scene/suggest.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

namespace ct::json {

namespace {

constexpr std::size_t kMaxPoints = 1'000'000;  ///< per curve; fails before large allocations
constexpr std::int64_t kMaxDegree = 64;        ///< single-piece Bezier, Lagrange, polynomial
constexpr std::size_t kMaxVelocityArrows = 10'000;

const std::vector<std::string> kCommonKeys = {"type",           "name",      "shape",    "radius",
                                              "material",       "overlay",   "end_caps", "up",
                                              "polyline_style", "tolerance", "transform",
                                              "motion"};

std::string num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

std::vector<Vec3> readPoints(const ObjectReader& r) {
  return r.require("points").points(0, kMaxPoints);
}

/// `params` as given, or a `parameterization` (default uniform) of the points.
/// closeLoop: a periodic curve returning to points[0] needs the parameter of
/// that return too, unless the last point already repeats the first.
std::vector<double> readParams(const ObjectReader& r, const std::vector<Vec3>& points,
                               bool closeLoop = false) {
  auto params = r.get("params");
  auto kind = r.get("parameterization");
  if (params && kind) kind->fail("give either `params` or `parameterization`, not both");
  if (params) return params->numbers(0, kMaxPoints + 1);
  Parameterization p = Parameterization::Uniform;
  if (kind) {
    p = static_cast<Parameterization>(
        kind->choice({"uniform", "chordal", "centripetal"}, "parameterization"));
  }
  // Too few points: hand the constructor a matching dummy so it reports the
  // problem in its own words ("a Lagrange curve needs at least 2 points").
  if (points.size() < 2) return std::vector<double>(points.size(), 0.0);
  if (closeLoop && points.back() != points.front()) {
    std::vector<Vec3> loop = points;
    loop.push_back(points.front());
    return parameterize(loop, p);
  }
  return parameterize(points, p);
}

Interval readDomain(const ObjectReader& r, Interval def) {
  auto d = r.get("domain");
  if (!d) return def;
  const std::vector<double> v = d->numbers(2, 2);
  if (v.size() != 2) d->fail("expected [t0, t1], got " + std::to_string(v.size()) + " numbers");
  if (!(v[0] < v[1]))
    d->fail("expected [t0, t1] with t0 < t1, got [" + num(v[0]) + ", " + num(v[1]) + "]");
  return {v[0], v[1]};
}

std::unique_ptr<Curve> buildPolynomial(const ObjectReader& r) {
  const Node c = r.require("coefficients");
  c.requireArray();
  if (c.size() < 2 || c.size() > 3)
    c.fail("expected 2 or 3 rows of coefficients (one per dimension: x, y[, z]), got " +
           std::to_string(c.size()));
  std::vector<std::vector<double>> rows;
  for (std::size_t i = 0; i < c.size(); ++i)
    rows.push_back(c.at(i).numbers(1, static_cast<std::size_t>(kMaxDegree) + 1));
  for (std::size_t i = 1; i < rows.size(); ++i) {
    if (rows[i].size() != rows[0].size())
      c.at(i).fail("row " + std::to_string(i) + " has " + std::to_string(rows[i].size()) +
                   " coefficients but row 0 has " + std::to_string(rows[0].size()) +
                   "; give every dimension the same count (pad with 0)");
  }
  std::vector<Vec3> columns(rows[0].size(), Vec3(0.0));
  for (std::size_t k = 0; k < columns.size(); ++k)
    columns[k] = Vec3(rows[0][k], rows[1][k], rows.size() > 2 ? rows[2][k] : 0.0);
  return std::make_unique<PolynomialCurve>(std::move(columns), readDomain(r, {0.0, 1.0}));
}

std::unique_ptr<Curve> buildLagrange(const ObjectReader& r) {
  std::vector<Vec3> points = readPoints(r);
  if (auto d = r.get("degree")) {
    const std::int64_t degree = d->integer(1, kMaxDegree);
    if (points.size() != static_cast<std::size_t>(degree) + 1)
      r.require("points").fail("a degree-" + std::to_string(degree) + " Lagrange curve needs " +
                               std::to_string(degree + 1) + " points, got " +
                               std::to_string(points.size()));
  } else if (points.size() > static_cast<std::size_t>(kMaxDegree) + 1) {
    r.require("points").fail("a Lagrange curve through " + std::to_string(points.size()) +
                             " points has degree " + std::to_string(points.size() - 1) +
                             "; at most degree " + std::to_string(kMaxDegree) + " is supported");
  }
  std::vector<double> params = readParams(r, points);
  return std::make_unique<LagrangeCurve>(std::move(points), std::move(params));
}

std::unique_ptr<Curve> buildBezier(const ObjectReader& r) {
  std::vector<Vec3> points = readPoints(r);
  int degree = 0;
  if (auto d = r.get("degree")) {
    degree = static_cast<int>(d->integer(1, kMaxDegree));
  } else if (points.size() > static_cast<std::size_t>(kMaxDegree) + 1) {
    r.require("points").fail(
        "a single Bezier curve through " + std::to_string(points.size()) +
        " control points would have degree " + std::to_string(points.size() - 1) + " (at most " +
        std::to_string(kMaxDegree) + "); give `degree` for a piecewise Bezier curve");
  }
  return makeBezier(std::move(points), degree);
}

std::unique_ptr<Curve> buildHermite(const ObjectReader& r) {
  const Node pn = r.require("points");
  const std::vector<Vec3> p = pn.points(0, kMaxPoints);
  if (p.size() != 2)
    pn.fail("a Hermite curve takes exactly 2 points [p0, p1], got " + std::to_string(p.size()));
  const Node tn = r.require("tangents");
  const std::vector<Vec3> s = tn.points(0, kMaxPoints);
  if (s.size() != 2)
    tn.fail("a Hermite curve takes exactly 2 tangents [s0, s1], got " + std::to_string(s.size()));
  return makeHermite(p[0], p[1], s[0], s[1]);
}

std::unique_ptr<Curve> buildLinearSpline(const ObjectReader& r) {
  std::vector<Vec3> points = readPoints(r);
  std::vector<double> params = readParams(r, points);
  return makeLinearSpline(std::move(points), std::move(params));
}

std::unique_ptr<Curve> buildQuadraticSpline(const ObjectReader& r) {
  std::vector<Vec3> points = readPoints(r);
  std::vector<double> params = readParams(r, points);
  return makeQuadraticSpline(std::move(points), std::move(params),
                             r.point("start_derivative", Vec3(0.0)));
}

std::unique_ptr<Curve> buildCubicSpline(const ObjectReader& r) {
  std::vector<Vec3> points = readPoints(r);
  const std::vector<std::string> names = {"natural", "clamped", "not-a-knot", "periodic"};
  const bool closed = r.boolean("closed", false);
  CubicBoundary b;
  b.type = static_cast<SplineBoundary>(
      r.choice("boundary", names, closed ? 3 : 0, "spline boundary condition"));
  if (closed && b.type != SplineBoundary::Periodic)
    r.require("boundary")
        .fail("a closed cubic spline is periodic; boundary `" +
              names[static_cast<std::size_t>(b.type)] + "` contradicts `closed`: true");
  for (const char* key : {"start_derivative", "end_derivative"}) {
    if (auto n = r.get(key); n && b.type != SplineBoundary::Clamped)
      n->fail(std::string("`") + key + "` applies only with boundary `clamped`, not `" +
              names[static_cast<std::size_t>(b.type)] + "`");
  }
  b.startDerivative = r.point("start_derivative", Vec3(0.0));
  b.endDerivative = r.point("end_derivative", Vec3(0.0));
  std::vector<double> params = readParams(r, points, b.type == SplineBoundary::Periodic);
  return makeCubicSpline(std::move(points), std::move(params), b);
}

std::unique_ptr<Curve> buildBSpline(const ObjectReader& r) {
  std::vector<Vec3> points = readPoints(r);
  const int degree = static_cast<int>(r.integer("degree", 3, -1000, 1000));
  const bool closed = r.boolean("closed", false);
  std::vector<double> knots;
  if (auto k = r.get("knots")) {
    if (k->isString()) {
      const std::size_t kind = k->choice({"uniform", "clamped"}, "knot vector kind");
      if (closed && kind == 1)
        k->fail(
            "a closed B-spline has periodic uniform knots; `clamped` contradicts `closed`: true");
      if (!closed)
        knots = makeKnots(kind == 0 ? KnotKind::Uniform : KnotKind::Clamped, points.size(), degree);
    } else if (k->isArray()) {
      if (closed) k->fail("a closed B-spline generates its own periodic uniform knots; give none");
      knots = k->numbers(0, kMaxPoints + 6);
    } else {
      k->fail("expected an array of knots, \"uniform\" or \"clamped\", got " + k->describe());
    }
  } else if (!closed) {
    knots = makeKnots(KnotKind::Clamped, points.size(), degree);
  }
  return std::make_unique<BSplineCurve>(std::move(points), degree, std::move(knots), closed);
}

std::unique_ptr<Curve> buildCatmullRom(const ObjectReader& r) {
  std::vector<Vec3> points = readPoints(r);
  auto alphaNode = r.get("alpha");
  auto kind = r.get("parameterization");
  if (alphaNode && kind) kind->fail("give either `alpha` or `parameterization`, not both");
  double alpha = 0.5;
  if (alphaNode) alpha = alphaNode->number();
  if (kind) {
    // uniform, centripetal, chordal are alpha 0, 0.5, 1.
    const std::size_t i = kind->choice({"uniform", "centripetal", "chordal"}, "parameterization");
    alpha = 0.5 * static_cast<double>(i);
  }
  return makeCatmullRom(std::move(points), alpha, r.boolean("closed", false));
}

const Vec3 kEarthGravity{0.0, -9.81, 0.0};

std::unique_ptr<Curve> buildBallistic(const ObjectReader& r) {
  return makeBallistic(r.require("p0").point(), r.require("v0").point(),
                       r.point("gravity", kEarthGravity), r.require("duration").number());
}

std::unique_ptr<Curve> buildDrag(const ObjectReader& r) {
  return std::make_unique<DragTrajectory>(
      r.require("p0").point(), r.require("v0").point(), r.point("gravity", kEarthGravity),
      r.require("drag").number(), r.require("duration").number());
}

std::unique_ptr<Curve> buildCircle(const ObjectReader& r) {
  return makeCircle(r.point("center", Vec3(0.0)), r.number("circle_radius", 1.0),
                    r.vec3("normal", Vec3(0.0, 0.0, 1.0)));
}

std::unique_ptr<Curve> buildHelix(const ObjectReader& r) {
  return makeHelix(r.point("center", Vec3(0.0)), r.number("helix_radius", 1.0),
                   r.number("pitch", 1.0), r.number("turns", 3.0, -1e300, 10000.0));
}

std::unique_ptr<Curve> buildSpiral(const ObjectReader& r) {
  const Interval d = readDomain(r, {0.0, 4.0 * std::numbers::pi});
  if (d.length() > 1e5)
    r.require("domain").fail("a spiral domain longer than 1e5 is not supported");
  return makeSpiral(d.lo, d.hi);
}

using Builder = std::unique_ptr<Curve> (*)(const ObjectReader&);

struct CurveType {
  std::string name;
  std::vector<std::string> keys;  ///< type-specific keys
  Builder build;
  std::vector<std::pair<std::string, std::string>> renames;  ///< CurveError input -> JSON key
};

const std::vector<CurveType>& curveTypes() {
  static const std::vector<CurveType> types = {
      {"polynomial", {"coefficients", "domain"}, buildPolynomial, {}},
      {"lagrange", {"points", "params", "parameterization", "degree"}, buildLagrange, {}},
      {"bezier", {"points", "degree"}, buildBezier, {}},
      {"hermite", {"points", "tangents"}, buildHermite, {{"p0", "points/0"}, {"p1", "points/1"}}},
      {"linear_spline", {"points", "params", "parameterization"}, buildLinearSpline, {}},
      {"quadratic_spline",
       {"points", "params", "parameterization", "start_derivative"},
       buildQuadraticSpline,
       {}},
      {"cubic_spline",
       {"points", "params", "parameterization", "boundary", "start_derivative", "end_derivative",
        "closed"},
       buildCubicSpline,
       {}},
      {"bspline", {"points", "degree", "knots", "closed"}, buildBSpline, {}},
      {"catmull_rom", {"points", "alpha", "parameterization", "closed"}, buildCatmullRom, {}},
      {"ballistic", {"p0", "v0", "gravity", "duration"}, buildBallistic, {}},
      {"drag_trajectory", {"p0", "v0", "gravity", "drag", "duration"}, buildDrag, {}},
      {"circle", {"center", "circle_radius", "normal"}, buildCircle, {{"radius", "circle_radius"}}},
      {"helix",
       {"center", "helix_radius", "pitch", "turns"},
       buildHelix,
       {{"radius", "helix_radius"}}},
      {"spiral", {"domain"}, buildSpiral, {{"t0", "domain/0"}, {"t1", "domain/1"}}},
  };
  return types;
}

/// The JSON pointer of the curve-library argument `input` ("params/3", "knots", ...).
std::string mapInput(const CurveType& type, const Node& node, const std::string& input) {
  if (input.empty()) return node.pointer();
  std::string head = input, rest;
  if (const std::size_t slash = input.find('/'); slash != std::string::npos) {
    head = input.substr(0, slash);
    rest = input.substr(slash);
  }
  for (const auto& [from, to] : type.renames) {
    if (input == from) {
      head = to;
      rest.clear();
    } else if (head == from) {
      head = to;
    }
  }
  // Parameters computed from a `parameterization` belong to the points they came from.
  if (head == "params" && !node.json().contains("params")) head = "points";
  std::string pointer = node.pointer() + "/" + head + rest;
  while (pointer.size() > node.pointer().size() && !node.document().contains(pointer))
    pointer.erase(pointer.rfind('/'));
  return pointer;
}

RadiusSpec readRadius(const ObjectReader& r, const Curve& curve) {
  RadiusSpec spec;
  auto n = r.get("radius");
  if (!n) return spec;
  if (n->isNumber()) {
    spec.values = {n->positive()};
    return spec;
  }
  const std::size_t perPoint = curve.controlPoints().size();
  if (!n->isArray())
    n->fail("expected a radius: a number, [r0, r1] or one per control point, got " + n->describe());
  const std::size_t count = n->size();
  if (count == 0 || count > kMaxPoints || (count > 2 && count != perPoint))
    n->fail("expected a number, [r0, r1] or one radius per control point (" +
            std::to_string(perPoint) + "), got " + std::to_string(count) + " values");
  spec.values.clear();
  for (std::size_t i = 0; i < count; ++i) spec.values.push_back(n->at(i).positive());
  spec.kind = count == 1   ? RadiusSpec::Kind::Constant
              : count == 2 ? RadiusSpec::Kind::Taper
                           : RadiusSpec::Kind::PerPoint;
  return spec;
}

OverlayDesc readOverlay(const Node& n, const Curve& curve, const MaterialResolver& materials) {
  OverlayDesc o;
  if (n.isBool()) {
    o.enabled = n.boolean();
    return o;
  }
  if (!n.isObject()) n.fail("expected true, false or an overlay object, got " + n.describe());
  ObjectReader r(n,
                 {"enabled", "points", "polygon", "velocities", "point_radius", "line_radius",
                  "arrow_scale", "material"},
                 "an overlay");
  o.enabled = r.boolean("enabled", true);
  o.points = r.boolean("points", true);
  o.polygon = r.boolean("polygon", true);
  if (auto v = r.get("velocities")) {
    o.velocityAt = v->numbers(0, kMaxVelocityArrows);
    const Interval d = curve.domain();
    for (std::size_t i = 0; i < o.velocityAt.size(); ++i) {
      if (!d.contains(o.velocityAt[i]))
        v->at(i).fail("t = " + num(o.velocityAt[i]) + " is outside the curve's domain [" +
                      num(d.lo) + ", " + num(d.hi) + "]");
    }
  }
  o.pointRadius = r.number("point_radius", 0.0, 0.0);
  o.lineRadius = r.number("line_radius", 0.0, 0.0);
  if (auto a = r.get("arrow_scale")) o.arrowScale = a->positive();
  if (auto m = r.get("material")) o.material = materials(*m);
  return o;
}

/// The keys a curve of each type may have, and those only other types have (named as such
/// in errors), in the order of curveTypes(): the same for every curve, so built once.
struct CurveKeys {
  std::vector<std::string> allowed;
  std::vector<std::string> foreign;
  std::string what;  ///< "a `bezier` curve"
};

const std::vector<CurveKeys>& curveKeys() {
  static const std::vector<CurveKeys> keys = [] {
    std::vector<CurveKeys> all;
    for (const CurveType& type : curveTypes()) {
      CurveKeys k;
      k.allowed = kCommonKeys;
      k.allowed.insert(k.allowed.end(), type.keys.begin(), type.keys.end());
      for (const CurveType& other : curveTypes())
        for (const std::string& key : other.keys)
          if (std::find(k.allowed.begin(), k.allowed.end(), key) == k.allowed.end() &&
              std::find(k.foreign.begin(), k.foreign.end(), key) == k.foreign.end())
            k.foreign.push_back(key);
      k.what = "a `" + type.name + "` curve";
      all.push_back(std::move(k));
    }
    return all;
  }();
  return keys;
}

}  // namespace

std::vector<std::string> curveTypeNames() {
  std::vector<std::string> names;
  for (const CurveType& t : curveTypes()) names.push_back(t.name);
  return names;
}

Affine parseTransform(const Node& node) {
  ObjectReader r(node, {"translate", "scale", "rotate"}, "a transform");
  Vec3 scale(1.0);
  if (auto s = r.get("scale")) {
    scale = s->isNumber() ? Vec3(s->number()) : s->vec3();
    if (scale.x == 0.0 || scale.y == 0.0 || scale.z == 0.0) s->fail("a scale must be non-zero");
  }
  const Vec3 deg = r.vec3("rotate", Vec3(0.0));
  const Vec3 a = deg * (std::numbers::pi / 180.0);
  // glm matrices are column-major: m[column][row].
  glm::dmat3 rx(1.0), ry(1.0), rz(1.0);
  rx[1] = {0.0, std::cos(a.x), std::sin(a.x)};
  rx[2] = {0.0, -std::sin(a.x), std::cos(a.x)};
  ry[0] = {std::cos(a.y), 0.0, -std::sin(a.y)};
  ry[2] = {std::sin(a.y), 0.0, std::cos(a.y)};
  rz[0] = {std::cos(a.z), std::sin(a.z), 0.0};
  rz[1] = {-std::sin(a.z), std::cos(a.z), 0.0};
  glm::dmat3 s(1.0);
  s[0][0] = scale.x;
  s[1][1] = scale.y;
  s[2][2] = scale.z;
  Affine t;
  t.linear = rz * ry * rx * s;
  t.offset = r.point("translate", Vec3(0.0));
  return t;
}

CurveDesc parseCurve(const Node& node, std::size_t index, const MaterialResolver& materials) {
  node.requireObject();
  // The type decides which keys are allowed, so it is read first.
  const auto typeIt = node.json().find("type");
  static const std::vector<std::string> typeNames = curveTypeNames();
  if (typeIt == node.json().end())
    node.fail("missing key `type` (one of " + quotedList(typeNames) + ")");
  const Node typeNode(node.document(), *typeIt, node.pointer() + "/type");
  const std::size_t typeIndex = typeNode.choice(typeNames, "curve type");
  const CurveType& type = curveTypes()[typeIndex];
  const CurveKeys& keys = curveKeys()[typeIndex];
  const ObjectReader r(node, keys.allowed, keys.what, keys.foreign);

  CurveDesc desc;
  desc.loc = node.loc();
  desc.name = r.string("name", "curve" + std::to_string(index));
  if (desc.name.empty()) r.require("name").fail("a curve name must not be empty");
  try {
    desc.curve = type.build(r);
    if (auto t = r.get("transform")) desc.curve = desc.curve->transformed(parseTransform(*t));
  } catch (const CurveError& e) {
    node.document().fail(mapInput(type, node, e.input()), e.what());
  }
  CT_CHECK(desc.curve != nullptr);

  desc.shape = static_cast<CurveDesc::Shape>(
      r.choice("shape", {"round", "flat", "ribbon", "polyline"}, 0, "curve shape"));
  desc.polylineStyle = static_cast<CurveDesc::PolylineStyle>(
      r.choice("polyline_style", {"round", "cone", "flat"}, 0, "polyline style"));
  desc.radius = readRadius(r, *desc.curve);
  checkCurveGeometry(r, desc);
  if (auto m = r.get("material")) desc.material = materials(*m);
  desc.endCaps = r.boolean("end_caps", true);
  if (auto up = r.get("up")) {
    desc.ribbonUp = up->vec3();
    if (glm::length(desc.ribbonUp) == 0.0)
      up->fail("`up` must be non-zero (omit it for a rotation-minimising frame)");
  }
  desc.tolerance = r.number("tolerance", 0.0, 0.0);
  if (auto o = r.get("overlay")) desc.overlay = readOverlay(*o, *desc.curve, materials);
  if (auto m = r.get("motion")) desc.motion = parseMotion(*m);
  return desc;
}

std::unique_ptr<Curve> parseCurveDefinition(const Node& node, const std::string& what) {
  node.requireObject();
  const auto typeIt = node.json().find("type");
  const std::vector<std::string> typeNames = curveTypeNames();
  if (typeIt == node.json().end())
    node.fail("missing key `type` of " + what + " (one of " + quotedList(typeNames) + ")");
  const Node typeNode(node.document(), *typeIt, node.pointer() + "/type");
  const CurveType& type = curveTypes()[typeNode.choice(typeNames, "curve type")];
  std::vector<std::string> allowed = {"type", "transform"};
  allowed.insert(allowed.end(), type.keys.begin(), type.keys.end());
  const ObjectReader r(node, allowed, what + " (a `" + type.name + "` curve)");
  std::unique_ptr<Curve> curve;
  try {
    curve = type.build(r);
    if (auto t = r.get("transform")) curve = curve->transformed(parseTransform(*t));
  } catch (const CurveError& e) {
    node.document().fail(mapInput(type, node, e.input()), e.what());
  }
  CT_CHECK(curve != nullptr);
  return curve;
}

}  // namespace ct::json
