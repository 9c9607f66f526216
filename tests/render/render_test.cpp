// Analytic image checks: scenes built in code, rendered at tiny sizes, compared
// with what the camera model and closed forms predict.
#include "render_test_util.h"

#include "curves/lagrange_curve.h"
#include "curves/piecewise_bezier_curve.h"
#include "image/image_io.h"
#include "render/camera.h"
#include "render/output.h"

#include <glm/geometric.hpp>
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <filesystem>

namespace ct {
namespace {

using test::addCurve;
using test::buildAndRender;
using test::orthoScene;
using test::straightLineX;

TEST(RenderImage, RoundTubeCoversTwoRadiiOverPixelSize) {
  for (double r : {0.3, 0.1}) {
    SceneDesc s = orthoScene(60, 80, 4.0, 16);  // pixel size 4 / 80 = 0.05
    s.film.transparent = true;
    s.integrator.type = IntegratorDesc::Type::Debug;
    addCurve(s, straightLineX(3.0), r);
    const RenderResult res = buildAndRender(s);
    const int expected = static_cast<int>(std::lround(2.0 * r / 0.05));
    for (int x : {10, 30, 47}) EXPECT_NEAR(test::coveredRunInColumn(res.film, x), expected, 1) << "r " << r;
  }
}

TEST(RenderImage, FlatRibbonCoversTwoRadiiOverPixelSize) {
  SceneDesc s = orthoScene(60, 80, 4.0, 16);
  s.film.transparent = true;
  s.integrator.type = IntegratorDesc::Type::Debug;
  addCurve(s, straightLineX(3.0), 0.25, CurveDesc::Shape::Flat);
  const RenderResult res = buildAndRender(s);
  EXPECT_NEAR(test::coveredRunInColumn(res.film, 30), 10, 1);
}

TEST(RenderImage, ControlPointSpheresLandWhereTheCameraProjectsThem) {
  SceneDesc s = orthoScene(80, 80, 4.0, 4);
  s.integrator.type = IntegratorDesc::Type::Debug;
  s.integrator.debug = IntegratorDesc::Debug::CurveId;
  s.film.transparent = true;
  s.film.aovs = {Aov::CurveId};
  const std::vector<Vec3> pts{{-1.2, -0.8, 0}, {-0.4, 1.0, 0}, {0.5, -1.0, 0}, {1.3, 0.7, 0}};
  const int id = addCurve(s, makeBezier(pts), 0.03);
  OverlayDesc& ov = s.curves[id].overlay;
  ov.enabled = true;
  ov.points = true;
  ov.polygon = false;
  ov.pointRadius = 0.12;  // 2.4 pixels
  const RenderResult res = buildAndRender(s);
  const Camera cam(s.camera, 80, 80);
  for (const Vec3& p : pts) {
    const auto raster = cam.project(p);
    ASSERT_TRUE(raster);
    const int px = static_cast<int>(std::floor(raster->x)), py = static_cast<int>(std::floor(raster->y));
    const PixelValue& v = res.film.at(px, py);
    EXPECT_EQ(v.alpha, 1.0f) << p.x;
    EXPECT_EQ(v.curveId, -1.0f) << "an overlay, not the curve, at " << p.x << "," << p.y;
    // Five pixels away (the sphere's radius is 2.4) no overlay is seen.
    for (auto [dx, dy] : {std::pair{5, 0}, {-5, 0}, {0, 5}, {0, -5}}) {
      const PixelValue& o = res.film.at(px + dx, py + dy);
      EXPECT_TRUE(o.alpha < 0.5f || o.curveId >= 0.0f) << p.x << " offset " << dx << "," << dy;
    }
  }
}

TEST(RenderImage, LagrangeCurvePassesThroughItsControlPointPixels) {
  SceneDesc s = orthoScene(80, 80, 4.0, 1);
  s.integrator.type = IntegratorDesc::Type::Debug;
  s.film.aovs = {Aov::CurveId, Aov::CurveParam};
  const std::vector<Vec3> pts{{-1.2, -0.6, 0}, {-0.4, 0.9, 0}, {0.4, -0.9, 0}, {1.2, 0.6, 0}};
  const std::vector<double> params{0.0, 1.0 / 3.0, 2.0 / 3.0, 1.0};
  addCurve(s, std::make_unique<LagrangeCurve>(pts, params), 0.06);
  const RenderResult res = buildAndRender(s);
  const Camera cam(s.camera, 80, 80);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto raster = cam.project(pts[i]);
    const PixelValue& v = res.film.at(static_cast<int>(raster->x), static_cast<int>(raster->y));
    EXPECT_EQ(v.curveId, 0.0f) << "control point " << i;
    EXPECT_NEAR(v.curveParam, params[i], 0.05) << "control point " << i;
  }
  // Far from the curve nothing is hit.
  EXPECT_EQ(res.film.at(2, 2).curveId, -1.0f);
}

TEST(RenderImage, EmptySceneRendersTheBackgroundExactly) {
  SceneDesc s = orthoScene(20, 12, 2.0, 3);
  s.film.filter = PixelFilter::BlackmanHarris;
  s.film.filterRadius = 1.5;
  const RenderResult res = buildAndRender(s);
  const glm::vec3 bg(s.background);
  for (int y = 0; y < 12; ++y) {
    for (int x = 0; x < 20; ++x) {
      ASSERT_EQ(res.film.at(x, y).color, bg) << x << "," << y;
      ASSERT_EQ(res.film.at(x, y).variance, glm::vec3(0.0f));
    }
  }
  // The written (opaque) image has alpha 1 everywhere.
  const Image img = filmToImage(res.film, s.film);
  EXPECT_EQ(img.at(5, 5, img.channelIndex("A")), 1.0f);
}

TEST(RenderImage, FurnaceWhiteDiffuseUnderWhiteSkyIsOne) {
  SceneDesc s = orthoScene(32, 32, 4.0, 16);
  s.integrator.type = IntegratorDesc::Type::Path;
  s.integrator.maxDepth = 64;
  LightDesc sky;
  sky.type = LightDesc::Type::Sky;
  sky.horizonColor = sky.zenithColor = Vec3(1.0);
  sky.intensity = 1.0;
  s.lights.push_back(sky);
  ObjectDesc sphere;
  sphere.type = ObjectDesc::Type::Sphere;
  sphere.center = {0.4, 0.3, -0.5};
  sphere.radius = 0.9;
  s.objects.push_back(sphere);
  // A thick bent tube in front of the sphere: light bounces between the two.
  addCurve(s, makeBezier({{-1.6, -1.4, 0.6}, {-1.6, 1.8, 0.6}, {1.6, 1.8, 0.6}, {1.6, -1.4, 0.6}}), 0.3);
  const RenderResult res = buildAndRender(s);
  double sum = 0.0, maxZ = 0.0;
  int hits = 0;
  for (int y = 0; y < 32; ++y) {
    for (int x = 0; x < 32; ++x) {
      const PixelValue& p = res.film.at(x, y);
      // Within noise: the deviation measured in standard errors of the pixel mean
      // (from the variance AOV); a leak or acne would be a bias of many of them.
      for (int k = 0; k < 3; ++k) {
        maxZ = std::max(maxZ, std::abs(p.color[k] - 1.0) / (std::sqrt(p.variance[k]) + 1e-4));
      }
      sum += p.color.x;
      if (p.alpha > 0.99f) ++hits;
    }
  }
  EXPECT_GT(hits, 200);  // the objects really fill much of the frame
  EXPECT_NEAR(sum / (32 * 32), 1.0, 0.01);
  EXPECT_LT(maxZ, 5.0);
}

TEST(RenderImage, FurnaceUnderAConstantEnvironmentMapIsOne) {
  // The same furnace with the uniform white world given as a lat-long image: checks
  // reading the map, its importance sampling and the MIS weights against BSDF sampling.
  // A folder of its own: other tests clear theirs while this one runs (ctest -j).
  const std::filesystem::path dir = std::filesystem::path(CT_BINARY_DIR) / "render-test-out" / "furnace";
  std::filesystem::create_directories(dir);
  Image env;
  env.width = 16;
  env.height = 8;
  env.channels = {"R", "G", "B"};
  env.pixels.assign(16 * 8 * 3, 1.0f);
  const std::string envPath = (dir / "white_env.exr").string();
  writeImage(envPath, env);
  SceneDesc s = orthoScene(24, 24, 3.0, 16);
  s.integrator.type = IntegratorDesc::Type::Path;
  s.integrator.maxDepth = 64;
  LightDesc light;
  light.type = LightDesc::Type::Environment;
  light.file = envPath;
  light.rotation = 30.0;
  s.lights.push_back(light);
  ObjectDesc sphere;
  sphere.radius = 1.0;
  s.objects.push_back(sphere);
  const RenderResult res = buildAndRender(s);
  double sum = 0.0;
  for (int y = 0; y < 24; ++y) {
    for (int x = 0; x < 24; ++x) {
      const PixelValue& p = res.film.at(x, y);
      EXPECT_NEAR(p.color.y, 1.0f, 5.0f * std::sqrt(p.variance.y) + 1e-3f) << x << "," << y;
      sum += p.color.y;
    }
  }
  EXPECT_NEAR(sum / (24 * 24), 1.0, 0.01);
  EXPECT_EQ(res.film.at(12, 12).alpha, 1.0f);  // the sphere is really there
}

TEST(RenderImage, AmbientOcclusionNextToASphereMatchesTheCapFormula) {
  // A point on a plane at distance d from where a sphere of radius R touches it sees the
  // sphere as a cap of half-angle a with sin a = R / sqrt(d^2 + R^2), lowest point on the
  // horizon: the cosine-weighted blocked fraction is sin^2(a) cos(90 deg - a) = sin^3 a.
  SceneDesc s = orthoScene(40, 40, 4.0, 64);  // pixel size 0.1
  s.integrator.type = IntegratorDesc::Type::Ao;
  s.integrator.aoDistance = 100.0;
  ObjectDesc ground;
  ground.type = ObjectDesc::Type::Quad;
  ground.corner = {-5.0, -5.0, 0.0};
  ground.edge1 = {10.0, 0.0, 0.0};
  ground.edge2 = {0.0, 10.0, 0.0};
  s.objects.push_back(ground);
  ObjectDesc ball;
  ball.type = ObjectDesc::Type::Sphere;
  ball.center = {0.0, 0.0, 0.5};
  ball.radius = 0.5;
  s.objects.push_back(ball);
  const RenderResult res = buildAndRender(s);
  const Camera cam(s.camera, 40, 40);
  double sumErr = 0.0, sumAbs = 0.0;
  int n = 0;
  for (int y = 0; y < 40; ++y) {
    for (int x = 0; x < 40; ++x) {
      // Pixel centre in world units on the plane (inverse of project for this camera).
      const double wx = (x + 0.5 - 20.0) * 0.1, wy = (20.0 - y - 0.5) * 0.1;
      const double d = std::hypot(wx, wy);
      if (d < 0.65 || d > 1.6) continue;
      const double sinA = 0.5 / std::hypot(d, 0.5);
      const double expected = 1.0 - sinA * sinA * sinA;
      sumErr += res.film.at(x, y).color.x - expected;
      sumAbs += std::abs(res.film.at(x, y).color.x - expected);
      ++n;
    }
  }
  ASSERT_GT(n, 100);
  EXPECT_NEAR(sumErr / n, 0.0, 0.01);
  EXPECT_LT(sumAbs / n, 0.06);
  // Far from the sphere the plane is unoccluded: exactly 1.
  EXPECT_EQ(res.film.at(1, 1).color.x, 1.0f);
  (void)cam;
}

SceneDesc pathScene() {
  SceneDesc s = orthoScene(45, 30, 3.0, 6);
  s.camera.type = CameraDesc::Type::Perspective;
  s.camera.eye = {0.5, 1.0, 4.0};
  s.camera.fov = 45.0;
  s.film.filter = PixelFilter::BlackmanHarris;
  s.film.tonemap = Tonemap::Filmic;
  s.integrator.type = IntegratorDesc::Type::Path;
  s.integrator.maxDepth = 6;
  MaterialDesc gold;
  gold.type = MaterialDesc::Type::Conductor;
  gold.color = Vec3(1.0, 0.8, 0.4);
  gold.roughness = 0.3;
  MaterialDesc red;
  red.type = MaterialDesc::Type::Plastic;
  red.color = Vec3(0.8, 0.1, 0.1);
  s.materials.push_back(gold);
  s.materials.push_back(red);
  LightDesc area;
  area.type = LightDesc::Type::Sphere;
  area.position = {1.0, 3.0, 1.0};
  area.radius = 0.5;
  area.intensity = 8.0;
  LightDesc sun;
  sun.type = LightDesc::Type::Distant;
  sun.direction = {-0.5, 1.0, 0.3};
  sun.angle = 2.0;
  sun.intensity = 2.0;
  s.lights = {area, sun};
  ObjectDesc ground;
  ground.type = ObjectDesc::Type::Quad;
  ground.corner = {-3.0, -1.0, -3.0};
  ground.edge1 = {0.0, 0.0, 6.0};
  ground.edge2 = {6.0, 0.0, 0.0};
  s.objects.push_back(ground);
  ObjectDesc ball;
  ball.center = {0.8, -0.4, -0.5};
  ball.radius = 0.6;
  ball.material = 1;
  s.objects.push_back(ball);
  const int c = addCurve(s, makeBezier({{-1.5, -1.0, 0.0}, {-1.0, 1.5, 0.5}, {0.5, 1.5, -0.5}, {1.5, 0.0, 0.5}}), 0.12);
  s.curves[c].material = 2;
  return s;
}

TEST(RenderImage, OneAndTwoThreadsAndAnyTilingAreBitIdentical) {
  const SceneDesc s = pathScene();
  const auto traceable = test::build(s);
  RenderOptions one, two, odd;
  one.threads = 1;
  two.threads = 2;
  odd.threads = 2;
  odd.tileSize = 7;
  const RenderResult a = renderScene(s, *traceable, one);
  const RenderResult b = renderScene(s, *traceable, two);
  const RenderResult c = renderScene(s, *traceable, odd);
  int nonBlack = 0;
  for (int y = 0; y < s.film.height; ++y) {
    for (int x = 0; x < s.film.width; ++x) {
      const PixelValue &pa = a.film.at(x, y), &pb = b.film.at(x, y), &pc = c.film.at(x, y);
      ASSERT_EQ(std::memcmp(&pa.color, &pb.color, sizeof pa.color), 0) << x << "," << y;
      ASSERT_EQ(std::memcmp(&pa.variance, &pb.variance, sizeof pa.variance), 0);
      ASSERT_EQ(std::memcmp(&pa.color, &pc.color, sizeof pa.color), 0) << x << "," << y;
      ASSERT_EQ(pa.alpha, pc.alpha);
      if (pa.color.x > 0.01f) ++nonBlack;
    }
  }
  EXPECT_GT(nonBlack, s.film.width * s.film.height / 2);  // something was really lit
  EXPECT_EQ(a.stats.rays, b.stats.rays);
}

TEST(RenderImage, SampleBatchesAcrossPixelsChangeNothing) {
  // The renderer generates camera samples in batches that span pixels (and, above the
  // batch size, split one pixel's samples). A tile one pixel wide renders each pixel on its
  // own; wider tiles, a Gaussian filter and spp not dividing the batch must give the same bits.
  SceneDesc s = pathScene();
  s.film.width = 24;
  s.film.height = 10;
  s.film.filter = PixelFilter::Gaussian;
  s.film.filterRadius = 1.5;
  s.film.aovs = {Aov::Depth, Aov::CurveId, Aov::CurveParam};
  const auto traceable = test::build(s);
  for (int spp : {5, 70}) {
    s.film.spp = spp;
    RenderOptions single, wide;
    single.threads = wide.threads = 1;
    single.tileSize = 1;
    wide.tileSize = 24;
    const RenderResult a = renderScene(s, *traceable, single);
    const RenderResult b = renderScene(s, *traceable, wide);
    int differing = 0;
    for (int y = 0; y < s.film.height; ++y) {
      for (int x = 0; x < s.film.width; ++x) {
        differing += std::memcmp(&a.film.at(x, y), &b.film.at(x, y), sizeof(PixelValue)) != 0;
      }
    }
    EXPECT_EQ(differing, 0) << "spp " << spp;
    EXPECT_EQ(a.stats.rays, b.stats.rays);
  }
}

TEST(RenderImage, TransparentFilmHasZeroAlphaOnBackground) {
  SceneDesc s = orthoScene(30, 40, 4.0, 4);
  s.film.transparent = true;
  s.integrator.type = IntegratorDesc::Type::Path;
  LightDesc sky;
  sky.type = LightDesc::Type::Sky;
  s.lights.push_back(sky);
  addCurve(s, straightLineX(3.0), 0.3);
  const RenderResult res = buildAndRender(s);
  EXPECT_EQ(res.film.at(2, 2).alpha, 0.0f);
  EXPECT_EQ(res.film.at(2, 2).color, glm::vec3(0.0f));
  EXPECT_EQ(res.film.at(15, 20).alpha, 1.0f);  // on the tube
  EXPECT_GT(res.film.at(15, 20).color.x, 0.1f);
  const Image png = filmToDisplayImage(res.film, s.film);
  ASSERT_EQ(png.channelCount(), 4);
  EXPECT_EQ(png.at(2, 2, 3), 0.0f);
  EXPECT_EQ(png.at(15, 20, 3), 1.0f);
}

TEST(RenderImage, CancelledRenderLeavesPixelsBlackAndSaysSo) {
  SceneDesc s = orthoScene(40, 40, 4.0, 2);
  addCurve(s, straightLineX(3.0), 0.3);
  const auto traceable = test::build(s);
  std::atomic<bool> cancel{true};
  RenderOptions opt;
  opt.cancel = &cancel;
  const RenderResult res = renderScene(s, *traceable, opt);
  EXPECT_TRUE(res.stats.interrupted);
  EXPECT_EQ(res.stats.tilesDone, 0);
  EXPECT_EQ(res.film.at(20, 20).color, glm::vec3(0.0f));
  EXPECT_EQ(res.film.at(20, 20).alpha, 0.0f);
}

TEST(RenderOutput, ExrCarriesMetadataAndAovLayers) {
  SceneDesc s = orthoScene(16, 12, 4.0, 4);
  s.film.aovs = {Aov::Depth, Aov::Normal, Aov::Albedo, Aov::CurveId, Aov::CurveParam, Aov::Variance};
  s.film.halfFloat = false;
  s.integrator.type = IntegratorDesc::Type::Debug;
  addCurve(s, straightLineX(3.0), 0.3);
  const auto traceable = test::build(s);
  const RenderResult res = renderScene(s, *traceable);
  const std::filesystem::path dir = std::filesystem::path(CT_BINARY_DIR) / "render-test-out" / "metadata";
  const std::string exr = (dir / "meta.exr").string();
  const std::string png = (dir / "sub" / "meta.png").string();
  std::filesystem::remove_all(dir);
  OutputInfo info;
  info.isa = traceable->stats().isa;
  writeFilm(exr, res.film, s, info);
  writeFilm(png, res.film, s, info);  // creates the missing folder
  EXPECT_EQ(readImageAttribute(exr, "curvetrace:scene"), "test.json");
  EXPECT_EQ(readImageAttribute(exr, "curvetrace:spp"), "4");
  EXPECT_EQ(readImageAttribute(exr, "curvetrace:seed"), "1");
  EXPECT_EQ(readImageAttribute(exr, "curvetrace:version"), curvetraceVersion());
  EXPECT_FALSE(curvetraceVersion().empty());
  EXPECT_FALSE(info.isa.empty());
  EXPECT_EQ(readImageAttribute(exr, "curvetrace:embree_isa"), info.isa);
  const Image back = readImage(exr);
  for (const char* ch : {"R", "G", "B", "A", "Z", "N.X", "N.Y", "N.Z", "albedo.R", "albedo.G", "albedo.B", "curve_id",
                         "t", "variance.R", "variance.G", "variance.B"}) {
    EXPECT_GE(back.channelIndex(ch), 0) << ch;
  }
  // Pixel (8, 6) looks down at y = -1/6 (pixel size 1/3, centre row 6.5 of 12): the
  // tube's surface there is at z = sqrt(r^2 - y^2) and the camera at z = 10.
  const int z = back.channelIndex("Z");
  const double y = -1.0 / 6.0;
  EXPECT_NEAR(back.at(8, 6, z), 10.0 - std::sqrt(0.09 - y * y), 1e-3);
  EXPECT_EQ(back.at(8, 6, back.channelIndex("curve_id")), 0.0f);
  EXPECT_EQ(back.at(8, 0, back.channelIndex("curve_id")), -1.0f);
  const Image pngBack = readImage(png);
  EXPECT_EQ(pngBack.channelCount(), 3);
  EXPECT_EQ(pngBack.width, 16);
}

}  // namespace
}  // namespace ct
