#include "geometry/flat_tessellation.h"

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace ct {

double secondDerivativeBound(const std::array<glm::dvec4, 4>& bz) {
  double d2 = 0.0;
  for (std::size_t i = 0; i < 2; ++i) {
    d2 = std::max(d2, 6.0 * glm::length(Vec3(bz[i]) - 2.0 * Vec3(bz[i + 1]) + Vec3(bz[i + 2])));
  }
  return d2;
}

namespace {

/// Shortest distance from p to the box (0 inside).
double distanceToBox(const Vec3& p, const Vec3& lo, const Vec3& hi) {
  return glm::length(glm::max(lo - p, glm::max(Vec3(0.0), p - hi)));
}

}  // namespace

double pixelSizeAt(const std::array<glm::dvec4, 4>& bz, const CameraDesc& camera, int imageHeight) {
  if (imageHeight <= 0) imageHeight = 512;
  if (camera.type == CameraDesc::Type::Orthographic) return camera.height / imageHeight;
  Vec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
  for (const glm::dvec4& q : bz) {
    lo = glm::min(lo, Vec3(q));
    hi = glm::max(hi, Vec3(q));
  }
  const double tanHalf = std::tan(0.5 * camera.fov * 3.14159265358979323846 / 180.0);
  return 2.0 * distanceToBox(camera.eye, lo, hi) * tanHalf / imageHeight;
}

namespace {

int required(const std::array<glm::dvec4, 4>& bz, const CameraDesc& camera, int imageHeight) {
  const double d2 = secondDerivativeBound(bz);
  if (!(d2 > 0.0)) return 1;  // straight: one quad is exact
  const double pixel = pixelSizeAt(bz, camera, imageHeight);
  if (!(pixel > 0.0)) return kMaxTessellationRate * kMaxFlatSplits;
  const double n = std::ceil(std::sqrt(d2 / (2.0 * pixel)));
  return static_cast<int>(std::min(n, static_cast<double>(kMaxTessellationRate * kMaxFlatSplits)));
}

}  // namespace

std::array<glm::dvec4, 4> bezierPiece(const std::array<glm::dvec4, 4>& bz, double a, double b) {
  // Blossom f(u1, u2, u3): de Casteljau with a different parameter at each level.
  // The piece [a, b] has control points f(a,a,a), f(a,a,b), f(a,b,b), f(b,b,b).
  auto blossom = [&](double u1, double u2, double u3) {
    std::array<glm::dvec4, 3> l1{};
    for (std::size_t i = 0; i < 3; ++i) l1[i] = (1.0 - u1) * bz[i] + u1 * bz[i + 1];
    const glm::dvec4 l20 = (1.0 - u2) * l1[0] + u2 * l1[1];
    const glm::dvec4 l21 = (1.0 - u2) * l1[1] + u2 * l1[2];
    return (1.0 - u3) * l20 + u3 * l21;
  };
  return {blossom(a, a, a), blossom(a, a, b), blossom(a, b, b), blossom(b, b, b)};
}

int requiredTessellation(const CurveBuffers& b, std::size_t s, const CameraDesc& camera, int imageHeight) {
  return required(segmentBezier(b, s), camera, imageHeight);
}

int flatTessellationRate(const CurveBuffers& b, const CameraDesc& camera, int imageHeight) {
  int rate = 1;
  for (std::size_t s = 0; s < b.segmentCount(); ++s) {
    rate = std::max(rate, std::min(requiredTessellation(b, s, camera, imageHeight), kMaxTessellationRate));
  }
  return rate;
}

int prepareFlatCurve(CurveBuffers& b, const CameraDesc& camera, int imageHeight) {
  if (b.basis == CurveBasis::Linear) return 1;
  bool split = false;
  for (std::size_t s = 0; s < b.segmentCount() && !split; ++s) {
    split = requiredTessellation(b, s, camera, imageHeight) > kMaxTessellationRate;
  }
  if (split) {
    CurveBuffers out = emptyBezierLike(b);
    for (std::size_t s = 0; s < b.segmentCount(); ++s) {
      const std::array<glm::dvec4, 4> bz = segmentBezier(b, s);
      const int need = required(bz, camera, imageHeight);
      const int k = std::clamp((need + kMaxTessellationRate - 1) / kMaxTessellationRate, 1, kMaxFlatSplits);
      const ParamRange range = b.segmentRange[s];
      for (int j = 0; j < k; ++j) {
        const double u0 = static_cast<double>(j) / k, u1 = static_cast<double>(j + 1) / k;
        out.indices.push_back(static_cast<std::uint32_t>(out.vertices.size()));
        for (const glm::dvec4& q : bezierPiece(bz, u0, u1)) out.vertices.emplace_back(glm::vec4(q));
        out.segmentRange.push_back({range.at(u0), j + 1 == k ? range.t1 : range.at(u1)});
      }
    }
    b = std::move(out);
  }
  return flatTessellationRate(b, camera, imageHeight);
}

double flatChordDeviation(const CurveBuffers& b, int rate) {
  const double n = std::max(rate, 1);
  double dev = 0.0;
  for (std::size_t s = 0; s < b.segmentCount(); ++s) {
    dev = std::max(dev, secondDerivativeBound(segmentBezier(b, s)) / (8.0 * n * n));
  }
  return dev;
}

}  // namespace ct
