#pragma once
// Hand-built scenes for the geometry tests (no JSON parser involved).

#include "curves/bspline_curve.h"
#include "curves/piecewise_bezier_curve.h"
#include "geometry/traceable_scene.h"
#include "scene/scene_desc.h"

#include <glm/geometric.hpp>

#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace ct::test {

inline CurveDesc curveDesc(std::unique_ptr<Curve> c, double radius,
                           CurveDesc::Shape shape = CurveDesc::Shape::Round, std::string name = "c") {
  CurveDesc d;
  d.name = std::move(name);
  d.curve = std::move(c);
  d.shape = shape;
  d.radius.kind = RadiusSpec::Kind::Constant;
  d.radius.values = {radius};
  return d;
}

/// Cubic Bezier along x from -1 to 1 with the given inner x coordinates (y = z = 0).
inline std::unique_ptr<Curve> straightBezier(double x1 = -1.0 / 3.0, double x2 = 1.0 / 3.0) {
  return makeBezier({Vec3(-1, 0, 0), Vec3(x1, 0, 0), Vec3(x2, 0, 0), Vec3(1, 0, 0)});
}

/// An orthographic camera looking down -z onto the x-y plane (for flat tessellation).
inline CameraDesc orthoCamera(double height) {
  CameraDesc cam;
  cam.type = CameraDesc::Type::Orthographic;
  cam.eye = Vec3(0, 0, 10);
  cam.lookAt = Vec3(0, 0, 0);
  cam.height = height;
  return cam;
}

inline SceneDesc sceneWith(std::vector<CurveDesc> curves) {
  SceneDesc s;
  s.materials.push_back(MaterialDesc{});
  s.curves = std::move(curves);
  return s;
}

/// Builds a scene and collects its warnings.
struct Built {
  std::unique_ptr<TraceableScene> scene;
  std::vector<std::string> warnings;
};
inline Built build(const SceneDesc& desc, GeometryOptions options = {}) {
  Built b;
  b.scene = TraceableScene::build(desc, options, [&](const std::string& w) { b.warnings.push_back(w); });
  return b;
}

inline Ray ray(const Vec3f& origin, const Vec3f& direction) {
  Ray r;
  r.origin = origin;
  r.direction = direction;
  return r;
}

/// Root of a monotone function f on [a, b] by bisection (independent of the code under test).
inline double bisect(const std::function<double(double)>& f, double a, double b) {
  double fa = f(a);
  for (int i = 0; i < 200; ++i) {
    const double m = 0.5 * (a + b);
    const double fm = f(m);
    if ((fm < 0.0) == (fa < 0.0)) {
      a = m;
      fa = fm;
    } else {
      b = m;
    }
  }
  return 0.5 * (a + b);
}

}  // namespace ct::test
