#include "curves/catmull_rom.h"

#include "curves/check.h"
#include "curves/construction_input.h"
#include "curves/piecewise_bezier_curve.h"

#include <glm/geometric.hpp>

#include <cmath>
#include <string>

namespace ct {

std::unique_ptr<Curve> makeCatmullRom(std::vector<Vec3> points, double alpha, bool closed) {
  if (!std::isfinite(alpha) || alpha < 0.0 || alpha > 1.0) {
    throw CurveError("alpha",
                     "Catmull-Rom alpha must be between 0 and 1 (0 uniform, 0.5 "
                     "centripetal, 1 chordal), got " +
                         numberText(alpha));
  }
  requireFinitePoints(points);
  // A closed curve whose last point repeats the first exactly is already closed:
  // the repetition is the closure, not a zero-length segment.
  const bool repeatsFirst = closed && points.size() >= 2 && points.back() == points.front();
  const std::size_t distinct = points.size() - (repeatsFirst ? 1 : 0);
  if (closed && distinct < 3) {
    throw CurveError("points",
                     "a closed Catmull-Rom spline needs at least 3 distinct points, got " +
                         std::to_string(distinct));
  }
  if (!closed && points.size() < 2) {
    throw CurveError("points", "a Catmull-Rom spline needs at least 2 points, got " +
                                   std::to_string(points.size()));
  }

  // Extended list e_0..e_{m+2}: a phantom point, the curve's points q_0..q_m
  // (q_m = q_0 for a closed curve), a phantom point. Open ends reflect the
  // neighbour (q_{-1} = 2 q_0 - q_1), closed ones wrap around.
  std::vector<Vec3> q(points.begin(), points.begin() + static_cast<std::ptrdiff_t>(distinct));
  if (closed) q.push_back(q.front());
  const std::size_t m = q.size() - 1;  // segments
  std::vector<Vec3> e;
  e.reserve(m + 3);
  e.push_back(closed ? q[m - 1] : 2.0 * q[0] - q[1]);
  e.insert(e.end(), q.begin(), q.end());
  e.push_back(closed ? q[1] : 2.0 * q[m] - q[m - 1]);

  if (alpha > 0.0) {
    // Non-uniform knot intervals |q_{i+1} - q_i|^alpha must be positive.
    for (std::size_t i = 0; i < m; ++i) {
      if (!(glm::length(q[i + 1] - q[i]) > 0.0)) {
        throw CurveError("points/" + std::to_string((i + 1) % distinct),
                         "a Catmull-Rom spline with alpha = " + numberText(alpha) +
                             " needs distinct consecutive points: points " + std::to_string(i) +
                             " and " + std::to_string((i + 1) % distinct) + " coincide");
      }
    }
  }
  // Knot intervals |e_{j+1} - e_j|^alpha (alpha = 0: all 1, even for coincident
  // points). A phantom interval equals its neighbouring real one, so all are positive.
  std::vector<double> tau(e.size(), 0.0);
  for (std::size_t j = 0; j + 1 < e.size(); ++j) {
    tau[j + 1] = tau[j] + (alpha > 0.0 ? std::pow(glm::length(e[j + 1] - e[j]), alpha) : 1.0);
  }
  // Normalise so that q_0 sits at t = 0 and q_m at t = 1 (phantoms outside).
  const double origin = tau[1], scale = tau[m + 1] - tau[1];
  for (double& x : tau) x = (x - origin) / scale;
  tau[1] = 0.0;
  tau[m + 1] = 1.0;

  // Barry-Goldman tangent at e_j (derivative of the pyramid's cubic at its end knot),
  // with respect to the global t:
  //   m_j = (e_j - e_{j-1}) / (tau_j - tau_{j-1}) - (e_{j+1} - e_{j-1}) / (tau_{j+1} - tau_{j-1})
  //       + (e_{j+1} - e_j) / (tau_{j+1} - tau_j);
  // uniform knots reduce it to the classic (e_{j+1} - e_{j-1}) / (2h).
  std::vector<Vec3> tangent(m + 1);
  for (std::size_t i = 0; i <= m; ++i) {
    const std::size_t j = i + 1;
    tangent[i] = (e[j] - e[j - 1]) / (tau[j] - tau[j - 1]) -
                 (e[j + 1] - e[j - 1]) / (tau[j + 1] - tau[j - 1]) +
                 (e[j + 1] - e[j]) / (tau[j + 1] - tau[j]);
  }
  if (closed) tangent[m] = tangent[0];  // the same point with the same neighbours

  std::vector<BezierPiece> pieces(m);
  for (std::size_t i = 0; i < m; ++i) {
    const double t0 = tau[i + 1], t1 = tau[i + 2];
    const double h = t1 - t0;
    pieces[i] = BezierPiece{
        t0, t1, {q[i], q[i] + h / 3.0 * tangent[i], q[i + 1] - h / 3.0 * tangent[i + 1], q[i + 1]}};
  }

  std::vector<double> params(tau.begin() + 1,
                             tau.begin() + 1 + static_cast<std::ptrdiff_t>(points.size()));
  std::optional<NativeForm> native;
  if (alpha == 0.0) {
    // Embree-style: segment i uses e_i..e_{i+3}, phantoms included.
    NativeForm form;
    form.basis = NativeForm::Basis::CatmullRom;
    form.points = e;
    form.segmentParams.assign(tau.begin() + 1, tau.begin() + static_cast<std::ptrdiff_t>(m) + 2);
    native = std::move(form);
  }
  return std::make_unique<PiecewiseBezierCurve>("catmull_rom", std::move(pieces), std::move(points),
                                                std::move(params), std::move(native));
}

}  // namespace ct
