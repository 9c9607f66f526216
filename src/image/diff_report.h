#pragma once
// Reports of a comparison: the terminal summary (idiff's lines first), JSON with
// every statistic, JUnit XML for CI, and the per-pixel outputs of `-o` (a magma heat
// map for display formats, every error map as float channels for EXR).

#include "image/diff.h"

#include <string>

namespace ct {

/// Names of the two inputs as shown in reports.
struct DiffInputs {
  std::string a;
  std::string b;
};

/// Human-readable summary; starts with idiff's lines ("  Mean error = ...").
std::string formatDiffReport(const DiffResult& result, const DiffOptions& options,
                             const DiffInputs& inputs);

/// The JSON document written by --json (every statistic and the verdict).
std::string diffJson(const DiffResult& result, const DiffOptions& options,
                     const DiffInputs& inputs);

/// The JUnit XML written by --junit: one test case, a <failure> on FAILURE.
std::string diffJUnit(const DiffResult& result, const DiffOptions& options,
                      const DiffInputs& inputs);

/// Writes text atomically (temporary file in the same folder, then rename); throws ImageError.
void writeTextFileAtomic(const std::string& path, const std::string& text);

/// Writes a -o output: .exr gets float error maps, anything else a magma heat map.
void writeDiffImage(const std::string& path, const DiffResult& result);

}  // namespace ct
