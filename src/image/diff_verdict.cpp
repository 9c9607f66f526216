// The verdict of a comparison; see diff_verdict.h and docs/diff.md.
#include "image/diff_verdict.h"

#include <sstream>

namespace ct {

namespace {

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string joinNames(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) {
    if (!s.empty()) s += ',';
    s += n;
  }
  return s.empty() ? "(none)" : s;
}

std::string listPixels(const std::vector<PixelValue>& where, std::int64_t total) {
  std::string s;
  for (const PixelValue& p : where) {
    if (!s.empty()) s += ' ';
    std::ostringstream o;
    o << "(" << p.x << ", " << p.y << ", " << p.channel << ")";
    s += o.str();
  }
  if (total > static_cast<std::int64_t>(where.size())) s += " ...";
  return s;
}

}  // namespace

void decideVerdict(DiffResult& r, const DiffOptions& opt) {
  DiffMetric metric = opt.metric;
  if (metric == DiffMetric::Auto) metric = r.noise.active ? DiffMetric::Noise : DiffMetric::Pixels;
  r.metricUsed = metric;
  if (metric == DiffMetric::Flip && !r.flip.computed)
    throw ImageMismatchError("--metric flip: FLIP was not computed: " + r.flip.skippedReason);
  if (metric == DiffMetric::Noise && !r.noise.active)
    throw ImageMismatchError(
        "--metric noise needs variance.<channel> in both images (e.g. variance.R)");

  auto& fails = r.failReasons;
  auto& warns = r.warnReasons;
  const double allowedFail = opt.failPercent / 100.0 * static_cast<double>(r.pixels);
  const double allowedWarn = opt.warnPercent / 100.0 * static_cast<double>(r.pixels);
  const auto gate = [&](const std::string& what, double value, bool higherIsWorse) {
    const bool failHit = higherIsWorse ? value > opt.failThreshold : value < opt.failThreshold;
    const bool warnHit = higherIsWorse ? value > opt.warnThreshold : value < opt.warnThreshold;
    const std::string rel = higherIsWorse ? " > " : " < ";
    if (failHit)
      fails.push_back(what + " " + fmt(value) + rel + fmt(opt.failThreshold) + " (--fail)");
    else if (warnHit)
      warns.push_back(what + " " + fmt(value) + rel + fmt(opt.warnThreshold) + " (--warn)");
  };
  switch (metric) {
    case DiffMetric::Pixels:
    case DiffMetric::Auto:
      if (static_cast<double>(r.failPixels) > allowedFail)
        fails.push_back(std::to_string(r.failPixels) + " pixels (" + fmt(r.failPercent) +
                        "%) over " + fmt(opt.failThreshold) + ", allowed " + fmt(opt.failPercent) +
                        "%");
      if (static_cast<double>(r.warnPixels) > allowedWarn)
        warns.push_back(std::to_string(r.warnPixels) + " pixels (" + fmt(r.warnPercent) +
                        "%) over " + fmt(opt.warnThreshold) + ", allowed " + fmt(opt.warnPercent) +
                        "%");
      break;
    case DiffMetric::Mean:
      gate("mean error", r.meanError, true);
      break;
    case DiffMetric::Rmse:
      gate("RMS error", r.rmsError, true);
      break;
    case DiffMetric::Psnr:
      gate("PSNR", r.psnr, false);
      break;
    case DiffMetric::Max:
      gate("max error", r.maxError, true);
      break;
    case DiffMetric::Flip:
      gate("mean FLIP", r.flip.mean, true);
      break;
    case DiffMetric::Noise:
      if (r.noise.rejected)
        fails.push_back("noise-aware test rejects equal means: p = " + fmt(r.noise.combinedPValue) +
                        " < alpha = " + fmt(r.noise.alpha));
      else if (r.noise.combinedPValue < 10.0 * r.noise.alpha)
        warns.push_back("noise-aware test is borderline: p = " + fmt(r.noise.combinedPValue) +
                        " < 10 alpha");
      break;
  }
  // ID and AOV-finiteness changes count as failing pixels in the pixel metric; for the
  // others they gate here.
  if (metric != DiffMetric::Pixels && r.structuralFailPixels > 0 &&
      static_cast<double>(r.structuralFailPixels) > allowedFail)
    fails.push_back(std::to_string(r.structuralFailPixels) + " pixels with a different ID (" +
                    joinNames(r.idChannels) + ") or an AOV value finite in one image only");
  if (r.maxError > opt.hardFail)
    fails.push_back("max error " + fmt(r.maxError) + " > " + fmt(opt.hardFail) + " (--hardfail)");
  else if (r.maxError > opt.hardWarn)
    warns.push_back("max error " + fmt(r.maxError) + " > " + fmt(opt.hardWarn) + " (--hardwarn)");
  if (opt.coverageFail && r.hitToMiss + r.missToHit > *opt.coverageFail)
    fails.push_back(std::to_string(r.hitToMiss + r.missToHit) +
                    " pixels changed coverage, allowed " + std::to_string(*opt.coverageFail) +
                    " (--coverage-fail)");
  for (const auto* hp : {&r.healthA, &r.healthB}) {
    const char* which = hp == &r.healthA ? "A" : "B";
    if (hp->nanCount + hp->infCount > 0) {
      std::string msg = std::string("image ") + which + " has";
      if (hp->nanCount)
        msg.append(" ")
            .append(std::to_string(hp->nanCount))
            .append(" NaN at ")
            .append(listPixels(hp->nanWhere, hp->nanCount));
      if (hp->nanCount && hp->infCount) msg.append(" and");
      if (hp->infCount)
        msg.append(" ")
            .append(std::to_string(hp->infCount))
            .append(" Inf at ")
            .append(listPixels(hp->infWhere, hp->infCount));
      (opt.allowNonFinite ? warns : fails)
          .push_back(msg + (opt.allowNonFinite ? " (allowed)" : ""));
    }
    if (hp->negativeCount > 0) {
      std::string msg = std::string("image ") + which + " has " +
                        std::to_string(hp->negativeCount) + " negative colour/variance values at " +
                        listPixels(hp->negativeWhere, hp->negativeCount);
      (opt.allowNegative ? warns : fails).push_back(msg + (opt.allowNegative ? " (allowed)" : ""));
    }
  }
  r.verdict = !fails.empty() ? Verdict::Fail : !warns.empty() ? Verdict::Warn : Verdict::Pass;
}

}  // namespace ct
