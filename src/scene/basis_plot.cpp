// Blending-function plots as scenes (see basis_plot.h). World units: the image
// spans y in [0, 1] and x in [0, W/H], so a pixel (px, py) sits at world
// (px / H, 1 - py / H); every size below is chosen in pixels and converted.

#include "scene/basis_plot.h"

#include "curves/basis_matrices.h"
#include "curves/bspline_curve.h"
#include "curves/lagrange_curve.h"
#include "curves/piecewise_bezier_curve.h"
#include "curves/polynomial_curve.h"
#include "curves/splines.h"
#include "scene/suggest.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <stdexcept>

namespace ct {

const std::vector<std::string>& basisPlotTypeNames() {
  static const std::vector<std::string> names = {"lagrange", "bezier", "hermite", "bspline",
                                                 "catmull_rom"};
  return names;
}

BasisPlotType parseBasisPlotType(std::string_view name) {
  const auto& names = basisPlotTypeNames();
  for (std::size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<BasisPlotType>(i);
  throw std::invalid_argument("unknown basis `" + std::string(name) + "`" +
                              didYouMean(name, names) + " (one of " + quotedList(names) + ")");
}

std::string basisPlotTypeName(BasisPlotType type) {
  return basisPlotTypeNames()[static_cast<std::size_t>(type)];
}

void checkBasisPlotDegree(BasisPlotType type, int degree) {
  const std::string name = basisPlotTypeName(type);
  switch (type) {
    case BasisPlotType::Lagrange:
    case BasisPlotType::Bezier:
      if (degree < 1 || degree > kMaxPlotDegree)
        throw std::invalid_argument("a " + name + " basis plot takes a degree from 1 to " +
                                    std::to_string(kMaxPlotDegree) + ", got " +
                                    std::to_string(degree));
      return;
    case BasisPlotType::BSpline:
      if (degree < 1 || degree > 5)
        throw std::invalid_argument(
            "a uniform B-spline basis plot takes a degree from 1 to 5, got " +
            std::to_string(degree));
      return;
    case BasisPlotType::Hermite:
    case BasisPlotType::CatmullRom:
      if (degree != 3)
        throw std::invalid_argument("the " + name + " basis is cubic: its degree is 3, got " +
                                    std::to_string(degree));
      return;
  }
}

namespace {

/// The cubic bases whose matrix basis_matrices.h holds.
CubicBasis cubicBasis(BasisPlotType type) {
  return type == BasisPlotType::Hermite ? CubicBasis::Hermite : CubicBasis::CatmullRom;
}

/// b_i(t) = sum_k M[i][k] t^k, so the curve (t, b_i(t)) has coefficient columns (delta_k1,
/// M[i][k]).
std::unique_ptr<Curve> cubicBlendingCurve(CubicBasis basis, int i) {
  const Matrix4 m = basisMatrix(basis);
  std::vector<Vec3> columns(4, Vec3(0.0));
  for (int k = 0; k < 4; ++k) columns[k] = Vec3(k == 1 ? 1.0 : 0.0, m.m[i][k], 0.0);
  return std::make_unique<PolynomialCurve>(std::move(columns));
}

}  // namespace

std::vector<std::unique_ptr<Curve>> blendingFunctionCurves(BasisPlotType type, int degree) {
  checkBasisPlotDegree(type, degree);
  std::vector<std::unique_ptr<Curve>> curves;
  const int n = degree;
  switch (type) {
    case BasisPlotType::Lagrange: {
      // x(t) = t is reproduced exactly by degree-n interpolation, so the curve is (t, L_i(t)).
      std::vector<double> nodes(n + 1);
      for (int j = 0; j <= n; ++j) nodes[j] = static_cast<double>(j) / n;
      for (int i = 0; i <= n; ++i) {
        std::vector<Vec3> points(n + 1);
        for (int j = 0; j <= n; ++j) points[j] = Vec3(nodes[j], i == j ? 1.0 : 0.0, 0.0);
        curves.push_back(std::make_unique<LagrangeCurve>(std::move(points), nodes));
      }
      break;
    }
    case BasisPlotType::Bezier:
      // Linear precision of the Bernstein basis: sum_j (j/n) B_j^n(t) = t.
      for (int i = 0; i <= n; ++i) {
        std::vector<Vec3> points(n + 1);
        for (int j = 0; j <= n; ++j)
          points[j] = Vec3(static_cast<double>(j) / n, i == j ? 1.0 : 0.0, 0.0);
        curves.push_back(makeBezier(std::move(points)));
      }
      break;
    case BasisPlotType::Hermite:
    case BasisPlotType::CatmullRom:
      for (int i = 0; i < 4; ++i) curves.push_back(cubicBlendingCurve(cubicBasis(type), i));
      break;
    case BasisPlotType::BSpline: {
      // One knot span: n + 1 control points, uniform knots, domain [0, 1]. A B-spline
      // with control points at the Greville abscissae reproduces x(t) = t.
      const std::vector<double> knots =
          makeKnots(KnotKind::Uniform, static_cast<std::size_t>(n) + 1, n);
      const BSplineCurve probe(std::vector<Vec3>(n + 1, Vec3(0.0)), n, knots);
      const std::vector<double> greville = probe.controlParams();
      for (int i = 0; i <= n; ++i) {
        std::vector<Vec3> points(n + 1);
        for (int j = 0; j <= n; ++j) points[j] = Vec3(greville[j], i == j ? 1.0 : 0.0, 0.0);
        curves.push_back(std::make_unique<BSplineCurve>(std::move(points), n, knots));
      }
      break;
    }
  }
  return curves;
}

namespace {

double srgbToLinear(double c) {
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

Vec3 linearColor(const Vec3& display) {
  return {srgbToLinear(display.x), srgbToLinear(display.y), srgbToLinear(display.z)};
}

/// Distinct display colours for b_0, b_1, ... (repeating after ten).
Vec3 functionColor(int i) {
  static const std::array<Vec3, 10> palette = {{{0.12, 0.47, 0.71},
                                                {1.00, 0.50, 0.05},
                                                {0.17, 0.63, 0.17},
                                                {0.84, 0.15, 0.16},
                                                {0.58, 0.40, 0.74},
                                                {0.55, 0.34, 0.29},
                                                {0.89, 0.47, 0.76},
                                                {0.50, 0.50, 0.50},
                                                {0.74, 0.74, 0.13},
                                                {0.09, 0.75, 0.81}}};
  return palette[static_cast<std::size_t>(i) % palette.size()];
}

/// "b_<i>": the label markup for a subscript (see PlotLabel).
std::string functionName(int i) { return "b_{" + std::to_string(i) + "}"; }

std::string tickText(double v) {
  if (std::abs(v) < 1e-12) v = 0.0;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

/// The smallest "nice" step giving at most maxIntervals intervals over range.
double niceStep(double range, double maxIntervals) {
  maxIntervals = std::max(1.0, maxIntervals);
  const double raw = range / maxIntervals;
  const double decade = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 2.5, 5.0, 10.0})
    if (m * decade >= raw * (1.0 - 1e-9)) return m * decade;
  return 10.0 * decade;
}

std::string plotTitle(BasisPlotType type, int n) {
  const std::string deg = std::to_string(n);
  switch (type) {
    case BasisPlotType::Lagrange:
      return "Lagrange basis, n = " + deg + ", nodes j/" + deg;
    case BasisPlotType::Bezier:
      return "Bernstein basis, n = " + deg;
    case BasisPlotType::Hermite:
      return "Hermite basis (p0, p1, s0, s1)";
    case BasisPlotType::BSpline:
      return "Uniform B-spline basis, degree " + deg;
    case BasisPlotType::CatmullRom:
      return "Catmull-Rom basis";
  }
  return {};
}

/// Builds curves in world space from pixel coordinates.
class PlotBuilder {
 public:
  PlotBuilder(SceneDesc& scene, double imageHeight) : m_scene(scene), m_h(imageHeight) {}

  Vec3 world(double px, double py, double z) const { return {px / m_h, 1.0 - py / m_h, z}; }

  void line(double x0, double y0, double x1, double y1, double z, double radiusPx, int material) {
    const Vec3 a = world(x0, y0, z), b = world(x1, y1, z);
    if (glm::length(b - a) <= 0.0) return;
    CurveDesc c;
    c.name = "plot_line" + std::to_string(m_lines++);
    c.curve = makeLinearSpline({a, b}, {0.0, 1.0});
    c.radius.values = {radiusPx / m_h};
    c.material = material;
    m_scene.curves.push_back(std::move(c));
  }

 private:
  SceneDesc& m_scene;
  double m_h;
  int m_lines = 0;
};

int addMaterial(SceneDesc& scene, MaterialDesc m) {
  scene.materials.push_back(std::move(m));
  return static_cast<int>(scene.materials.size()) - 1;
}

}  // namespace

BasisPlot makeBasisPlot(const BasisPlotOptions& o) {
  checkBasisPlotDegree(o.type, o.degree);
  if (o.width < 16 || o.height < 16)
    throw std::invalid_argument("a basis plot needs at least 16x16 pixels, got " +
                                std::to_string(o.width) + "x" + std::to_string(o.height));
  if (o.spp < 1) throw std::invalid_argument("spp must be positive, got " + std::to_string(o.spp));
  std::vector<std::unique_ptr<Curve>> functions = blendingFunctionCurves(o.type, o.degree);

  // Value range over a dense sampling (the extrema of degree <= 20 polynomials are resolved
  // to well under a pixel by 801 samples), then widened to whole tick steps.
  constexpr int kSamples = 801;
  double lo = 0.0, hi = 1e-9;
  std::vector<double> argMax(functions.size()), valMax(functions.size(), -1e300);
  std::vector<double> argMin(functions.size()), valMin(functions.size(), 1e300);
  for (std::size_t i = 0; i < functions.size(); ++i) {
    for (int s = 0; s < kSamples; ++s) {
      const double t = static_cast<double>(s) / (kSamples - 1);
      const Vec3 p = functions[i]->position(t);
      lo = std::min(lo, p.y);
      hi = std::max(hi, p.y);
      if (p.y > valMax[i]) valMax[i] = p.y, argMax[i] = t;
      if (p.y < valMin[i]) valMin[i] = p.y, argMin[i] = t;
    }
  }

  const double w = o.width, h = o.height;
  const double fs = std::clamp(std::round(h / 16.0), 11.0, 24.0);  // font size, pixels
  const double left = 3.6 * fs, right = 1.2 * fs;
  const double top = (o.title ? 1.7 * fs : 0.0) + 1.5 * fs, bottom = 2.0 * fs;
  const double pw = std::max(8.0, w - left - right), ph = std::max(8.0, h - top - bottom);

  const double step = niceStep(hi - lo, std::min(6.0, ph / (1.6 * fs)));
  BasisPlot plot;
  plot.valueMin = std::floor(lo / step + 1e-9) * step;
  plot.valueMax = std::ceil(hi / step - 1e-9) * step;
  if (plot.valueMax <= plot.valueMin) plot.valueMax = plot.valueMin + step;
  plot.m_left = left;
  plot.m_bottom = top + ph;
  plot.m_plotWidth = pw;
  plot.m_plotHeight = ph;
  const double tStep = pw >= 12.0 * fs ? 0.25 : (pw >= 6.0 * fs ? 0.5 : 1.0);

  SceneDesc& s = plot.scene;
  s.file = "<plot-basis " + basisPlotTypeName(o.type) + " " + std::to_string(o.degree) + ">";
  s.camera.type = CameraDesc::Type::Orthographic;
  s.camera.eye = Vec3(0.5 * w / h, 0.5, 10.0);
  s.camera.lookAt = Vec3(0.5 * w / h, 0.5, 0.0);
  s.camera.up = Vec3(0.0, 1.0, 0.0);
  s.camera.height = 1.0;
  s.film.width = o.width;
  s.film.height = o.height;
  s.film.spp = o.spp;
  s.film.tonemap = Tonemap::Clamp;
  s.integrator.type = IntegratorDesc::Type::Path;
  s.integrator.maxDepth = 1;  // direct light only: the tubes are lit, nothing bounces
  s.background = Vec3(1.0);
  // A key light from the upper left and a fill light, both from the camera's side;
  // irradiance pi at normal incidence makes a diffuse tube's front show its albedo.
  LightDesc key;
  key.type = LightDesc::Type::Distant;
  key.direction = glm::normalize(Vec3(-0.35, 0.45, 1.0));
  key.angle = 0.0;
  key.intensity = 0.75 * std::numbers::pi;
  LightDesc fill = key;
  fill.direction = glm::normalize(Vec3(0.45, -0.25, 1.0));
  fill.intensity = 0.35 * std::numbers::pi;
  s.lights = {key, fill};

  MaterialDesc base;
  base.name = "default";
  s.materials = {base};
  MaterialDesc grid;
  grid.type = MaterialDesc::Type::Emissive;
  grid.name = "grid";
  grid.color = linearColor(Vec3(0.86));
  const int gridMat = addMaterial(s, grid);
  grid.name = "axis";
  grid.color = linearColor(Vec3(0.15));
  const int axisMat = addMaterial(s, grid);

  PlotBuilder b(s, h);
  const double gridR = std::max(0.45, h / 900.0), axisR = std::max(0.7, h / 450.0);
  const double funcR = std::max(1.1, h / 170.0), tick = 0.4 * fs;
  const double x0 = plot.pixelX(0.0), x1 = plot.pixelX(1.0);
  const double y0 = plot.pixelY(plot.valueMin), y1 = plot.pixelY(plot.valueMax);
  const Vec3 textColor(0.1);
  auto label = [&](double x, double y, std::string text, PlotLabel::AlignX ax, PlotLabel::AlignY ay,
                   Vec3 color, double size) {
    plot.labels.push_back(PlotLabel{x, y, std::move(text), color, static_cast<int>(size), ax, ay});
  };

  const int tTicks = static_cast<int>(std::lround(1.0 / tStep));
  for (int k = 0; k <= tTicks; ++k) {
    const double t = k * tStep, px = plot.pixelX(t);
    if (k > 0) b.line(px, y0, px, y1, -0.3, gridR, gridMat);
    b.line(px, y0, px, y0 + tick, -0.2, axisR, axisMat);
    label(px, y0 + tick + 0.2 * fs, tickText(t), PlotLabel::AlignX::Center, PlotLabel::AlignY::Top,
          textColor, 0.9 * fs);
  }
  const int vTicks = static_cast<int>(std::lround((plot.valueMax - plot.valueMin) / step));
  for (int k = 0; k <= vTicks; ++k) {
    const double v = plot.valueMin + k * step, py = plot.pixelY(v);
    const bool zero = std::abs(v) < 1e-9 * step;
    if (k > 0)
      b.line(x0, py, x1, py, zero ? -0.2 : -0.3, zero ? axisR : gridR, zero ? axisMat : gridMat);
    b.line(x0 - tick, py, x0, py, -0.2, axisR, axisMat);
    label(x0 - tick - 0.25 * fs, py, tickText(v), PlotLabel::AlignX::Right,
          PlotLabel::AlignY::Center, textColor, 0.9 * fs);
  }
  b.line(x0, y0, x1, y0, -0.2, axisR, axisMat);  // frame: bottom and left axes
  b.line(x0, y0, x0, y1, -0.2, axisR, axisMat);
  if (o.title)
    label(x0, 0.35 * fs, plotTitle(o.type, o.degree), PlotLabel::AlignX::Left,
          PlotLabel::AlignY::Top, textColor, fs);

  // The functions, mapped from (t, value) to world space by one affine map per plot.
  Affine toWorld;
  toWorld.linear = glm::dmat3(1.0);
  toWorld.linear[0][0] = pw / h;
  toWorld.linear[1][1] = ph / (plot.valueMax - plot.valueMin) / h;
  toWorld.offset =
      Vec3(left / h, 1.0 - plot.m_bottom / h - plot.valueMin * toWorld.linear[1][1], 0.0);
  const double range = plot.valueMax - plot.valueMin;
  for (std::size_t i = 0; i < functions.size(); ++i) {
    const int idx = static_cast<int>(i);
    MaterialDesc m;
    m.name = "b" + std::to_string(idx);
    m.color = linearColor(functionColor(idx));
    CurveDesc c;
    c.name = m.name;
    c.material = addMaterial(s, m);
    Affine a = toWorld;
    // Later functions in front where tubes cross, stacked just touching so that the
    // slanted key light casts no visible shadow of one tube onto another.
    a.offset.z = 2.2 * funcR / h * (idx + 1);
    c.curve = functions[i]->transformed(a);
    c.radius.values = {funcR / h};
    s.curves.push_back(std::move(c));

    // Name each function beside its largest bump: above a maximum, below a minimum.
    const bool above = valMax[i] >= 0.05 * range || valMax[i] >= -valMin[i];
    const double t = above ? argMax[i] : argMin[i];
    const double v = above ? valMax[i] : valMin[i];
    const double lx = std::clamp(plot.pixelX(t), x0 + 0.7 * fs, x1 - 0.7 * fs);
    const double ly = plot.pixelY(v) + (above ? -1.0 : 1.0) * (funcR + 0.25 * fs);
    label(lx, ly, functionName(idx), PlotLabel::AlignX::Center,
          above ? PlotLabel::AlignY::Bottom : PlotLabel::AlignY::Top, functionColor(idx) * 0.8, fs);
  }
  return plot;
}

}  // namespace ct
