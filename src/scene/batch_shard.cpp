#include "scene/batch_shard.h"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <stdexcept>

namespace ct {

namespace {

/// A whole decimal number in [lo, hi]; what names it in the message.
long long parseWhole(const std::string& s, long long lo, long long hi, const std::string& what) {
  errno = 0;
  char* end = nullptr;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (s.empty() || *end != '\0' || errno == ERANGE || s.find_first_of(" \t+") != std::string::npos)
    throw std::invalid_argument(what + ": `" + s + "` is not a whole number");
  if (v < lo || v > hi)
    throw std::invalid_argument(what + ": " + s + " is outside [" + std::to_string(lo) + ", " +
                                std::to_string(hi) + "]");
  return v;
}

constexpr long long kMaxShards = 1'000'000;

}  // namespace

ShardSpec parseShardSpec(const std::string& text) {
  const std::size_t slash = text.find('/');
  if (slash == std::string::npos)
    throw std::invalid_argument("--shard: expected i/N (e.g. 0/4), got `" + text + "`");
  const long long count = parseWhole(text.substr(slash + 1), 1, kMaxShards, "--shard count");
  const long long index = parseWhole(text.substr(0, slash), 0, kMaxShards, "--shard index");
  if (index >= count)
    throw std::invalid_argument("--shard " + text +
                                ": the index is 0-based and must be below the count " +
                                std::to_string(count));
  return {static_cast<int>(index), static_cast<int>(count)};
}

std::optional<ShardSpec> shardFromEnvironment(
    const std::function<const char*(const char*)>& lookup) {
  auto get = [&lookup](const char* name) -> std::optional<std::string> {
    const char* v = lookup(name);
    if (v == nullptr || *v == '\0') return std::nullopt;
    return std::string(v);
  };
  if (auto id = get("SLURM_ARRAY_TASK_ID")) {
    const auto countText = get("SLURM_ARRAY_TASK_COUNT");
    if (!countText)
      throw std::invalid_argument("SLURM_ARRAY_TASK_ID is set but SLURM_ARRAY_TASK_COUNT is not");
    const long long count = parseWhole(*countText, 1, kMaxShards, "SLURM_ARRAY_TASK_COUNT");
    const long long task =
        parseWhole(*id, 0, std::numeric_limits<int>::max(), "SLURM_ARRAY_TASK_ID");
    const long long min = get("SLURM_ARRAY_TASK_MIN") ? parseWhole(*get("SLURM_ARRAY_TASK_MIN"), 0,
                                                                   task, "SLURM_ARRAY_TASK_MIN")
                                                      : 0;
    const long long step =
        get("SLURM_ARRAY_TASK_STEP")
            ? parseWhole(*get("SLURM_ARRAY_TASK_STEP"), 1, kMaxShards, "SLURM_ARRAY_TASK_STEP")
            : 1;
    if ((task - min) % step != 0)
      throw std::invalid_argument("SLURM_ARRAY_TASK_ID " + *id + " is not on the array's step " +
                                  std::to_string(step) + " from " + std::to_string(min));
    const long long index = (task - min) / step;
    if (index >= count)
      throw std::invalid_argument("SLURM_ARRAY_TASK_ID " + *id + " gives shard " +
                                  std::to_string(index) + ", but SLURM_ARRAY_TASK_COUNT is " +
                                  *countText + " (use a contiguous array such as --array=0-" +
                                  std::to_string(count - 1) + ")");
    return ShardSpec{static_cast<int>(index), static_cast<int>(count)};
  }
  if (auto index = get("JOB_COMPLETION_INDEX")) {
    const auto countText = get("CURVETRACE_SHARD_COUNT");
    if (!countText)
      throw std::invalid_argument(
          "JOB_COMPLETION_INDEX is set but CURVETRACE_SHARD_COUNT is not (set it to the Job's "
          "completions)");
    const long long count = parseWhole(*countText, 1, kMaxShards, "CURVETRACE_SHARD_COUNT");
    const long long i = parseWhole(*index, 0, count - 1, "JOB_COMPLETION_INDEX");
    return ShardSpec{static_cast<int>(i), static_cast<int>(count)};
  }
  return std::nullopt;
}

std::vector<std::string> canonicalInputOrder(std::vector<std::string> inputs) {
  // "./a.json" and "a.json" are one input.
  for (std::string& s : inputs) s = std::filesystem::path(s).lexically_normal().string();
  std::sort(inputs.begin(), inputs.end());
  inputs.erase(std::unique(inputs.begin(), inputs.end()), inputs.end());
  return inputs;
}

std::vector<std::size_t> shardPositions(std::size_t count, const ShardSpec& shard) {
  std::vector<std::size_t> out;
  for (std::size_t k = static_cast<std::size_t>(shard.index); k < count;
       k += static_cast<std::size_t>(shard.count))
    out.push_back(k);
  return out;
}

}  // namespace ct
