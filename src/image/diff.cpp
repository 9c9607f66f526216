// Image comparison; see diff.h and docs/diff.md.
#include "image/diff.h"

#include "image/diff_verdict.h"

#include "image/flip.h"
#include "image/noise_aware.h"
#include "image/pixel_classes.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <set>
#include <sstream>

namespace ct {

namespace {

std::string joinNames(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) {
    if (!s.empty()) s += ',';
    s += n;
  }
  return s.empty() ? "(none)" : s;
}

std::string lastComponent(const std::string& name) {
  const auto dot = name.rfind('.');
  return dot == std::string::npos ? name : name.substr(dot + 1);
}

bool isVarianceChannel(const std::string& name) {
  return name.rfind("variance.", 0) == 0 || name.find(".variance.") != std::string::npos;
}

/// Colour-like channels, where negative or infinite values are bugs: R, G, B, A of
/// any layer ("albedo.R"), a plain luminance "Y" (not "N.Y"), and variance channels.
bool isColorChannel(const std::string& name) {
  const std::string last = lastComponent(name);
  return last == "R" || last == "G" || last == "B" || last == "A" || name == "Y" ||
         isVarianceChannel(name);
}

/// Channel names of `img` selected by the entries (exact names or layer prefixes).
std::vector<std::string> selectByEntries(const Image& img, const std::vector<std::string>& entries,
                                         const char* which) {
  std::vector<std::string> out;
  for (const std::string& e : entries) {
    bool found = false;
    for (const std::string& c : img.channels) {
      if (c == e || c.rfind(e + ".", 0) == 0) {
        if (std::find(out.begin(), out.end(), c) == out.end()) out.push_back(c);
        found = true;
      }
    }
    if (!found) {
      throw ImageMismatchError(std::string("--channels: image ") + which +
                               " has no channel or layer '" + e + "' (it has " +
                               joinNames(img.channels) + ")");
    }
  }
  return out;
}

/// Index of a name in the other image, or a mismatch error.
int requireChannel(const Image& img, const std::string& name, const char* which) {
  const int i = img.channelIndex(name);
  if (i < 0) {
    throw ImageMismatchError(std::string("channel '") + name + "' is missing from image " + which +
                             " (it has " + joinNames(img.channels) + ")");
  }
  return i;
}

/// The channels compared, partitioned by role.
struct ChannelPlan {
  std::vector<std::string> value, id, variance;
};

ChannelPlan planChannels(const Image& a, const Image& b, const DiffOptions& opt) {
  std::vector<std::string> names;
  if (!opt.channels.empty()) {
    names = selectByEntries(a, opt.channels, "A");
    // Variance channels of selected colour channels come along for the noise test.
    const std::vector<std::string> selected = names;
    for (const std::string& n : selected) {
      const std::string v = "variance." + n;
      if (a.channelIndex(v) >= 0 && b.channelIndex(v) >= 0 &&
          std::find(names.begin(), names.end(), v) == names.end())
        names.push_back(v);
    }
    for (const std::string& n : names) requireChannel(b, n, "B");
  } else {
    std::vector<std::string> onlyA, onlyB;
    for (const std::string& c : a.channels)
      if (b.channelIndex(c) < 0) onlyA.push_back(c);
    for (const std::string& c : b.channels)
      if (a.channelIndex(c) < 0) onlyB.push_back(c);
    if (!onlyA.empty() || !onlyB.empty()) {
      throw ImageMismatchError("channels differ: only in A: " + joinNames(onlyA) + "; only in B: " +
                               joinNames(onlyB) + " (use --channels to compare a common subset)");
    }
    names = a.channels;
  }
  std::set<std::string> explicitIds(opt.idChannels.begin(), opt.idChannels.end());
  for (const std::string& id : explicitIds) {
    requireChannel(a, id, "A");
    requireChannel(b, id, "B");
  }
  ChannelPlan plan;
  for (const std::string& n : names) {
    const bool id =
        !opt.noIdChannels && (explicitIds.empty() ? isIdLikeChannel(n) : explicitIds.count(n) > 0);
    if (id)
      plan.id.push_back(n);
    else if (isVarianceChannel(n))
      plan.variance.push_back(n);
    else
      plan.value.push_back(n);
  }
  // Explicit ID channels outside --channels are still compared exactly.
  for (const std::string& id : explicitIds)
    if (std::find(plan.id.begin(), plan.id.end(), id) == plan.id.end()) plan.id.push_back(id);
  if (plan.value.empty() && plan.id.empty())
    throw ImageMismatchError("no channels left to compare");
  return plan;
}

void record(std::vector<PixelValue>& where, int limit, int x, int y, const std::string& ch, float a,
            float b) {
  if (static_cast<int>(where.size()) < limit) where.push_back({x, y, ch, a, b});
}

/// NaN/Inf/negative census of one image over its compared channels.
ValueHealth healthOf(const Image& img, const Image& other, bool isA,
                     const std::vector<std::string>& names,
                     const std::vector<std::uint8_t>& include, int limit) {
  ValueHealth h;
  std::vector<int> idx, otherIdx;
  std::vector<bool> colorLike;
  for (const std::string& n : names) {
    idx.push_back(img.channelIndex(n));
    otherIdx.push_back(other.channelIndex(n));
    colorLike.push_back(isColorChannel(n));
  }
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      if (!include.empty() && !include[static_cast<std::size_t>(y) * img.width + x]) continue;
      for (std::size_t c = 0; c < names.size(); ++c) {
        const float v = img.at(x, y, idx[c]);
        const float o = other.at(x, y, otherIdx[c]);
        const float va = isA ? v : o, vb = isA ? o : v;
        if (std::isnan(v)) {
          ++h.nanCount;
          record(h.nanWhere, limit, x, y, names[c], va, vb);
        } else if (std::isinf(v) && !colorLike[c]) {
          ++h.infAovCount;  // e.g. the depth of a miss: legitimate, compared for equality
        } else if (std::isinf(v)) {
          ++h.infCount;
          record(h.infWhere, limit, x, y, names[c], va, vb);
        } else if (v < 0.0f && colorLike[c]) {
          ++h.negativeCount;
          record(h.negativeWhere, limit, x, y, names[c], va, vb);
        }
      }
    }
  }
  return h;
}

