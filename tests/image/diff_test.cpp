// diffImages: statistics against a direct computation and against OIIO's own
// ImageBufAlgo::compare (what idiff calls), verdicts, non-finite values, mismatches,
// channel handling, ID channels, regions and coverage classes.
#include "image/diff.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <gtest/gtest.h>

#include <cmath>
#include <random>

namespace {

ct::Image makeImage(int w, int h, std::vector<std::string> channels, float value = 0.0f) {
  ct::Image img;
  img.width = w;
  img.height = h;
  img.channels = std::move(channels);
  img.pixels.assign(static_cast<std::size_t>(w) * h * img.channels.size(), value);
  return img;
}

ct::Image randomImage(int w, int h, unsigned seed, float lo = 0.0f, float hi = 1.0f) {
  ct::Image img = makeImage(w, h, {"R", "G", "B"});
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(lo, hi);
  for (float& v : img.pixels) v = u(rng);
  return img;
}

ct::DiffOptions noFlip() {
  ct::DiffOptions o;
  o.flip = ct::FlipMode::Off;
  return o;
}

}  // namespace

TEST(Diff, StatisticsMatchDirectComputation) {
  const ct::Image a = randomImage(37, 23, 1, 0.0f, 3.0f);
  const ct::Image b = randomImage(37, 23, 2, 0.0f, 3.0f);
  ct::DiffOptions o = noFlip();
  o.failThreshold = 1.0f;
  o.warnThreshold = 0.5f;
  const ct::DiffResult r = ct::diffImages(a, b, o);
  double sum = 0, sum2 = 0, mx = -1, peak = 1;
  int mxIndex = -1;
  std::int64_t fail = 0, warn = 0;
  for (int p = 0; p < 37 * 23; ++p) {
    bool f = false, wv = false;
    for (int c = 0; c < 3; ++c) {
      const double d = std::abs(double(a.pixels[3 * p + c]) - double(b.pixels[3 * p + c]));
      sum += d;
      sum2 += d * d;
      if (d > mx) {
        mx = d;
        mxIndex = 3 * p + c;
      }
      peak = std::max({peak, double(a.pixels[3 * p + c]), double(b.pixels[3 * p + c])});
      f = f || d > 1.0;
      wv = wv || d > 0.5;
    }
    fail += f;
    warn += wv;
  }
  const double n = 37.0 * 23.0 * 3.0;
  EXPECT_NEAR(r.meanError, sum / n, 1e-12);
  EXPECT_NEAR(r.rmsError, std::sqrt(sum2 / n), 1e-12);
  EXPECT_NEAR(r.psnr, 20.0 * std::log10(peak / std::sqrt(sum2 / n)), 1e-10);
  EXPECT_NEAR(r.maxError, mx, 1e-12);
  EXPECT_EQ(r.maxX, (mxIndex / 3) % 37);
  EXPECT_EQ(r.maxY, (mxIndex / 3) / 37);
  EXPECT_EQ(r.maxChannel, a.channels[mxIndex % 3]);
  EXPECT_EQ(r.failPixels, fail);
  EXPECT_EQ(r.warnPixels, warn);
  EXPECT_NEAR(r.failPercent, 100.0 * fail / (37.0 * 23.0), 1e-12);
  EXPECT_EQ(r.verdict, ct::Verdict::Fail);
}

