#pragma once
// Plots of blending functions drawn by the renderer itself: each b_i(t), t in
// [0, 1], becomes a curve (t, b_i(t), 0) built with the curve library, drawn as
// a coloured tube over a grid, axes and ticks (thin linear tubes) and seen
// through an orthographic camera, like the lecture's blending-function figures.
// Text (title, tick values, b_i names) cannot be ray-traced, so the plot also
// returns labels in pixel coordinates for the image layer to draw on top.

#include "scene/scene_desc.h"

#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace ct {

/// The bases `curvetrace plot-basis` knows.
enum class BasisPlotType { Lagrange, Bezier, Hermite, BSpline, CatmullRom };

/// Highest degree accepted for Lagrange and Bernstein plots (beyond it the plot is unreadable).
inline constexpr int kMaxPlotDegree = 20;

/// "lagrange", "bezier", "hermite", "bspline", "catmull_rom", in enum order.
const std::vector<std::string>& basisPlotTypeNames();

/// The type named `name`; std::invalid_argument listing the valid names otherwise.
BasisPlotType parseBasisPlotType(std::string_view name);

/// Scene-file name of a type ("catmull_rom", ...).
std::string basisPlotTypeName(BasisPlotType type);

/// std::invalid_argument unless the degree suits the type: Lagrange and Bezier
/// 1..kMaxPlotDegree, uniform B-spline 1..5 (the curve library's range), Hermite
/// and Catmull-Rom 3 only.
void checkBasisPlotDegree(BasisPlotType type, int degree);

/// The blending functions as curves (t, b_i(t), 0), one per basis function in the
/// lecture's order, each over t in [0, 1]:
/// - Lagrange: L_i of degree n with equidistant nodes t_j = j/n (a LagrangeCurve
///   through (t_j, delta_ij)); Bezier: Bernstein B_i^n (control points (j/n, delta_ij));
/// - Hermite, Catmull-Rom: b_i(t) = (M T(t))_i of basis_matrices.h as a PolynomialCurve
///   (Hermite geometry order p0, p1, s0, s1);
/// - B-spline: the degree+1 uniform B-splines that are non-zero on one knot span
///   (a one-span BSplineCurve whose control points sit at the Greville abscissae).
std::vector<std::unique_ptr<Curve>> blendingFunctionCurves(BasisPlotType type, int degree);

/// One piece of text to draw over the rendered plot.
struct PlotLabel {
  enum class AlignX { Left, Center, Right };
  enum class AlignY { Top, Center, Bottom };
  double x = 0.0;    ///< pixels from the left edge
  double y = 0.0;    ///< pixels from the top edge
  std::string text;  ///< ASCII; "_x" / "_{xy}" mark a subscript (b_{0})
  Vec3 color{0.0};   ///< display (sRGB) colour in [0, 1]
  int size = 12;     ///< font size in pixels
  AlignX alignX = AlignX::Left;
  AlignY alignY = AlignY::Bottom;
};

/// What to plot and at which size.
struct BasisPlotOptions {
  BasisPlotType type = BasisPlotType::Bezier;
  int degree = 3;
  int width = 640;  ///< pixels
  int height = 400;
  int spp = 16;
  bool title = true;  ///< a title line above the plot ("Bernstein basis, n = 3")
};

/// A ready-to-render scene and the labels that go on top of its image.
struct BasisPlot {
  SceneDesc scene;
  std::vector<PlotLabel> labels;
  double valueMin = 0.0;  ///< the plotted value range [valueMin, valueMax] (tick-aligned)
  double valueMax = 1.0;
  /// Pixel position of the plot point (t, value), for tests and callers that annotate.
  double pixelX(double t) const { return m_left + t * m_plotWidth; }
  double pixelY(double value) const {
    return m_bottom - (value - valueMin) / (valueMax - valueMin) * m_plotHeight;
  }

 private:
  friend BasisPlot makeBasisPlot(const BasisPlotOptions& options);
  double m_left = 0.0, m_bottom = 0.0, m_plotWidth = 1.0, m_plotHeight = 1.0;
};

/// The plot scene: white background, grid/axes/ticks as emissive tubes, functions as
/// lit diffuse tubes in distinct colours, orthographic camera spanning the image.
/// std::invalid_argument for a bad degree (checkBasisPlotDegree) or a size under 16x16.
BasisPlot makeBasisPlot(const BasisPlotOptions& options);

}  // namespace ct
