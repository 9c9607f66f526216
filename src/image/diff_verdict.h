#pragma once
// The verdict of a comparison: which statistic gates it (--metric), the warn and
// fail thresholds, and the checks that apply under every metric (hard limits, ID and
// AOV changes, coverage changes, NaN/Inf/negative values).

#include "image/diff.h"

namespace ct {

/// Sets r.metricUsed, r.failReasons, r.warnReasons and r.verdict from the statistics in r.
/// Throws ImageMismatchError when the requested metric was not computed.
void decideVerdict(DiffResult& r, const DiffOptions& options);

}  // namespace ct