TEST(Diff, StatisticsMatchOiioCompare) {
  // OIIO's ImageBufAlgo::compare is what idiff prints; agree to 1e-9 (the CLI tests
  // also run the idiff binary itself).
  for (unsigned seed : {3u, 4u, 5u}) {
    const ct::Image a = randomImage(50, 40, seed, 0.0f, seed == 5 ? 4.0f : 1.0f);
    ct::Image b = a;
    std::mt19937 rng(seed + 100);
    std::normal_distribution<float> noise(0.0f, 0.02f);
    for (float& v : b.pixels) v += noise(rng);
    OIIO::ImageSpec spec(50, 40, 3, OIIO::TypeDesc::FLOAT);
    OIIO::ImageBuf ba(spec, const_cast<float*>(a.pixels.data()));
    OIIO::ImageBuf bb(spec, const_cast<float*>(b.pixels.data()));
    const auto cr = OIIO::ImageBufAlgo::compare(ba, bb, 0.03f, 0.01f);
    ct::DiffOptions o = noFlip();
    o.failThreshold = 0.03f;
    o.warnThreshold = 0.01f;
    o.allowNegative = true;
    const ct::DiffResult r = ct::diffImages(a, b, o);
    EXPECT_NEAR(r.meanError, cr.meanerror, 1e-9);
    EXPECT_NEAR(r.rmsError, cr.rms_error, 1e-9);
    EXPECT_NEAR(r.psnr, cr.PSNR, 1e-9);
    EXPECT_NEAR(r.maxError, cr.maxerror, 1e-9);
    EXPECT_EQ(r.maxX, cr.maxx);
    EXPECT_EQ(r.maxY, cr.maxy);
    EXPECT_EQ(r.maxChannel, a.channels[cr.maxc]);
    EXPECT_EQ(r.failPixels, static_cast<std::int64_t>(cr.nfail));
    EXPECT_EQ(r.warnPixels, static_cast<std::int64_t>(cr.nwarn));
  }
}

TEST(Diff, IdenticalImagesPassWithInfinitePsnr) {
  const ct::Image a = randomImage(8, 8, 7);
  const ct::DiffResult r = ct::diffImages(a, a, ct::DiffOptions{});
  EXPECT_EQ(r.verdict, ct::Verdict::Pass);
  EXPECT_EQ(r.meanError, 0.0);
  EXPECT_TRUE(std::isinf(r.psnr));
  EXPECT_TRUE(r.flip.computed);
  EXPECT_EQ(r.flip.max, 0.0);
}

TEST(Diff, VerdictFollowsThresholds) {
  ct::Image a = makeImage(10, 10, {"R", "G", "B"}, 0.5f);
  ct::Image b = a;
  b.at(3, 4, 0) = 0.55f;  // one pixel off by 0.05
  ct::DiffOptions o = noFlip();
  o.failThreshold = 0.1f;
  o.warnThreshold = 0.01f;
  // Nothing fails, one pixel warns: WARNING (idiff 2.4.7 says PASS here).
  ct::DiffResult r = ct::diffImages(a, b, o);
  EXPECT_EQ(r.failPixels, 0);
  EXPECT_EQ(r.warnPixels, 1);
  EXPECT_EQ(r.verdict, ct::Verdict::Warn);
  // 1% of pixels warn; --warnpercent 1 allows exactly that.
  o.warnPercent = 1.0f;
  EXPECT_EQ(ct::diffImages(a, b, o).verdict, ct::Verdict::Pass);
  // --hardwarn below the max error warns again.
  o.hardWarn = 0.04f;
  EXPECT_EQ(ct::diffImages(a, b, o).verdict, ct::Verdict::Warn);
  // Fail threshold below the error: FAILURE unless --failpercent allows 1%.
  o.failThreshold = 0.02f;
  EXPECT_EQ(ct::diffImages(a, b, o).verdict, ct::Verdict::Fail);
  o.failPercent = 1.0f;
  EXPECT_NE(ct::diffImages(a, b, o).verdict, ct::Verdict::Fail);
  o.failPercent = 0.99f;
  EXPECT_EQ(ct::diffImages(a, b, o).verdict, ct::Verdict::Fail);
  o.failPercent = 100.0f;
  o.hardFail = 0.049f;
  EXPECT_EQ(ct::diffImages(a, b, o).verdict, ct::Verdict::Fail);
}

