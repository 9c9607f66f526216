#pragma once
// Deterministic partition of a batch's inputs over N shards (job-array tasks).
// Inputs are sorted and de-duplicated first, so every task that receives the
// same file list computes the same partition; input k of the sorted list
// belongs to shard k mod N, which keeps the shards' sizes within one of each
// other and needs no communication between tasks.

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace ct {

/// Shard `index` of `count`, 0 <= index < count.
struct ShardSpec {
  int index = 0;
  int count = 1;
};

/// "i/N" with 0 <= i < N (0-based like SLURM_ARRAY_TASK_ID and JOB_COMPLETION_INDEX);
/// std::invalid_argument with the reason otherwise.
ShardSpec parseShardSpec(const std::string& text);

/// Reads the shard from a scheduler's environment, given a getenv-like lookup:
/// - Slurm job arrays: index (SLURM_ARRAY_TASK_ID - SLURM_ARRAY_TASK_MIN) / SLURM_ARRAY_TASK_STEP
///   (MIN 0 and STEP 1 when unset), count SLURM_ARRAY_TASK_COUNT;
/// - Kubernetes Indexed Jobs: index JOB_COMPLETION_INDEX, count CURVETRACE_SHARD_COUNT
///   (Kubernetes does not export the completion count; the manifest sets it).
/// nullopt when neither is set; std::invalid_argument naming the variable when a value is bad.
std::optional<ShardSpec> shardFromEnvironment(
    const std::function<const char*(const char*)>& lookup);

/// The inputs lexically normalised, sorted and without duplicates: the order every shard agrees on.
std::vector<std::string> canonicalInputOrder(std::vector<std::string> inputs);

/// The positions (into the canonical order of `count` inputs) that shard `shard` renders.
std::vector<std::size_t> shardPositions(std::size_t count, const ShardSpec& shard);

}  // namespace ct
