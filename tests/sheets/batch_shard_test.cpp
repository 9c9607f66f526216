// Sharding: every input lands in exactly one shard for any N, shards are balanced,
// and the partition does not depend on the order the inputs were given in.

#include "scene/batch_shard.h"
#include "scene/batch_manifest.h"
#include "scene/scene_parser.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <random>
#include <stdexcept>

namespace {

TEST(BatchShard, EveryPositionIsInExactlyOneShard) {
  for (std::size_t count = 0; count <= 23; ++count) {
    for (int n = 1; n <= 7; ++n) {
      std::vector<int> seen(count, 0);
      std::size_t smallest = count + 1, largest = 0;
      for (int i = 0; i < n; ++i) {
        const std::vector<std::size_t> part = ct::shardPositions(count, {i, n});
        smallest = std::min(smallest, part.size());
        largest = std::max(largest, part.size());
        for (std::size_t k : part) {
          ASSERT_LT(k, count);
          ++seen[k];
        }
      }
      for (std::size_t k = 0; k < count; ++k)
        EXPECT_EQ(seen[k], 1) << "count " << count << " n " << n << " k " << k;
      EXPECT_LE(largest - smallest, 1u) << "count " << count << " n " << n;
    }
  }
}

TEST(BatchShard, CanonicalOrderIgnoresGivenOrderAndSpelling) {
  std::vector<std::string> inputs = {"scenes/b.json", "scenes/a.json", "./scenes/c.json",
                                     "scenes/a.json", "scenes/d.json", "scenes/../scenes/e.json"};
  const std::vector<std::string> expected = {"scenes/a.json", "scenes/b.json", "scenes/c.json",
                                             "scenes/d.json", "scenes/e.json"};
  std::mt19937 rng(7);
  for (int trial = 0; trial < 10; ++trial) {
    std::shuffle(inputs.begin(), inputs.end(), rng);
    EXPECT_EQ(ct::canonicalInputOrder(inputs), expected);
  }
}

TEST(BatchShard, ParsesShardSpecs) {
  const ct::ShardSpec s = ct::parseShardSpec("2/5");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 5);
  for (const char* bad : {"5/5", "-1/3", "1/0", "a/3", "1", "1/3x", "", "/3", " 1/3"})
    EXPECT_THROW(ct::parseShardSpec(bad), std::invalid_argument) << bad;
}

using Env = std::map<std::string, std::string>;

std::optional<ct::ShardSpec> fromEnv(const Env& env) {
  return ct::shardFromEnvironment([&env](const char* name) -> const char* {
    auto it = env.find(name);
    return it == env.end() ? nullptr : it->second.c_str();
  });
}

TEST(BatchShard, ReadsSlurmAndKubernetesEnvironments) {
  EXPECT_FALSE(fromEnv({}).has_value());
  auto s = fromEnv({{"SLURM_ARRAY_TASK_ID", "3"}, {"SLURM_ARRAY_TASK_COUNT", "4"}});
  ASSERT_TRUE(s);
  EXPECT_EQ(s->index, 3);
  EXPECT_EQ(s->count, 4);
  // --array=1-4: task ids 1..4 are shards 0..3.
  s = fromEnv({{"SLURM_ARRAY_TASK_ID", "1"},
               {"SLURM_ARRAY_TASK_COUNT", "4"},
               {"SLURM_ARRAY_TASK_MIN", "1"}});
  EXPECT_EQ(s->index, 0);
  // --array=0-6:2: ids 0, 2, 4, 6 are shards 0..3.
  s = fromEnv({{"SLURM_ARRAY_TASK_ID", "4"},
               {"SLURM_ARRAY_TASK_COUNT", "4"},
               {"SLURM_ARRAY_TASK_MIN", "0"},
               {"SLURM_ARRAY_TASK_STEP", "2"}});
  EXPECT_EQ(s->index, 2);
  s = fromEnv({{"JOB_COMPLETION_INDEX", "1"}, {"CURVETRACE_SHARD_COUNT", "3"}});
  EXPECT_EQ(s->index, 1);
  EXPECT_EQ(s->count, 3);
  // Slurm wins when both are set (a Slurm job inside a pod is still a Slurm task).
  s = fromEnv({{"SLURM_ARRAY_TASK_ID", "0"},
               {"SLURM_ARRAY_TASK_COUNT", "2"},
               {"JOB_COMPLETION_INDEX", "1"},
               {"CURVETRACE_SHARD_COUNT", "2"}});
  EXPECT_EQ(s->index, 0);

  EXPECT_THROW(fromEnv({{"SLURM_ARRAY_TASK_ID", "1"}}), std::invalid_argument);
  EXPECT_THROW(fromEnv({{"SLURM_ARRAY_TASK_ID", "4"}, {"SLURM_ARRAY_TASK_COUNT", "4"}}),
               std::invalid_argument);
  EXPECT_THROW(fromEnv({{"JOB_COMPLETION_INDEX", "0"}}), std::invalid_argument);
  EXPECT_THROW(fromEnv({{"JOB_COMPLETION_INDEX", "2"}, {"CURVETRACE_SHARD_COUNT", "2"}}),
               std::invalid_argument);
  EXPECT_THROW(fromEnv({{"JOB_COMPLETION_INDEX", "x"}, {"CURVETRACE_SHARD_COUNT", "2"}}),
               std::invalid_argument);
}

TEST(BatchManifest, RoundTripsThroughJson) {
  ct::BatchManifest m;
  m.version = "0.1.0";
  m.shardIndex = 1;
  m.shardCount = 3;
  m.options = "spp=2;res=8x8";
  ct::ManifestEntry e;
  e.input = "scenes/a \"quoted\".json";
  e.kind = "sheet";
  e.status = "rendered";
  e.outputs = {{"a.png", "fnv1a64:0123456789abcdef"}, {"a.exr", "fnv1a64:fedcba9876543210"}};
  e.dependencies = {"scenes/base.json"};
  e.options = m.options;
  e.seconds = 1.25;
  e.finished = "2024-01-02T03:04:05Z";
  m.entries = {e};
  ct::ManifestEntry f;
  f.input = "b.json";
  f.status = "failed";
  f.error = "b.json:1:1: bad";
  m.entries.push_back(f);

  const ct::BatchManifest r = ct::parseManifest(ct::manifestToJson(m), "manifest.json");
  EXPECT_EQ(r.version, m.version);
  EXPECT_EQ(r.shardIndex, 1);
  EXPECT_EQ(r.shardCount, 3);
  EXPECT_EQ(r.options, m.options);
  ASSERT_EQ(r.entries.size(), 2u);
  EXPECT_EQ(r.entries[0].input, e.input);
  EXPECT_EQ(r.entries[0].kind, "sheet");
  ASSERT_EQ(r.entries[0].outputs.size(), 2u);
  EXPECT_EQ(r.entries[0].outputs[1].file, "a.exr");
  EXPECT_EQ(r.entries[0].outputs[1].hash, "fnv1a64:fedcba9876543210");
  EXPECT_EQ(r.entries[0].dependencies, e.dependencies);
  EXPECT_DOUBLE_EQ(r.entries[0].seconds, 1.25);
  EXPECT_EQ(r.entries[0].finished, e.finished);
  EXPECT_EQ(r.entries[1].status, "failed");
  EXPECT_EQ(r.entries[1].error, f.error);
  EXPECT_THROW(ct::parseManifest("{\"entries\": 3}", "m.json"), ct::SceneError);
}

}  // namespace