/// Chooses the coverage source: explicit channel, else alpha, else the first ID channel.
std::optional<CoverageSource> coverageSource(const Image& a, const Image& b,
                                             const ChannelPlan& plan, const DiffOptions& opt,
                                             std::string& name) {
  CoverageSource s;
  s.backgroundId = opt.backgroundId;
  if (!opt.coverageChannel.empty()) {
    name = opt.coverageChannel;
    s.channelA = requireChannel(a, name, "A");
    s.channelB = requireChannel(b, name, "B");
    s.isId =
        isIdLikeChannel(name) || std::find(plan.id.begin(), plan.id.end(), name) != plan.id.end();
    return s;
  }
  // Alpha tells coverage unless the film is opaque (A = 1 everywhere in both images).
  const int alphaA = a.channelIndex("A"), alphaB = b.channelIndex("A");
  bool alphaInformative = alphaA >= 0 && alphaB >= 0;
  if (alphaInformative && !plan.id.empty()) {
    alphaInformative = false;
    for (int y = 0; y < a.height && !alphaInformative; ++y)
      for (int x = 0; x < a.width && !alphaInformative; ++x)
        alphaInformative = a.at(x, y, alphaA) != 1.0f || b.at(x, y, alphaB) != 1.0f;
  }
  if (alphaInformative) {
    name = "A";
    s.channelA = a.channelIndex("A");
    s.channelB = b.channelIndex("A");
    return s;
  }
  if (!plan.id.empty()) {
    name = plan.id.front();
    s.channelA = a.channelIndex(name);
    s.channelB = b.channelIndex(name);
    s.isId = true;
    return s;
  }
  return std::nullopt;
}

/// Interleaved RGB of the named channels, non-finite values replaced by 0 (FLIP input).
std::vector<float> rgbOf(const Image& img) {
  const int r = img.channelIndex("R"), g = img.channelIndex("G"), b = img.channelIndex("B");
  const std::size_t n = static_cast<std::size_t>(img.width) * img.height;
  std::vector<float> out(n * 3);
  for (std::size_t i = 0; i < n; ++i) {
    const float* p = &img.pixels[i * img.channels.size()];
    const float v[3] = {p[r], p[g], p[b]};
    for (int k = 0; k < 3; ++k) out[3 * i + k] = std::isfinite(v[k]) ? v[k] : 0.0f;
  }
  return out;
}

}  // namespace

bool isIdLikeChannel(const std::string& name) {
  // Tokens split at non-alphanumerics and at lower->upper case changes ("curveId").
  std::vector<std::string> tokens;
  std::string cur;
  for (std::size_t i = 0; i < name.size(); ++i) {
    const unsigned char ch = static_cast<unsigned char>(name[i]);
    if (!std::isalnum(ch)) {
      if (!cur.empty()) tokens.push_back(cur);
      cur.clear();
      continue;
    }
    if (std::isupper(ch) && i > 0 && std::islower(static_cast<unsigned char>(name[i - 1]))) {
      tokens.push_back(cur);
      cur.clear();
    }
    cur.push_back(static_cast<char>(std::tolower(ch)));
  }
  if (!cur.empty()) tokens.push_back(cur);
  return std::find(tokens.begin(), tokens.end(), "id") != tokens.end();
}