TEST(Diff, MetricsGateTheVerdict) {
  ct::Image a = makeImage(10, 10, {"R", "G", "B"}, 0.5f);
  ct::Image b = a;
  b.at(0, 0, 1) = 0.8f;  // mean error 0.3 / 300 = 0.001, max 0.3
  ct::DiffOptions o = noFlip();
  o.metric = ct::DiffMetric::Mean;
  o.failThreshold = 0.002f;
  o.warnThreshold = 0.0005f;
  ct::DiffResult r = ct::diffImages(a, b, o);
  EXPECT_NEAR(r.meanError, 0.001, 1e-7);
  EXPECT_EQ(r.verdict, ct::Verdict::Warn);
  o.failThreshold = 0.0009f;
  EXPECT_EQ(ct::diffImages(a, b, o).verdict, ct::Verdict::Fail);
  o.metric = ct::DiffMetric::Max;
  o.failThreshold = 0.31f;
  o.warnThreshold = 0.31f;
  EXPECT_EQ(ct::diffImages(a, b, o).verdict, ct::Verdict::Pass);
  // PSNR thresholds are minimums: 20 log10(1 / sqrt(0.09 / 300)) = 35.23 dB.
  o.metric = ct::DiffMetric::Psnr;
  o.failThreshold = 30.0f;
  o.warnThreshold = 40.0f;
  r = ct::diffImages(a, b, o);
  EXPECT_NEAR(r.psnr, 20.0 * std::log10(1.0 / std::sqrt(0.09 / 300.0)), 1e-4);
  EXPECT_EQ(r.verdict, ct::Verdict::Warn);
  o.metric = ct::DiffMetric::Rmse;
  o.failThreshold = 0.01f;
  o.warnThreshold = 0.01f;
  EXPECT_EQ(ct::diffImages(a, b, o).verdict, ct::Verdict::Fail);  // rms = 0.0173
  o.metric = ct::DiffMetric::Flip;
  EXPECT_THROW(ct::diffImages(a, b, o), ct::ImageMismatchError);  // FLIP switched off
  o.flip = ct::FlipMode::Ldr;
  o.failThreshold = 0.5f;
  o.warnThreshold = 1e-6f;
  r = ct::diffImages(a, b, o);
  EXPECT_GT(r.flip.mean, 0.0);
  EXPECT_EQ(r.verdict, ct::Verdict::Warn);
}

TEST(Diff, NanInfAndNegativeValuesAreCountedListedAndFail) {
  ct::Image a = makeImage(6, 5, {"R", "G", "B"}, 0.25f);
  ct::Image b = a;
  b.at(2, 3, 1) = NAN;
  b.at(4, 1, 0) = INFINITY;
  b.at(5, 4, 2) = -0.5f;
  ct::DiffOptions o = noFlip();
  o.failThreshold = 1.0f;
  o.warnThreshold = 1.0f;
  o.hardFail = 10.0f;
  ct::DiffResult r = ct::diffImages(a, b, o);
  EXPECT_EQ(r.healthA.nanCount + r.healthA.infCount + r.healthA.negativeCount, 0);
  EXPECT_EQ(r.healthB.nanCount, 1);
  EXPECT_EQ(r.healthB.infCount, 1);
  EXPECT_EQ(r.healthB.negativeCount, 1);
  ASSERT_EQ(r.healthB.nanWhere.size(), 1u);
  EXPECT_EQ(r.healthB.nanWhere[0].x, 2);
  EXPECT_EQ(r.healthB.nanWhere[0].y, 3);
  EXPECT_EQ(r.healthB.nanWhere[0].channel, "G");
  EXPECT_EQ(r.healthB.infWhere[0].x, 4);
  EXPECT_EQ(r.healthB.negativeWhere[0].channel, "B");
  EXPECT_EQ(r.verdict, ct::Verdict::Fail);
  // Non-finite values stay out of the sums: the only finite error is 0.75 at (5,4,B).
  EXPECT_NEAR(r.maxError, 0.75, 1e-7);
  EXPECT_NEAR(r.meanError, 0.75 / (30.0 * 3.0 - 2.0), 1e-9);
  o.allowNonFinite = true;
  o.allowNegative = true;
  r = ct::diffImages(a, b, o);
  EXPECT_EQ(r.verdict, ct::Verdict::Warn);
}

