// FLIP (LDR and HDR); see flip.h. Every step follows the paper's Section 3-4:
// opponent space YyCxCz, contrast sensitivity filters, Hunt-adjusted HyAB colour
// difference, edge/point feature difference, and their combination.
#include "image/flip.h"

#include "curves/check.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>

namespace ct {

namespace {

using Vec3 = std::array<float, 3>;
using Mat3 = std::array<std::array<double, 3>, 3>;

// Paper constants: colour-error exponent and remapping knee, feature exponent and
// detector width (degrees).
constexpr float kQc = 0.7f;
constexpr float kPc = 0.4f;
constexpr float kPt = 0.95f;
constexpr float kQf = 0.5f;
constexpr double kFeatureWidthDeg = 0.082;

// Linear sRGB (D65) to CIE XYZ.
constexpr Mat3 kRgbToXyz{{{0.4124564, 0.3575761, 0.1804375},
                          {0.2126729, 0.7151522, 0.0721750},
                          {0.0193339, 0.1191920, 0.9503041}}};

Mat3 inverse(const Mat3& m) {
  const double det = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                     m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                     m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  Mat3 r{};
  r[0][0] = (m[1][1] * m[2][2] - m[1][2] * m[2][1]) / det;
  r[0][1] = (m[0][2] * m[2][1] - m[0][1] * m[2][2]) / det;
  r[0][2] = (m[0][1] * m[1][2] - m[0][2] * m[1][1]) / det;
  r[1][0] = (m[1][2] * m[2][0] - m[1][0] * m[2][2]) / det;
  r[1][1] = (m[0][0] * m[2][2] - m[0][2] * m[2][0]) / det;
  r[1][2] = (m[0][2] * m[1][0] - m[0][0] * m[1][2]) / det;
  r[2][0] = (m[1][0] * m[2][1] - m[1][1] * m[2][0]) / det;
  r[2][1] = (m[0][1] * m[2][0] - m[0][0] * m[2][1]) / det;
  r[2][2] = (m[0][0] * m[1][1] - m[0][1] * m[1][0]) / det;
  return r;
}

const Mat3& xyzToRgb() {
  static const Mat3 inv = inverse(kRgbToXyz);
  return inv;
}

Vec3 mul(const Mat3& m, const Vec3& v) {
  Vec3 r{};
  for (int i = 0; i < 3; ++i)
    r[i] = static_cast<float>(m[i][0] * v[0] + m[i][1] * v[1] + m[i][2] * v[2]);
  return r;
}

// Reference white: XYZ of RGB (1,1,1), so that white has zero chroma exactly.
const Vec3& whitePoint() {
  static const Vec3 w = mul(kRgbToXyz, Vec3{1.0f, 1.0f, 1.0f});
  return w;
}

float srgbToLinear(float v) {
  v = std::clamp(v, 0.0f, 1.0f);
  return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
}

// YyCxCz: CIELAB without the cube root (linear in XYZ), so that it can be filtered.
Vec3 xyzToYcxcz(const Vec3& xyz) {
  const Vec3& w = whitePoint();
  const float x = xyz[0] / w[0], y = xyz[1] / w[1], z = xyz[2] / w[2];
  return {116.0f * y - 16.0f, 500.0f * (x - y), 200.0f * (y - z)};
}

Vec3 ycxczToXyz(const Vec3& c) {
  const Vec3& w = whitePoint();
  const float y = (c[0] + 16.0f) / 116.0f;
  return {(y + c[1] / 500.0f) * w[0], y * w[1], (y - c[2] / 200.0f) * w[2]};
}

Vec3 xyzToLab(const Vec3& xyz) {
  const Vec3& w = whitePoint();
  constexpr float eps = 216.0f / 24389.0f;
  constexpr float kappa = 24389.0f / 27.0f;
  auto f = [&](float t) { return t > eps ? std::cbrt(t) : (kappa * t + 16.0f) / 116.0f; };
  const float fx = f(xyz[0] / w[0]), fy = f(xyz[1] / w[1]), fz = f(xyz[2] / w[2]);
  return {116.0f * fy - 16.0f, 500.0f * (fx - fy), 200.0f * (fy - fz)};
}

// Hunt effect: chroma appears weaker at low luminance; scale a*, b* by L*/100.
Vec3 hunt(const Vec3& lab) { return {lab[0], 0.01f * lab[0] * lab[1], 0.01f * lab[0] * lab[2]}; }

// HyAB: city-block distance in L plus Euclidean distance in (a, b).
float hyab(const Vec3& p, const Vec3& q) {
  return std::abs(p[0] - q[0]) + std::hypot(p[1] - q[1], p[2] - q[2]);
}

// Largest colour difference: between Hunt-adjusted pure green and pure blue.
float maxColorDistance() {
  const Vec3 g = hunt(xyzToLab(mul(kRgbToXyz, Vec3{0.0f, 1.0f, 0.0f})));
  const Vec3 b = hunt(xyzToLab(mul(kRgbToXyz, Vec3{0.0f, 0.0f, 1.0f})));
  return std::pow(hyab(g, b), kQc);
}

/// A single-channel float plane.
struct Plane {
  int width = 0;
  int height = 0;
  std::vector<float> v;
  Plane(int w, int h) : width(w), height(h), v(static_cast<std::size_t>(w) * h, 0.0f) {}
  float& at(int x, int y) { return v[static_cast<std::size_t>(y) * width + x]; }
  float at(int x, int y) const { return v[static_cast<std::size_t>(y) * width + x]; }
};

/// Separable convolution with clamp-to-edge borders: horizontal kernel h, vertical kernel k.
Plane convolve(const Plane& src, const std::vector<float>& h, const std::vector<float>& k) {
  const int rh = static_cast<int>(h.size() / 2), rk = static_cast<int>(k.size() / 2);
  const int w = src.width, ht = src.height;
  Plane tmp(w, ht), out(w, ht);
  tbb::parallel_for(0, ht, [&](int y) {
    for (int x = 0; x < w; ++x) {
      float s = 0.0f;
      for (int i = -rh; i <= rh; ++i) s += h[i + rh] * src.at(std::clamp(x + i, 0, w - 1), y);
      tmp.at(x, y) = s;
    }
  });
  tbb::parallel_for(0, ht, [&](int y) {
    for (int x = 0; x < w; ++x) {
      float s = 0.0f;
      for (int j = -rk; j <= rk; ++j) s += k[j + rk] * tmp.at(x, std::clamp(y + j, 0, ht - 1));
      out.at(x, y) = s;
    }
  });
  return out;
}

/// One Gaussian term a * sqrt(pi/b) * exp(-pi^2 r^2 / b) of a contrast sensitivity filter.
struct CsfTerm {
  float a;
  float b;
};

// Achromatic, red-green and blue-yellow CSF filters (paper, Section 3.1, Table 1).
constexpr std::array<std::array<CsfTerm, 2>, 3> kCsf{{
    {{{1.0f, 0.0047f}, {0.0f, 1e-5f}}},
    {{{1.0f, 0.0053f}, {0.0f, 1e-5f}}},
    {{{34.1f, 0.04f}, {13.5f, 0.025f}}},
}};

/// Applies the CSF filter of one opponent channel. Each Gaussian term is separable; the
/// sum of terms is normalized to unit weight over the square (2r+1)^2 window, as in 2D.
Plane csfFilter(const Plane& src, int channel, double ppd) {
  const double pi2 = std::numbers::pi * std::numbers::pi;
  double bMax = 0.0;
  for (const auto& terms : kCsf)
    for (const CsfTerm& t : terms) bMax = std::max(bMax, static_cast<double>(t.b));
  const int radius = static_cast<int>(std::ceil(3.0 * std::sqrt(bMax / (2.0 * pi2)) * ppd));
  struct Term {
    std::vector<float> g;
    double weight;
  };
  std::vector<Term> terms;
  double total = 0.0;
  for (const CsfTerm& t : kCsf[channel]) {
    if (t.a == 0.0f) continue;
    std::vector<double> g(2 * radius + 1);
    double sum = 0.0;
    for (int i = -radius; i <= radius; ++i) {
      const double x = i / ppd;  // degrees of visual angle
      g[i + radius] = std::exp(-pi2 * x * x / t.b);
      sum += g[i + radius];
    }
    // 2D weight of the term: a sqrt(pi/b) (sum of the 1D profile)^2.
    const double weight = t.a * std::sqrt(std::numbers::pi / t.b) * sum * sum;
    std::vector<float> gn(g.size());
    for (std::size_t i = 0; i < g.size(); ++i) gn[i] = static_cast<float>(g[i] / sum);
    terms.push_back({std::move(gn), weight});
    total += weight;
  }
  Plane out(src.width, src.height);
  for (const Term& t : terms) {
    const Plane f = convolve(src, t.g, t.g);
    const float s = static_cast<float>(t.weight / total);
    for (std::size_t i = 0; i < out.v.size(); ++i) out.v[i] += s * f.v[i];
  }
  return out;
}

/// Edge (first derivative of a Gaussian) and point (second derivative) detectors with
/// sigma = 0.5 * 0.082 degrees; positive and negative weights normalized to +1 and -1.
struct FeatureKernels {
  std::vector<float> gauss;  ///< normalized Gaussian across the derivative direction
  std::vector<float> edge;
  std::vector<float> point;
};

FeatureKernels featureKernels(double ppd) {
  const double sigma = 0.5 * kFeatureWidthDeg * ppd;
  const int radius = static_cast<int>(std::ceil(3.0 * sigma));
  const std::size_t n = 2 * radius + 1;
  std::vector<double> g(n), e(n), p(n);
  double gSum = 0.0, ePos = 0.0, eNeg = 0.0, pPos = 0.0, pNeg = 0.0;
  for (int i = -radius; i <= radius; ++i) {
    const double x = i;
    const double gi = std::exp(-x * x / (2.0 * sigma * sigma));
    g[i + radius] = gi;
    e[i + radius] = -x * gi;
    p[i + radius] = (x * x / (sigma * sigma) - 1.0) * gi;
    gSum += gi;
    (e[i + radius] > 0 ? ePos : eNeg) += std::abs(e[i + radius]);
    (p[i + radius] > 0 ? pPos : pNeg) += std::abs(p[i + radius]);
  }
  FeatureKernels k;
  for (std::size_t i = 0; i < n; ++i) {
    k.gauss.push_back(static_cast<float>(g[i] / gSum));
    k.edge.push_back(static_cast<float>(e[i] / (e[i] > 0 ? ePos : eNeg)));
    k.point.push_back(static_cast<float>(p[i] / (p[i] > 0 ? pPos : pNeg)));
  }
  return k;
}

/// Per-image preprocessing: opponent planes, then the filtered, Hunt-adjusted Lab image.
struct Prepared {
  std::vector<Vec3> lab;  ///< filtered, clamped, Hunt-adjusted L*a*b*
  Plane luminance;        ///< unfiltered Y / Yn in [0,1] for the feature detectors
};

Prepared prepare(const std::vector<float>& linearRgb, int w, int h, double ppd) {
  const std::size_t n = static_cast<std::size_t>(w) * h;
  std::array<Plane, 3> opp{Plane(w, h), Plane(w, h), Plane(w, h)};
  Prepared out{std::vector<Vec3>(n), Plane(w, h)};
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 rgb{std::clamp(linearRgb[3 * i], 0.0f, 1.0f),
                   std::clamp(linearRgb[3 * i + 1], 0.0f, 1.0f),
                   std::clamp(linearRgb[3 * i + 2], 0.0f, 1.0f)};
    const Vec3 c = xyzToYcxcz(mul(kRgbToXyz, rgb));
    for (int k = 0; k < 3; ++k) opp[k].v[i] = c[k];
    out.luminance.v[i] = (c[0] + 16.0f) / 116.0f;
  }
  std::array<Plane, 3> filtered{csfFilter(opp[0], 0, ppd), csfFilter(opp[1], 1, ppd),
                                csfFilter(opp[2], 2, ppd)};
  for (std::size_t i = 0; i < n; ++i) {
    Vec3 rgb = mul(xyzToRgb(), ycxczToXyz({filtered[0].v[i], filtered[1].v[i], filtered[2].v[i]}));
    for (float& c : rgb) c = std::clamp(c, 0.0f, 1.0f);
    out.lab[i] = hunt(xyzToLab(mul(kRgbToXyz, rgb)));
  }
  return out;
}

/// LDR-FLIP of linear RGB inputs in [0,1].
std::vector<float> flipOfLinear(const std::vector<float>& ref, const std::vector<float>& test,
                                int w, int h, double ppd) {
  const std::size_t n = static_cast<std::size_t>(w) * h;
  const Prepared pr = prepare(ref, w, h, ppd);
  const Prepared pt = prepare(test, w, h, ppd);
  const FeatureKernels k = featureKernels(ppd);
  const Plane edgeXr = convolve(pr.luminance, k.edge, k.gauss),
              edgeYr = convolve(pr.luminance, k.gauss, k.edge);
  const Plane edgeXt = convolve(pt.luminance, k.edge, k.gauss),
              edgeYt = convolve(pt.luminance, k.gauss, k.edge);
  const Plane ptXr = convolve(pr.luminance, k.point, k.gauss),
              ptYr = convolve(pr.luminance, k.gauss, k.point);
  const Plane ptXt = convolve(pt.luminance, k.point, k.gauss),
              ptYt = convolve(pt.luminance, k.gauss, k.point);

  const float cmax = maxColorDistance();
  const float knee = kPc * cmax;
  std::vector<float> out(n);
  for (std::size_t i = 0; i < n; ++i) {
    // Colour difference, compressed with exponent qc and remapped: [0, pc*cmax) -> [0, pt),
    // [pc*cmax, cmax] -> [pt, 1].
    float ec = std::pow(hyab(pr.lab[i], pt.lab[i]), kQc);
    ec = ec < knee ? ec * kPt / knee : kPt + (ec - knee) / (cmax - knee) * (1.0f - kPt);
    ec = std::min(ec, 1.0f);
    // Feature difference: larger of the edge and point magnitude changes, over sqrt(2), to qf.
    const float edge =
        std::abs(std::hypot(edgeXr.v[i], edgeYr.v[i]) - std::hypot(edgeXt.v[i], edgeYt.v[i]));
    const float point =
        std::abs(std::hypot(ptXr.v[i], ptYr.v[i]) - std::hypot(ptXt.v[i], ptYt.v[i]));
    const float ef =
        std::min(1.0f, std::pow(std::max(edge, point) / std::numbers::sqrt2_v<float>, kQf));
    // Features amplify the colour error: E = Ec^(1 - Ef).
    out[i] = std::clamp(std::pow(ec, 1.0f - ef), 0.0f, 1.0f);
  }
  return out;
}

// ACES filmic fit (Narkowicz 2016) with its 0.6 pre-exposure folded into the
// coefficients: tm(x) = (k0 x^2 + k1 x + k2) / (k3 x^2 + k4 x + k5).
constexpr std::array<double, 6> kAces{0.6 * 0.6 * 2.51, 0.6 * 0.03, 0.0,
                                      0.6 * 0.6 * 2.43, 0.6 * 0.59, 0.14};

float toneMap(double x) {
  const double v = std::max(0.0, x);  // NaN -> 0
  // Above 1 the fit is evaluated in 1 / v, so that a bright pixel at a long exposure
  // (3e38 x 2^147) reaches the fit's limit instead of inf / inf.
  const double r = v <= 1.0 ? (kAces[0] * v * v + kAces[1] * v + kAces[2]) / (kAces[3] * v * v + kAces[4] * v + kAces[5])
                            : (kAces[0] + (kAces[1] + kAces[2] / v) / v) / (kAces[3] + (kAces[4] + kAces[5] / v) / v);
  return static_cast<float>(std::clamp(r, 0.0, 1.0));
}

/// The input x with tm(x) = t (positive root of the quadratic).
double inverseToneMap(double t) {
  const double c0 = (kAces[1] - kAces[4] * t) / (kAces[0] - kAces[3] * t);
  const double c1 = (kAces[2] - kAces[5] * t) / (kAces[0] - kAces[3] * t);
  return -0.5 * c0 + std::sqrt(0.25 * c0 * c0 - c1);
}

}  // namespace

