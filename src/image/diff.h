#pragma once
// Image comparison for `curvetrace diff`: idiff-compatible error statistics,
// NaN/Inf/negative detection, exact ID channels, coverage classes, a noise-aware
// two-sample test and FLIP. The verdict and its exit code follow OIIO's idiff
// (0 pass, 1 warning, 2 failure); 3 (mismatch) and 4 (file error) are raised as
// ImageMismatchError and ImageError. See docs/diff.md for every definition.

#include "image/image_io.h"
#include "image/image_ops.h"

#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace ct {

/// Resolution or channels differ in a way the options do not resolve (exit 3).
class ImageMismatchError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Which statistic gates the verdict (`--metric`).
enum class DiffMetric { Auto, Pixels, Mean, Rmse, Psnr, Max, Flip, Noise };

/// Which FLIP variant to run (`--flip`).
enum class FlipMode { Auto, Ldr, Hdr, Off };

/// Outcome of a comparison; the values are the process exit codes.
enum class Verdict { Pass = 0, Warn = 1, Fail = 2 };

/// Per-class tolerances; unset values fall back to the global --fail/--warn.
struct ClassTolerance {
  std::optional<float> fail;
  std::optional<float> warn;
};

/// Everything `curvetrace diff` can be told.
struct DiffOptions {
  // Thresholds, with idiff's meaning and defaults.
  float failThreshold = 1e-6f;  ///< --fail: a value differing by more fails its pixel
  float failPercent = 0.0f;     ///< --failpercent: allowed percentage of failing pixels
  float hardFail =
      std::numeric_limits<float>::infinity();  ///< --hardfail: fail if max error exceeds it
  float warnThreshold = 1e-6f;                 ///< --warn
  float warnPercent = 0.0f;                    ///< --warnpercent
  float hardWarn = std::numeric_limits<float>::infinity();  ///< --hardwarn
  DiffMetric metric = DiffMetric::Auto;                     ///< --metric

  bool allowNonFinite = false;  ///< --allow-nonfinite: NaN/Inf values do not fail the comparison
  bool allowNegative = false;   ///< --allow-negative: negative colour/variance values do not fail
  int maxListed = 10;           ///< how many offending pixel locations to list

  std::vector<std::string>
      channels;         ///< --channels: names or layer prefixes to compare (empty: all)
  bool resize = false;  ///< --resize: resample B to A's resolution
  std::vector<std::string>
      idChannels;             ///< --id-channels: explicit ID channels (empty: detect by name)
  bool noIdChannels = false;  ///< --id-channels none

  std::optional<PixelRect> crop;  ///< --crop x,y,w,h
  std::optional<Image> mask;      ///< --mask: pixels whose first channel > 0.5 are compared

  std::string coverageChannel;  ///< --coverage-channel (empty: "A", else the first ID channel)
  float backgroundId = -1.0f;   ///< --background-id: ID value of pixels that hit nothing
  ClassTolerance edge;          ///< --edge-fail/--edge-warn
  ClassTolerance interior;      ///< --interior-fail/--interior-warn
  ClassTolerance background;    ///< --background-fail/--background-warn
  std::optional<std::int64_t>
      coverageFail;  ///< --coverage-fail N: fail if more pixels change coverage

  double noiseAlpha = 1e-3;         ///< --noise-alpha: false-positive rate of the whole noise test
  double noisePerTestAlpha = 0.05;  ///< level of each per-value test counted by the binomial test
  double noiseSamplesA = 0.0;  ///< samples per pixel behind A's variance (0: unknown, normal test)
  double noiseSamplesB = 0.0;  ///< samples per pixel behind B's variance

  FlipMode flip = FlipMode::Auto;  ///< --flip
  bool hdrInput = false;           ///< for FlipMode::Auto: inputs are scene-referred (EXR)
  double pixelsPerDegree = 67.0;   ///< --ppd
};

/// One offending value, for listings.
struct PixelValue {
  int x = 0;
  int y = 0;
  std::string channel;
  float a = 0.0f;
  float b = 0.0f;
};

/// NaN / Inf / negative counts of one image (over compared pixels, all matched channels).
/// NaN anywhere, and Inf or negative values in colour-like channels (R, G, B, A of any
/// layer, Y, variance.*) are bugs; Inf in other AOVs (depth of a miss) is legitimate.
struct ValueHealth {
  std::int64_t nanCount = 0;
  std::int64_t infCount = 0;       ///< Inf in colour/variance channels (fails)
  std::int64_t infAovCount = 0;    ///< Inf in other channels, e.g. Z of a miss (does not fail)
  std::int64_t negativeCount = 0;  ///< colour (R,G,B,A,Y) and variance channels only
  std::vector<PixelValue> nanWhere;
  std::vector<PixelValue> infWhere;
  std::vector<PixelValue> negativeWhere;
};

/// Statistics of one pixel class (edge/interior/background).
struct ClassStats {
  std::string name;
  std::int64_t pixels = 0;
  std::int64_t warnPixels = 0;
  std::int64_t failPixels = 0;
  double meanError = 0.0;  ///< mean absolute error over the class's values
  double maxError = 0.0;
  float failThreshold = 0.0f;
  float warnThreshold = 0.0f;
};