TEST(Diff, SizeAndChannelMismatchesThrowUnlessReconciled) {
  const ct::Image a = makeImage(8, 8, {"R", "G", "B"}, 0.5f);
  const ct::Image small = makeImage(4, 4, {"R", "G", "B"}, 0.5f);
  EXPECT_THROW(ct::diffImages(a, small, noFlip()), ct::ImageMismatchError);
  ct::DiffOptions o = noFlip();
  o.resize = true;
  const ct::DiffResult r = ct::diffImages(a, small, o);
  EXPECT_TRUE(r.resized);
  EXPECT_NEAR(r.maxError, 0.0, 1e-6);  // a constant image resamples to itself
  const ct::Image rgba = makeImage(8, 8, {"R", "G", "B", "A"}, 0.5f);
  EXPECT_THROW(ct::diffImages(a, rgba, noFlip()), ct::ImageMismatchError);
  o = noFlip();
  o.channels = {"R", "G", "B"};
  EXPECT_EQ(ct::diffImages(a, rgba, o).verdict, ct::Verdict::Pass);
  o.channels = {"Z"};
  EXPECT_THROW(ct::diffImages(a, rgba, o), ct::ImageMismatchError);
}

TEST(Diff, ChannelsAndLayersMatchByName) {
  ct::Image a = makeImage(4, 4, {"R", "G", "B", "diffuse.R", "diffuse.G"});
  ct::Image b = makeImage(4, 4, {"diffuse.G", "B", "G", "diffuse.R", "R"});
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x)
      for (const std::string& n : a.channels)
        b.at(x, y, b.channelIndex(n)) = a.at(x, y, a.channelIndex(n)) = u(rng);
  EXPECT_EQ(ct::diffImages(a, b, noFlip()).maxError, 0.0);
  b.at(1, 1, b.channelIndex("diffuse.R")) += 0.5f;
  ct::DiffOptions o = noFlip();
  o.channels = {"diffuse"};  // a layer prefix
  const ct::DiffResult r = ct::diffImages(a, b, o);
  EXPECT_EQ(r.channels, (std::vector<std::string>{"diffuse.R", "diffuse.G"}));
  EXPECT_EQ(r.maxChannel, "diffuse.R");
  EXPECT_NEAR(r.maxError, 0.5, 1e-6);
  o.channels = {"R", "G", "B"};
  EXPECT_EQ(ct::diffImages(a, b, o).maxError, 0.0);
}

TEST(Diff, IdChannelsAreComparedExactly) {
  EXPECT_TRUE(ct::isIdLikeChannel("id"));
  EXPECT_TRUE(ct::isIdLikeChannel("curve_id"));
  EXPECT_TRUE(ct::isIdLikeChannel("curveId"));
  EXPECT_TRUE(ct::isIdLikeChannel("objectID"));
  EXPECT_TRUE(ct::isIdLikeChannel("aov.id"));
  EXPECT_FALSE(ct::isIdLikeChannel("width"));
  EXPECT_FALSE(ct::isIdLikeChannel("fluid"));
  EXPECT_FALSE(ct::isIdLikeChannel("R"));
  ct::Image a = makeImage(5, 5, {"R", "G", "B", "curve_id"}, 0.5f);
  ct::Image b = a;
  b.at(2, 2, 3) = std::nextafter(0.5f, 1.0f);  // an ID differing by one ulp
  ct::DiffOptions o = noFlip();
  o.failThreshold = 1.0f;
  o.warnThreshold = 1.0f;
  ct::DiffResult r = ct::diffImages(a, b, o);
  EXPECT_EQ(r.idChannels, std::vector<std::string>{"curve_id"});
  EXPECT_EQ(r.channels, (std::vector<std::string>{"R", "G", "B"}));
  EXPECT_EQ(r.idMismatchPixels, 1);
  EXPECT_EQ(r.failPixels, 1);
  EXPECT_EQ(r.maxError, 0.0);  // IDs are not part of the error statistics
  EXPECT_EQ(r.verdict, ct::Verdict::Fail);
  o.noIdChannels = true;  // --id-channels none: an ordinary value channel
  r = ct::diffImages(a, b, o);
  EXPECT_EQ(r.verdict, ct::Verdict::Pass);
  EXPECT_GT(r.maxError, 0.0);
}

