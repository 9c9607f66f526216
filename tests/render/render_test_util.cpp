#include "render_test_util.h"

#include "curves/piecewise_bezier_curve.h"

#include <algorithm>

namespace ct::test {

SceneDesc orthoScene(int width, int height, double viewHeight, int spp) {
  SceneDesc s;
  s.file = "test.json";
  s.camera.type = CameraDesc::Type::Orthographic;
  s.camera.eye = {0.0, 0.0, 10.0};
  s.camera.lookAt = {0.0, 0.0, 0.0};
  s.camera.up = {0.0, 1.0, 0.0};
  s.camera.height = viewHeight;
  s.film.width = width;
  s.film.height = height;
  s.film.spp = spp;
  s.film.seed = 1;
  s.film.filter = PixelFilter::Box;
  s.film.filterRadius = 0.5;  // the pixel itself
  s.film.tonemap = Tonemap::None;
  s.background = Vec3(0.25, 0.5, 0.75);
  MaterialDesc m;
  m.name = "white";
  m.type = MaterialDesc::Type::Diffuse;
  m.color = Vec3(1.0);
  s.materials.push_back(m);
  return s;
}

int addCurve(SceneDesc& scene, std::unique_ptr<Curve> curve, double radius, CurveDesc::Shape shape) {
  CurveDesc c;
  c.name = "curve" + std::to_string(scene.curves.size());
  c.curve = std::move(curve);
  c.shape = shape;
  c.radius.kind = RadiusSpec::Kind::Constant;
  c.radius.values = {radius};
  c.material = 0;
  scene.curves.push_back(std::move(c));
  return static_cast<int>(scene.curves.size()) - 1;
}

std::unique_ptr<Curve> straightLineX(double half) {
  return makeBezier({{-half, 0, 0}, {-half / 3, 0, 0}, {half / 3, 0, 0}, {half, 0, 0}});
}

std::unique_ptr<TraceableScene> build(const SceneDesc& scene, std::vector<std::string>* warnings) {
  GeometryOptions opt;
  opt.imageHeight = scene.film.height;
  opt.threads = 2;
  return TraceableScene::build(scene, opt, [warnings](const std::string& w) {
    if (warnings) warnings->push_back(w);
  });
}

RenderResult buildAndRender(const SceneDesc& scene, int threads) {
  const auto traceable = build(scene);
  RenderOptions opt;
  opt.threads = threads;
  return renderScene(scene, *traceable, opt);
}

int coveredRunInColumn(const Film& film, int x) {
  int best = 0, run = 0;
  for (int y = 0; y < film.height(); ++y) {
    run = film.at(x, y).alpha >= 0.5f ? run + 1 : 0;
    best = std::max(best, run);
  }
  return best;
}

}  // namespace ct::test