/// FLIP summary.
struct FlipStats {
  bool computed = false;
  std::string skippedReason;
  bool hdr = false;
  double pixelsPerDegree = 67.0;
  double mean = 0.0;
  double weightedMedian = 0.0;
  double max = 0.0;
  int maxX = 0;
  int maxY = 0;
  int exposures = 0;           ///< HDR-FLIP only
  double startExposure = 0.0;  ///< HDR-FLIP only, stops
  double stopExposure = 0.0;   ///< HDR-FLIP only, stops
};

/// Noise-aware two-sample test summary.
struct NoiseStats {
  bool active = false;
  std::vector<std::string> channels;   ///< colour channels that had variance.<name> in both images
  double alpha = 0.0;                  ///< stated false-positive rate of the whole test
  std::int64_t tests = 0;              ///< values tested
  std::int64_t certainRejections = 0;  ///< values that differ where both variances are 0
  bool halfQuantization = false;       ///< half-float rounding added to the variances
  double maxAbsZ = 0.0;
  int maxX = 0;
  int maxY = 0;
  std::string maxChannel;
  double extremePValue = 1.0;  ///< Bonferroni-corrected p of the most extreme value
  double perTestAlpha = 0.05;
  std::int64_t rejections = 0;  ///< values with p < perTestAlpha
  double binomialPValue = 1.0;  ///< P(at least that many rejections | no difference)
  double meanZ = 0.0;
  double meanZPValue = 1.0;     ///< two-sided p of the mean z (a global bias)
  double combinedPValue = 1.0;  ///< 3 * min of the three p-values (union bound), at most 1
  bool rejected = false;
};

/// Everything a comparison found.
struct DiffResult {
  int width = 0;
  int height = 0;
  std::vector<std::string> channels;     ///< value channels in the error statistics
  std::vector<std::string> idChannels;   ///< compared exactly
  std::vector<std::string> auxChannels;  ///< variance channels: used by the noise test only
  bool resized = false;
  std::int64_t pixels = 0;  ///< compared pixels (after crop and mask)

  double meanError = 0.0;  ///< mean |a-b| over values (idiff "Mean error")
  double rmsError = 0.0;   ///< sqrt(mean (a-b)^2) (idiff "RMS error")
  double psnr = 0.0;       ///< 20 log10(peak / rms), peak = max(1, max |value|); +inf if equal
  double maxError = 0.0;   ///< largest |a-b|
  int maxX = 0;
  int maxY = 0;
  std::string maxChannel;
  float maxA = 0.0f;
  float maxB = 0.0f;
  std::int64_t warnPixels = 0;  ///< pixels with any value over its warn threshold (or ID change)
  std::int64_t failPixels = 0;  ///< pixels with any value over its fail threshold (or ID change)
  double warnPercent = 0.0;
  double failPercent = 0.0;

  std::int64_t idMismatchPixels = 0;
  std::int64_t nonFiniteChanges =
      0;  ///< AOV values finite in one image, not in the other (failing)
  std::int64_t structuralFailPixels = 0;  ///< pixels failing through an ID or non-finite AOV change
  std::vector<PixelValue> idMismatchWhere;

  ValueHealth healthA;
  ValueHealth healthB;

  bool classesAvailable = false;
  std::string coverageSource;
  std::vector<ClassStats> classes;  ///< edge, interior, background
  std::int64_t hitToMiss = 0;       ///< covered in A, not in B
  std::int64_t missToHit = 0;       ///< not covered in A, covered in B

  FlipStats flip;
  NoiseStats noise;

  DiffMetric metricUsed = DiffMetric::Pixels;
  Verdict verdict = Verdict::Pass;
  std::vector<std::string> failReasons;
  std::vector<std::string> warnReasons;

  // Per-pixel maps (width * height, row-major) for -o outputs.
  std::vector<float> absDiff;          ///< |a-b| per value channel, interleaved like `channels`
  std::vector<float> maxAbsMap;        ///< max over value channels; NaN where a value is not finite
  std::vector<float> flipMap;          ///< FLIP error; empty unless computed
  std::vector<float> noiseZMap;        ///< max |z| over noise channels; empty unless active
  std::vector<std::uint8_t> classMap;  ///< 0 background, 1 edge, 2 interior, 255 none/not compared
  std::vector<std::uint8_t> comparedMap;  ///< 1 where the pixel was compared (crop and mask)
};

/// Compares B (test) against A (reference). Throws ImageMismatchError when sizes or
/// channels do not match and the options do not say how to reconcile them.
DiffResult diffImages(const Image& a, const Image& b, const DiffOptions& options);

/// Name of a metric as used on the command line ("pixels", "mean", ...).
std::string metricName(DiffMetric metric);

/// Name of a verdict ("PASS", "WARNING", "FAILURE").
std::string verdictName(Verdict verdict);

/// True for channel names treated as IDs (compared exactly): a name token "id", e.g.
/// "id", "curve_id", "curveId", "objectID", "crypto.id".
bool isIdLikeChannel(const std::string& name);

}  // namespace ct