TEST(Diff, CropAndMaskRestrictTheComparison) {
  ct::Image a = makeImage(10, 10, {"R", "G", "B"}, 0.5f);
  ct::Image b = a;
  b.at(1, 1, 0) = 0.9f;  // outside the crop
  b.at(6, 7, 2) = 0.6f;  // inside
  ct::DiffOptions o = noFlip();
  o.crop = ct::PixelRect{5, 5, 5, 5};
  ct::DiffResult r = ct::diffImages(a, b, o);
  EXPECT_EQ(r.pixels, 25);
  EXPECT_NEAR(r.maxError, 0.1, 1e-6);
  EXPECT_EQ(r.maxX, 1);  // crop coordinates
  EXPECT_EQ(r.maxY, 2);
  EXPECT_EQ(r.failPixels, 1);
  o.crop = ct::PixelRect{5, 5, 6, 5};
  EXPECT_THROW(ct::diffImages(a, b, o), ct::ImageMismatchError);
  // Mask that excludes (6,7): no difference left inside the crop.
  o.crop = ct::PixelRect{5, 5, 5, 5};
  ct::Image mask = makeImage(10, 10, {"Y"}, 1.0f);
  mask.at(6, 7, 0) = 0.0f;
  o.mask = mask;
  r = ct::diffImages(a, b, o);
  EXPECT_EQ(r.pixels, 24);
  EXPECT_EQ(r.maxError, 0.0);
  EXPECT_EQ(r.verdict, ct::Verdict::Pass);
}

TEST(Diff, CoverageClassesAndChangesFromAlpha) {
  // A disc of radius 6 (alpha 1 inside, 0 outside) shifted by one pixel in B.
  const int w = 24, h = 24;
  auto disc = [&](float cx) {
    ct::Image img = makeImage(w, h, {"R", "G", "B", "A"}, 0.0f);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x)
        if (std::hypot(x - cx, y - 12.0f) < 6.0f)
          for (int c = 0; c < 4; ++c) img.at(x, y, c) = 1.0f;
    return img;
  };
  const ct::Image a = disc(12.0f), b = disc(13.0f);
  std::int64_t hitToMiss = 0, missToHit = 0;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      hitToMiss += a.at(x, y, 3) > 0 && b.at(x, y, 3) == 0;
      missToHit += a.at(x, y, 3) == 0 && b.at(x, y, 3) > 0;
    }
  ct::DiffOptions o = noFlip();
  o.failThreshold = 0.5f;
  o.warnThreshold = 0.5f;
  ct::DiffResult r = ct::diffImages(a, b, o);
  ASSERT_TRUE(r.classesAvailable);
  EXPECT_EQ(r.coverageSource, "A");
  EXPECT_EQ(r.hitToMiss, hitToMiss);
  EXPECT_EQ(r.missToHit, missToHit);
  EXPECT_GT(hitToMiss, 0);
  // Every changed pixel is an edge pixel; interior and background are untouched.
  EXPECT_EQ(r.classes[1].failPixels, hitToMiss + missToHit);
  EXPECT_EQ(r.classes[0].failPixels, 0);
  EXPECT_EQ(r.classes[2].failPixels, 0);
  EXPECT_EQ(r.classes[0].pixels + r.classes[1].pixels + r.classes[2].pixels, w * h);
  EXPECT_EQ(r.classMap[12 * w + 12], 2);  // centre: interior
  EXPECT_EQ(r.classMap[0], 0);            // corner: background
  EXPECT_EQ(r.verdict, ct::Verdict::Fail);
  // Tolerating anything on edges passes; a strict interior still holds.
  o.edge.fail = 2.0f;
  o.edge.warn = 2.0f;
  o.interior.fail = 1e-6f;
  EXPECT_EQ(ct::diffImages(a, b, o).verdict, ct::Verdict::Pass);
  o.coverageFail = hitToMiss + missToHit - 1;
  EXPECT_EQ(ct::diffImages(a, b, o).verdict, ct::Verdict::Fail);
}

