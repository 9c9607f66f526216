#include "render/camera.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

namespace ct {
namespace {

CameraDesc orthoDesc() {
  CameraDesc d;
  d.type = CameraDesc::Type::Orthographic;
  d.eye = {0.0, 0.0, 5.0};
  d.lookAt = {0.0, 0.0, 0.0};
  d.up = {0.0, 1.0, 0.0};
  d.height = 2.0;
  return d;
}

TEST(Camera, OrthographicProjectionByHand) {
  // 100 x 50 pixels over a view 2 units high: 0.04 units per pixel; the view axis hits
  // the image centre (50, 25); +x world is raster +x, +y world is raster -y.
  const Camera cam(orthoDesc(), 100, 50);
  EXPECT_DOUBLE_EQ(cam.pixelSize(), 0.04);
  const auto c = cam.project({0.0, 0.0, 0.0});
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->x, 50.0, 1e-12);
  EXPECT_NEAR(c->y, 25.0, 1e-12);
  const auto p = cam.project({0.5, 0.5, -3.0});
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->x, 50.0 + 0.5 / 0.04, 1e-9);
  EXPECT_NEAR(p->y, 25.0 - 0.5 / 0.04, 1e-9);
  // The top-left corner of the image is at world (-2, 1) in the view plane.
  const auto tl = cam.project({-2.0, 1.0, 0.0});
  EXPECT_NEAR(tl->x, 0.0, 1e-9);
  EXPECT_NEAR(tl->y, 0.0, 1e-9);
}

TEST(Camera, PerspectiveProjectionByHand) {
  CameraDesc d;
  d.eye = {0.0, 0.0, 5.0};
  d.lookAt = {0.0, 0.0, 0.0};
  d.fov = 90.0;  // tan(45 deg) = 1: at depth 1 the image spans y in [-1, 1]
  const Camera cam(d, 200, 100);
  const auto top = cam.project({0.0, 1.0, 4.0});
  ASSERT_TRUE(top);
  EXPECT_NEAR(top->x, 100.0, 1e-9);
  EXPECT_NEAR(top->y, 0.0, 1e-9);
  const auto right = cam.project({2.0, 0.0, 3.0});  // depth 2, x = 2: sx = 1 -> half the height right of centre
  EXPECT_NEAR(right->x, 100.0 + 50.0, 1e-9);
  EXPECT_NEAR(right->y, 50.0, 1e-9);
  EXPECT_FALSE(cam.project({0.0, 0.0, 6.0}));  // behind the eye
  EXPECT_NEAR(cam.depth({0.3, -0.2, 2.0}), 3.0, 1e-12);
}

TEST(Camera, ProjectInvertsRayGeneration) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> ux(0.0, 64.0), uy(0.0, 48.0), ut(0.5, 20.0);
  CameraDesc persp;
  persp.eye = {1.0, 2.0, 3.0};
  persp.lookAt = {-0.5, 0.1, -1.0};
  persp.up = {0.1, 1.0, 0.0};
  persp.fov = 35.0;
  CameraDesc ortho = orthoDesc();
  ortho.eye = {3.0, 1.0, 2.0};
  ortho.lookAt = {0.0, 0.5, 0.0};
  ortho.height = 3.0;
  for (const CameraDesc& d : {persp, ortho}) {
    const Camera cam(d, 64, 48);
    for (int i = 0; i < 200; ++i) {
      const glm::dvec2 raster(ux(rng), uy(rng));
      const Ray r = cam.generateRay(raster);
      EXPECT_NEAR(glm::length(r.direction), 1.0f, 1e-5f);
      const Vec3 world = Vec3(r.origin) + Vec3(r.direction) * ut(rng);
      const auto back = cam.project(world);
      ASSERT_TRUE(back);
      EXPECT_NEAR(back->x, raster.x, 2e-3);  // float ray storage limits the precision
      EXPECT_NEAR(back->y, raster.y, 2e-3);
    }
  }
}

TEST(Camera, ThinLensRaysMeetAtTheFocusPlane) {
  CameraDesc d;
  d.eye = {0.0, 0.0, 5.0};
  d.lookAt = {0.0, 0.0, 0.0};
  d.fov = 40.0;
  d.aperture = 0.2;
  d.focusDistance = 4.0;
  const Camera cam(d, 80, 60);
  const glm::dvec2 raster(20.3, 47.9);
  const Ray pinhole = cam.generateRay(raster, {0.5f, 0.5f});  // lens centre
  // The point of the pinhole ray at depth 4 (world z = 1).
  const Vec3 focus = Vec3(pinhole.origin) + Vec3(pinhole.direction) * (4.0 / -pinhole.direction.z);
  const auto proj = cam.project(focus);
  EXPECT_NEAR(proj->x, raster.x, 1e-3);
  EXPECT_NEAR(proj->y, raster.y, 1e-3);
  for (float u : {0.05f, 0.3f, 0.9f}) {
    const Ray r = cam.generateRay(raster, {u, 1.0f - u});
    EXPECT_GT(glm::length(Vec3(r.origin) - d.eye), 1e-3);  // really off-centre
    EXPECT_LE(glm::length(Vec3(r.origin) - d.eye), 0.2 + 1e-6);
    const double t = (focus.z - r.origin.z) / r.direction.z;
    const Vec3 at = Vec3(r.origin) + Vec3(r.direction) * t;
    EXPECT_NEAR(glm::length(at - focus), 0.0, 1e-5);
  }
}

TEST(Camera, BatchedRaysAreBitIdenticalToSingleOnes) {
  // generateRays serves the renderer's sample batches; the image must not depend on it.
  CameraDesc lens;
  lens.eye = {0.3, 1.0, 5.0};
  lens.lookAt = {0.0, 0.2, 0.0};
  lens.fov = 35.0;
  lens.aperture = 0.1;
  CameraDesc pinhole = lens;
  pinhole.aperture = 0.0;
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> rx(0.0, 96.0), ry(0.0, 54.0);
  std::uniform_real_distribution<float> ul(0.0f, 1.0f);
  std::vector<glm::dvec2> raster(37);  // not a multiple of any vector width
  std::vector<glm::vec2> lensSample(raster.size());
  for (std::size_t i = 0; i < raster.size(); ++i) {
    raster[i] = {rx(rng), ry(rng)};
    lensSample[i] = {ul(rng), ul(rng)};
  }
  for (const CameraDesc& d : {lens, pinhole, orthoDesc()}) {
    const Camera cam(d, 96, 54);
    std::vector<Ray> batch(raster.size());
    cam.generateRays(raster.data(), lensSample.data(), batch.data(), raster.size());
    int differing = 0;
    for (std::size_t i = 0; i < raster.size(); ++i) {
      const Ray one = cam.generateRay(raster[i], lensSample[i]);
      differing += std::memcmp(&one, &batch[i], sizeof one) != 0;
    }
    EXPECT_EQ(differing, 0) << "camera type " << static_cast<int>(d.type) << " aperture " << d.aperture;
  }
}

TEST(Camera, RejectsDegenerateSetups) {
  CameraDesc d;
  d.lookAt = d.eye;
  EXPECT_THROW(Camera(d, 10, 10), std::invalid_argument);
  CameraDesc u;
  u.up = Vec3(0.0, 0.0, 1.0);  // parallel to the view direction (0, 0, -1)
  EXPECT_THROW(Camera(u, 10, 10), std::invalid_argument);
  CameraDesc f;
  f.fov = 180.0;
  EXPECT_THROW(Camera(f, 10, 10), std::invalid_argument);
}

}  // namespace
}  // namespace ct