std::vector<float> ldrFlip(const std::vector<float>& referenceSrgb,
                           const std::vector<float>& testSrgb, int width, int height,
                           double pixelsPerDegree) {
  const std::size_t n = static_cast<std::size_t>(width) * height * 3;
  CT_CHECK(referenceSrgb.size() == n && testSrgb.size() == n && pixelsPerDegree > 0.0);
  std::vector<float> ref(n), test(n);
  for (std::size_t i = 0; i < n; ++i) {
    ref[i] = srgbToLinear(referenceSrgb[i]);
    test[i] = srgbToLinear(testSrgb[i]);
  }
  return flipOfLinear(ref, test, width, height, pixelsPerDegree);
}

HdrFlipResult hdrFlip(const std::vector<float>& referenceLinear,
                      const std::vector<float>& testLinear, int width, int height,
                      double pixelsPerDegree) {
  const std::size_t npix = static_cast<std::size_t>(width) * height;
  CT_CHECK(referenceLinear.size() == npix * 3 && testLinear.size() == npix * 3 &&
           pixelsPerDegree > 0.0);
  // Exposure bracket from the reference luminance: the start exposure maps the brightest
  // pixel, the stop exposure the median, to tm^-1(0.85).
  std::vector<double> lum(npix);
  double lumMax = 0.0;
  for (std::size_t i = 0; i < npix; ++i) {
    lum[i] = 0.2126 * std::max(0.0f, referenceLinear[3 * i]) +
             0.7152 * std::max(0.0f, referenceLinear[3 * i + 1]) +
             0.0722 * std::max(0.0f, referenceLinear[3 * i + 2]);
    if (std::isfinite(lum[i])) lumMax = std::max(lumMax, lum[i]);
  }
  // Median with linear interpolation between the middle order statistics.
  std::vector<double> sorted = lum;
  std::sort(sorted.begin(), sorted.end());
  const double pos = 0.5 * static_cast<double>(npix - 1);
  const std::size_t lo = static_cast<std::size_t>(pos);
  const std::size_t hi = std::min(lo + 1, npix - 1);
  double median = sorted[lo] + (pos - lo) * (sorted[hi] - sorted[lo]);
  if (!(median > 0.0)) {
    // Mostly black reference (e.g. a curve on black): use the median of lit pixels.
    auto firstLit = std::upper_bound(sorted.begin(), sorted.end(), 0.0);
    median = firstLit == sorted.end() ? lumMax : *(firstLit + (sorted.end() - firstLit) / 2);
  }
  HdrFlipResult r;
  const double x85 = inverseToneMap(0.85);
  if (lumMax > 0.0) {
    r.startExposure = std::log2(x85 / lumMax);
    r.stopExposure = std::log2(x85 / median);
  }
  // One exposure per stop, as in the paper, up to kMaxHdrFlipExposures: past that the
  // steps widen. Without the bound a float image spanning 1e-44 to 3e38 took 275 LDR-FLIPs
  // (3.4 s for 147x147 pixels in Release, minutes in the fuzz build).
  const double stops = std::ceil(r.stopExposure - r.startExposure);
  r.exposures = stops >= kMaxHdrFlipExposures ? kMaxHdrFlipExposures : std::max(2, static_cast<int>(stops));
  const double step = (r.stopExposure - r.startExposure) / (r.exposures - 1);
  r.map.assign(npix, 0.0f);
  std::vector<float> ref(npix * 3), test(npix * 3);
  for (int e = 0; e < r.exposures; ++e) {
    const double scale = std::exp2(r.startExposure + e * step);
    for (std::size_t i = 0; i < npix * 3; ++i) {
      ref[i] = toneMap(scale * referenceLinear[i]);
      test[i] = toneMap(scale * testLinear[i]);
    }
    const std::vector<float> m = flipOfLinear(ref, test, width, height, pixelsPerDegree);
    for (std::size_t i = 0; i < npix; ++i) r.map[i] = std::max(r.map[i], m[i]);
  }
  return r;
}

FlipPool poolFlip(const std::vector<float>& map, const std::vector<std::uint8_t>& include) {
  FlipPool p;
  std::vector<float> values;
  values.reserve(map.size());
  double sum = 0.0;
  for (std::size_t i = 0; i < map.size(); ++i) {
    if (!include.empty() && !include[i]) continue;
    values.push_back(map[i]);
    sum += map[i];
    if (map[i] > p.max) {
      p.max = map[i];
      p.maxIndex = static_cast<int>(i);
    }
  }
  if (values.empty()) return p;
  p.mean = sum / static_cast<double>(values.size());
  // Weighted median: each pixel weighs its own error, so the statistic tells at which
  // error level half of the total error lives (robust to large flawless areas).
  if (sum > 0.0) {
    std::sort(values.begin(), values.end());
    double acc = 0.0;
    for (float v : values) {
      acc += v;
      if (acc >= 0.5 * sum) {
        p.weightedMedian = v;
        break;
      }
    }
  }
  return p;
}

}  // namespace ct