TEST(Diff, CoverageClassesFromIdChannel) {
  ct::Image a = makeImage(12, 12, {"R", "G", "B", "curve_id"}, 0.0f);
  for (int y = 0; y < 12; ++y)
    for (int x = 0; x < 12; ++x) a.at(x, y, 3) = x < 4 ? -1.0f : (x < 8 ? 0.0f : 1.0f);
  const ct::DiffResult r = ct::diffImages(a, a, noFlip());
  ASSERT_TRUE(r.classesAvailable);
  EXPECT_EQ(r.coverageSource, "curve_id");
  EXPECT_EQ(r.classMap[5 * 12 + 1], 0);   // id -1: background
  EXPECT_EQ(r.classMap[5 * 12 + 4], 1);   // next to the background
  EXPECT_EQ(r.classMap[5 * 12 + 7], 1);   // next to curve 1
  EXPECT_EQ(r.classMap[5 * 12 + 5], 2);   // inside curve 0
  EXPECT_EQ(r.classMap[5 * 12 + 10], 2);  // inside curve 1
}

TEST(Diff, InfiniteDepthOfMissesMatchesButAChangeFails) {
  // Z = inf where the ray missed (the renderer's convention) is legitimate in both
  // images; depth going from finite to inf (a hit became a miss) fails the pixel.
  ct::Image a = makeImage(6, 6, {"R", "G", "B", "Z", "N.Y"}, 0.5f);
  for (int y = 0; y < 6; ++y) {
    a.at(0, y, 3) = INFINITY;
    a.at(1, y, 4) = -1.0f;  // a downward normal is not a negative colour
  }
  ct::Image b = a;
  ct::DiffOptions o = noFlip();
  ct::DiffResult r = ct::diffImages(a, b, o);
  EXPECT_EQ(r.healthA.infCount, 0);
  EXPECT_EQ(r.healthA.infAovCount, 6);
  EXPECT_EQ(r.healthA.negativeCount, 0);
  EXPECT_EQ(r.verdict, ct::Verdict::Pass);
  EXPECT_FALSE(std::isnan(r.maxAbsMap[0]));
  b.at(3, 2, 3) = INFINITY;
  r = ct::diffImages(a, b, o);
  EXPECT_EQ(r.nonFiniteChanges, 1);
  EXPECT_EQ(r.failPixels, 1);
  EXPECT_EQ(r.maxError, 0.0);
  EXPECT_EQ(r.verdict, ct::Verdict::Fail);
  o.metric = ct::DiffMetric::Mean;  // other metrics gate it too
  EXPECT_EQ(ct::diffImages(a, b, o).verdict, ct::Verdict::Fail);
}

TEST(Diff, OpaqueAlphaFallsBackToIdForClasses) {
  ct::Image a = makeImage(8, 8, {"R", "G", "B", "A", "curve_id"}, 1.0f);
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) a.at(x, y, 4) = x < 4 ? -1.0f : 3.0f;
  const ct::DiffResult r = ct::diffImages(a, a, noFlip());
  EXPECT_EQ(r.coverageSource, "curve_id");
  EXPECT_EQ(r.classMap[2 * 8 + 1], 0);
  EXPECT_EQ(r.classMap[2 * 8 + 6], 2);
  ct::Image t = a;
  t.at(0, 0, 3) = 0.0f;  // a transparent film: alpha decides
  EXPECT_EQ(ct::diffImages(t, t, noFlip()).coverageSource, "A");
}