std::string metricName(DiffMetric metric) {
  switch (metric) {
    case DiffMetric::Auto:
      return "auto";
    case DiffMetric::Pixels:
      return "pixels";
    case DiffMetric::Mean:
      return "mean";
    case DiffMetric::Rmse:
      return "rmse";
    case DiffMetric::Psnr:
      return "psnr";
    case DiffMetric::Max:
      return "max";
    case DiffMetric::Flip:
      return "flip";
    case DiffMetric::Noise:
      return "noise";
  }
  return "?";
}

std::string verdictName(Verdict verdict) {
  switch (verdict) {
    case Verdict::Pass:
      return "PASS";
    case Verdict::Warn:
      return "WARNING";
    case Verdict::Fail:
      return "FAILURE";
  }
  return "?";
}

DiffResult diffImages(const Image& aIn, const Image& bIn, const DiffOptions& opt) {
  DiffResult r;
  // --- resolution ---------------------------------------------------------------
  Image b = bIn;
  if (aIn.width != bIn.width || aIn.height != bIn.height) {
    if (!opt.resize) {
      throw ImageMismatchError("resolution differs: A is " + std::to_string(aIn.width) + "x" +
                               std::to_string(aIn.height) + ", B is " + std::to_string(bIn.width) +
                               "x" + std::to_string(bIn.height) + " (use --resize to resample B)");
    }
    b = resizeImage(bIn, aIn.width, aIn.height);
    r.resized = true;
  }
  Image a = aIn;
  // --- channels -----------------------------------------------------------------
  const ChannelPlan plan = planChannels(a, b, opt);
  r.channels = plan.value;
  r.idChannels = plan.id;
  r.auxChannels = plan.variance;

  // --- region: crop, then mask --------------------------------------------------
  std::vector<std::uint8_t> include;
  if (opt.mask) {
    const Image& m = *opt.mask;
    if (m.width != a.width || m.height != a.height) {
      throw ImageMismatchError("mask is " + std::to_string(m.width) + "x" +
                               std::to_string(m.height) + ", images are " +
                               std::to_string(a.width) + "x" + std::to_string(a.height));
    }
    include.resize(static_cast<std::size_t>(a.width) * a.height);
    for (int y = 0; y < a.height; ++y)
      for (int x = 0; x < a.width; ++x)
        include[static_cast<std::size_t>(y) * a.width + x] = m.at(x, y, 0) > 0.5f;
  }
  if (opt.crop) {
    const PixelRect& c = *opt.crop;
    if (c.x < 0 || c.y < 0 || c.width <= 0 || c.height <= 0 || c.x + c.width > a.width ||
        c.y + c.height > a.height) {
      throw ImageMismatchError("--crop " + std::to_string(c.x) + "," + std::to_string(c.y) + "," +
                               std::to_string(c.width) + "," + std::to_string(c.height) +
                               " is not inside the " + std::to_string(a.width) + "x" +
                               std::to_string(a.height) + " image");
    }
    a = cropImage(a, c);
    b = cropImage(b, c);
    if (!include.empty()) {
      std::vector<std::uint8_t> cropped(static_cast<std::size_t>(c.width) * c.height);
      for (int y = 0; y < c.height; ++y)
        for (int x = 0; x < c.width; ++x)
          cropped[static_cast<std::size_t>(y) * c.width + x] =
              include[static_cast<std::size_t>(y + c.y) * aIn.width + x + c.x];
      include = std::move(cropped);
    }
  }
  const int w = a.width, h = a.height;
  const std::size_t npix = static_cast<std::size_t>(w) * h;
  r.width = w;
  r.height = h;
  r.pixels = include.empty() ? static_cast<std::int64_t>(npix)
                             : std::count(include.begin(), include.end(), 1);
  const auto included = [&](std::size_t i) { return include.empty() || include[i] != 0; };

  // --- value health ---------------------------------------------------------------
  std::vector<std::string> all = plan.value;
  all.insert(all.end(), plan.id.begin(), plan.id.end());
  all.insert(all.end(), plan.variance.begin(), plan.variance.end());
  r.healthA = healthOf(a, b, true, all, include, opt.maxListed);
  r.healthB = healthOf(b, a, false, all, include, opt.maxListed);

  // --- pixel classes ------------------------------------------------------------------
  std::vector<std::uint8_t> classes;
  std::string covName;
  if (const auto src = coverageSource(a, b, plan, opt, covName)) {
    PixelClassification pc = classifyPixels(a, b, *src, include);
    classes = std::move(pc.classes);
    r.hitToMiss = pc.hitToMiss;
    r.missToHit = pc.missToHit;
    r.classesAvailable = true;
    r.coverageSource = covName;
  } else if (opt.edge.fail || opt.edge.warn || opt.interior.fail || opt.interior.warn ||
             opt.background.fail || opt.background.warn || opt.coverageFail) {
    throw ImageMismatchError(
        "per-class tolerances need a coverage source: no 'A' or ID channel in both images "
        "(name one with --coverage-channel)");
  }
  const ClassTolerance* tol[3] = {&opt.background, &opt.edge, &opt.interior};
  float failT[3], warnT[3];
  for (int k = 0; k < 3; ++k) {
    failT[k] = tol[k]->fail.value_or(opt.failThreshold);
    warnT[k] = tol[k]->warn.value_or(opt.warnThreshold);
  }
  if (r.classesAvailable) {
    const char* names[3] = {"background", "edge", "interior"};
    for (int k = 0; k < 3; ++k) {
      ClassStats cs;
      cs.name = names[k];
      cs.failThreshold = failT[k];
      cs.warnThreshold = warnT[k];
      r.classes.push_back(cs);
    }
  }

  // --- error statistics (idiff's definitions) --------------------------------------
  const std::size_t nv = plan.value.size();
  std::vector<int> va(nv), vb(nv), ia, ib;
  std::vector<bool> colorValue(nv);
  for (std::size_t c = 0; c < nv; ++c) colorValue[c] = isColorChannel(plan.value[c]);
  for (std::size_t c = 0; c < nv; ++c) {
    va[c] = a.channelIndex(plan.value[c]);
    vb[c] = b.channelIndex(plan.value[c]);
  }
  for (const std::string& n : plan.id) {
    ia.push_back(a.channelIndex(n));
    ib.push_back(b.channelIndex(n));
  }
  r.absDiff.assign(npix * nv, 0.0f);
  r.maxAbsMap.assign(npix, 0.0f);
  r.classMap.assign(npix, static_cast<std::uint8_t>(PixelClass::Excluded));
  r.comparedMap.assign(npix, 0);
  double sum = 0.0, sum2 = 0.0, peak = 1.0;
  std::int64_t structuralPixels = 0;  // pixels failing through an ID or non-finite AOV change
  std::int64_t nvals = 0;
  std::vector<double> classSum(3, 0.0);
  std::vector<std::int64_t> classVals(3, 0);
  for (int y = 0; y < h; ++y) {
    double rowSum = 0.0,
           rowSum2 = 0.0;  // per-row partial sums limit cancellation, as idiff's batches
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      if (!included(i)) continue;
      r.comparedMap[i] = 1;
      const int cls = classes.empty() ? -1 : classes[i];
      r.classMap[i] =
          classes.empty() ? static_cast<std::uint8_t>(PixelClass::Excluded) : classes[i];
      const float fT = cls >= 0 ? failT[cls] : opt.failThreshold;
      const float wT = cls >= 0 ? warnT[cls] : opt.warnThreshold;
      bool warned = false, failed = false, nonFinite = false, structural = false;
      float pixMax = 0.0f;
      for (std::size_t c = 0; c < nv; ++c) {
        const float av = a.at(x, y, va[c]), bv = b.at(x, y, vb[c]);
        if (!std::isfinite(av) || !std::isfinite(bv)) {
          // Kept out of the sums. Equal non-finite values (Z = inf on a miss in both)
          // match; a change in a colour channel is judged by the health census, a change
          // in an AOV (depth hit -> miss) fails the pixel.
          const bool same = av == bv || (std::isnan(av) && std::isnan(bv));
          if (same) continue;
          nonFinite = true;
          r.absDiff[i * nv + c] = std::numeric_limits<float>::quiet_NaN();
          if (!colorValue[c]) {
            warned = failed = structural = true;
            ++r.nonFiniteChanges;
          }
          continue;
        }
        peak =
            std::max({peak, static_cast<double>(std::abs(av)), static_cast<double>(std::abs(bv))});
        const double f = std::abs(static_cast<double>(av) - static_cast<double>(bv));
        rowSum += f;
        rowSum2 += f * f;
        ++nvals;
        r.absDiff[i * nv + c] = static_cast<float>(f);
        pixMax = std::max(pixMax, static_cast<float>(f));
        if (!(f <= r.maxError)) {  // strictly larger: the first maximum in scan order wins
          r.maxError = f;
          r.maxX = x;
          r.maxY = y;
          r.maxChannel = plan.value[c];
          r.maxA = av;
          r.maxB = bv;
        }
        if (f > wT) warned = true;
        if (f > fT) failed = true;
        if (cls >= 0) {
          classSum[cls] += f;
          ++classVals[cls];
          r.classes[cls].maxError = std::max(r.classes[cls].maxError, f);
        }
      }
      bool idChanged = false;
      for (std::size_t k = 0; k < ia.size(); ++k) {
        const float av = a.at(x, y, ia[k]), bv = b.at(x, y, ib[k]);
        const bool same = av == bv || (std::isnan(av) && std::isnan(bv));
        if (!same) {
          idChanged = true;
          record(r.idMismatchWhere, opt.maxListed, x, y, plan.id[k], av, bv);
        }
      }
      if (idChanged) {
        ++r.idMismatchPixels;
        warned = failed = structural = true;
      }
      if (structural) ++structuralPixels;
      r.maxAbsMap[i] = nonFinite ? std::numeric_limits<float>::quiet_NaN() : pixMax;
      if (warned) ++r.warnPixels;
      if (failed) ++r.failPixels;
      if (cls >= 0) {
        ++r.classes[cls].pixels;
        if (warned) ++r.classes[cls].warnPixels;
        if (failed) ++r.classes[cls].failPixels;
      }
    }
    sum += rowSum;
    sum2 += rowSum2;
  }
  if (nvals > 0) {
    r.meanError = sum / static_cast<double>(nvals);
    r.rmsError = std::sqrt(sum2 / static_cast<double>(nvals));
  }
  r.psnr = r.rmsError > 0.0 ? 20.0 * std::log10(peak / r.rmsError)
                            : std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3 && r.classesAvailable; ++k)
    r.classes[k].meanError =
        classVals[k] > 0 ? classSum[k] / static_cast<double>(classVals[k]) : 0.0;
  const double denom = r.pixels > 0 ? static_cast<double>(r.pixels) : 1.0;
  r.warnPercent = 100.0 * static_cast<double>(r.warnPixels) / denom;
  r.failPercent = 100.0 * static_cast<double>(r.failPixels) / denom;

  // --- FLIP ---------------------------------------------------------------------------
  r.flip.pixelsPerDegree = opt.pixelsPerDegree;
  const bool hasRgb = std::find(plan.value.begin(), plan.value.end(), "R") != plan.value.end() &&
                      std::find(plan.value.begin(), plan.value.end(), "G") != plan.value.end() &&
                      std::find(plan.value.begin(), plan.value.end(), "B") != plan.value.end();
  if (opt.flip == FlipMode::Off) {
    r.flip.skippedReason = "disabled (--flip off)";
  } else if (!hasRgb) {
    r.flip.skippedReason = "needs R, G and B channels";
  } else {
    r.flip.hdr = opt.flip == FlipMode::Hdr || (opt.flip == FlipMode::Auto && opt.hdrInput);
    const std::vector<float> ra = rgbOf(a), rb = rgbOf(b);
    if (r.flip.hdr) {
      HdrFlipResult hf = hdrFlip(ra, rb, w, h, opt.pixelsPerDegree);
      r.flipMap = std::move(hf.map);
      r.flip.exposures = hf.exposures;
      r.flip.startExposure = hf.startExposure;
      r.flip.stopExposure = hf.stopExposure;
    } else {
      r.flipMap = ldrFlip(ra, rb, w, h, opt.pixelsPerDegree);
    }
    const FlipPool pool = poolFlip(r.flipMap, include);
    r.flip.computed = true;
    r.flip.mean = pool.mean;
    r.flip.weightedMedian = pool.weightedMedian;
    r.flip.max = pool.max;
    r.flip.maxX = pool.maxIndex % w;
    r.flip.maxY = pool.maxIndex / w;
  }

  // --- noise-aware test -------------------------------------------------------------
  std::vector<NoiseChannel> noiseChannels;
  for (const std::string& n : plan.value) {
    const std::string v = "variance." + n;
    if (std::find(plan.variance.begin(), plan.variance.end(), v) != plan.variance.end())
      noiseChannels.push_back(
          {n, a.channelIndex(n), b.channelIndex(n), a.channelIndex(v), b.channelIndex(v)});
  }
  r.noise = noiseAwareTest(a, b, noiseChannels, include, opt, r.noiseZMap);
  if (!r.noise.active) r.noiseZMap.clear();

  r.structuralFailPixels = structuralPixels;
  decideVerdict(r, opt);
  return r;
}

}  // namespace ct
