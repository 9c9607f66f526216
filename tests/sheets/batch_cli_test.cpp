// curvetrace batch end to end: shards partition the inputs and together give the
// unsharded batch bit for bit; --resume skips exactly the finished, unchanged
// work; the manifest records every input with the hash of its pixels.

#include "cli_test_support.h"
#include "image/image_hash.h"
#include "image/image_io.h"
#include "scene/batch_manifest.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <regex>
#include <set>
#include <thread>

namespace fs = std::filesystem;

namespace {

using ct::test::CliTest;
using ct::test::readFile;

/// A tiny scene whose curve position depends on i, so every output differs.
std::string scene(int i) {
  const double dx = 0.1 * i;
  return R"({"camera": {"type": "orthographic", "eye": [0, 0, 5], "look_at": [0, 0, 0], "height": 2},
  "film": {"resolution": [24, 16], "spp": 1, "seed": )" +
         std::to_string(i) + R"(},
  "background": [0.2, 0.3, 0.4],
  "lights": [{"type": "distant", "direction": [0, 0, 1], "angle": 0, "intensity": 3}],
  "curves": [{"type": "bezier", "points": [[)" +
         std::to_string(-0.6 + dx) + R"(, -0.3], [0, 0.6], [)" + std::to_string(0.6 - dx) +
         R"(, -0.3]], "radius": 0.12}]})";
}

const char* kSheet = R"({"base": "s0.json", "cell_size": [20, 16], "columns": 2,
  "cells": [{"caption": "a"}, {"patch": {"background": [1, 0, 0]}}]})";

class BatchCli : public CliTest {
 protected:
  void SetUp() override {
    CliTest::SetUp();
    for (int i = 0; i < 5; ++i)
      m_inputs.push_back(write("in/s" + std::to_string(i) + ".json", scene(i)));
    m_inputs.push_back(write("in/sheet.json", kSheet));
    for (std::string& s : m_inputs) s = fs::relative(s, m_dir).string();
  }
  std::string inputs() const {
    std::string s;
    for (const std::string& i : m_inputs) s += " " + i;
    return s;
  }
  /// Files of a folder (names -> bytes) except manifests.
  std::map<std::string, std::string> images(const std::string& dir) const {
    std::map<std::string, std::string> out;
    for (const auto& e : fs::directory_iterator(path(dir))) {
      const std::string name = e.path().filename().string();
      if (name.rfind("manifest", 0) != 0) out[name] = readFile(e.path());
    }
    return out;
  }
  ct::BatchManifest manifest(const std::string& file) const {
    return ct::parseManifest(readFile(path(file)), file);
  }
  /// The inputs a dry run of the given arguments says it would render.
  std::set<std::string> planned(const std::string& args, const std::string& env = "") const {
    const auto r = curvetrace("batch" + inputs() + " --out-dir plan --dry-run " + args, env);
    EXPECT_EQ(r.exitCode, 0) << r.err;
    std::set<std::string> out;
    const std::regex line(R"(^render (\S+) ->)");
    std::istringstream in(r.out);
    for (std::string l; std::getline(in, l);) {
      std::smatch m;
      if (std::regex_search(l, m, line)) out.insert(m[1]);
    }
    return out;
  }
  std::vector<std::string> m_inputs;
};

TEST_F(BatchCli, TwoShardsTogetherEqualTheUnshardedBatchBitForBit) {
  auto r = curvetrace("batch" + inputs() + " --out-dir full --format png,exr -q --jobs 3 --threads 3");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  r = curvetrace("batch" + inputs() +
                 " --out-dir sharded --format png,exr -q --threads 1 --shard 0/2");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  r = curvetrace("batch" + inputs() +
                 " --out-dir sharded --format png,exr -q --threads 2 --shard 1/2");
  ASSERT_EQ(r.exitCode, 0) << r.err;

  const auto full = images("full"), sharded = images("sharded");
  EXPECT_EQ(full.size(), 12u);  // 6 inputs x 2 formats
  ASSERT_EQ(full.size(), sharded.size());
  for (const auto& [name, bytes] : full) {
    ASSERT_TRUE(sharded.count(name)) << name;
    EXPECT_TRUE(bytes == sharded.at(name)) << name << " differs";
  }
  // The two shard manifests hold disjoint halves of the full manifest, with equal hashes.
  const ct::BatchManifest m = manifest("full/manifest.json"),
                          a = manifest("sharded/manifest-0-of-2.json"),
                          b = manifest("sharded/manifest-1-of-2.json");
  EXPECT_EQ(m.entries.size(), 6u);
  EXPECT_EQ(a.entries.size() + b.entries.size(), 6u);
  std::map<std::string, std::string> hashes;
  for (const auto& e : m.entries) hashes[e.input] = e.outputs.at(0).hash + e.outputs.at(1).hash;
  for (const ct::BatchManifest* part : {&a, &b})
    for (const auto& e : part->entries) {
      EXPECT_EQ(hashes.at(e.input), e.outputs.at(0).hash + e.outputs.at(1).hash) << e.input;
      hashes.erase(e.input);
    }
  EXPECT_TRUE(hashes.empty());
}

TEST_F(BatchCli, ManifestRecordsInputsOutputsTimesAndPixelHashes) {
  const auto r = curvetrace("batch" + inputs() + " --out-dir out -q --spp 2");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const ct::BatchManifest m = manifest("out/manifest.json");
  EXPECT_EQ(m.shardCount, 1);
  ASSERT_EQ(m.entries.size(), m_inputs.size());
  for (const ct::ManifestEntry& e : m.entries) {
    EXPECT_EQ(e.status, "rendered") << e.input;
    EXPECT_GT(e.seconds, 0.0);
    EXPECT_TRUE(std::regex_match(e.finished, std::regex(R"(\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ)")))
        << e.finished;
    EXPECT_NE(e.options.find("spp=2"), std::string::npos);
    ASSERT_EQ(e.outputs.size(), 1u);
    const std::string stem = fs::path(e.input).stem().string();
    EXPECT_EQ(e.outputs[0].file, stem + ".png");
    // The hash is of the decoded pixels of the file on disk.
    const ct::Image img = ct::readImage(path("out/" + e.outputs[0].file));
    EXPECT_EQ(e.outputs[0].hash, ct::formatImageHash(ct::imagePixelHash(img)));
    EXPECT_EQ(e.kind, stem == "sheet" ? "sheet" : "scene");
    if (stem == "sheet") {
      ASSERT_EQ(e.dependencies.size(), 1u);
      EXPECT_EQ(fs::path(e.dependencies[0]).filename(), "s0.json");
    }
  }
  // Inputs are listed in sorted order, so the manifest does not depend on the argument order.
  for (std::size_t i = 1; i < m.entries.size(); ++i)
    EXPECT_LT(m.entries[i - 1].input, m.entries[i].input);
}

TEST_F(BatchCli, ShardsPartitionTheInputsAlsoFromSchedulerVariables) {
  // Expected: input k of the sorted list belongs to shard k mod N.
  std::vector<std::string> sorted = m_inputs;
  std::sort(sorted.begin(), sorted.end());
  auto expected = [&sorted](int index, int count) {
    std::set<std::string> out;
    for (std::size_t k = 0; k < sorted.size(); ++k)
      if (static_cast<int>(k % count) == index) out.insert(sorted[k]);
    return out;
  };
  std::multiset<std::string> all;
  for (int i = 0; i < 3; ++i) {
    const auto part = planned("--shard " + std::to_string(i) + "/3");
    EXPECT_EQ(part, expected(i, 3));
    all.insert(part.begin(), part.end());
  }
  EXPECT_EQ(all.size(), m_inputs.size());
  for (const std::string& in : m_inputs) EXPECT_EQ(all.count(in), 1u) << in;

  EXPECT_EQ(planned("", "SLURM_ARRAY_TASK_ID=1 SLURM_ARRAY_TASK_COUNT=3"), expected(1, 3));
  EXPECT_EQ(planned("", "SLURM_ARRAY_TASK_ID=7 SLURM_ARRAY_TASK_MIN=5 SLURM_ARRAY_TASK_COUNT=3"),
            expected(2, 3));
  EXPECT_EQ(planned("", "JOB_COMPLETION_INDEX=0 CURVETRACE_SHARD_COUNT=2"), expected(0, 2));
  // --shard wins over the environment.
  EXPECT_EQ(planned("--shard 0/1", "JOB_COMPLETION_INDEX=0 CURVETRACE_SHARD_COUNT=2").size(),
            m_inputs.size());
  const auto bad =
      curvetrace("batch" + inputs() + " --out-dir plan --dry-run", "JOB_COMPLETION_INDEX=0");
  EXPECT_EQ(bad.exitCode, 1);
  EXPECT_NE(bad.err.find("CURVETRACE_SHARD_COUNT"), std::string::npos) << bad.err;
}

TEST_F(BatchCli, ResumeSkipsFinishedWorkAndRedoesChangedInputs) {
  ASSERT_EQ(curvetrace("batch" + inputs() + " --out-dir out -q").exitCode, 0);
  std::map<std::string, fs::file_time_type> before;
  for (const auto& [name, bytes] : images("out"))
    before[name] = fs::last_write_time(path("out/" + name));

  auto r = curvetrace("batch" + inputs() + " --out-dir out --resume");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("0 to render"), std::string::npos) << r.out;
  for (const auto& [name, t] : before)
    EXPECT_EQ(fs::last_write_time(path("out/" + name)), t) << name;
  for (const auto& e : manifest("out/manifest.json").entries)
    EXPECT_EQ(e.status, "up-to-date") << e.input;

  // A changed input, and the base scene of the sheet: exactly those two inputs render again.
  const auto now = fs::file_time_type::clock::now();
  ASSERT_GT(now, fs::last_write_time(path("out/s3.png")));
  fs::last_write_time(path("in/s3.json"), now);
  fs::last_write_time(path("in/s0.json"), now);
  r = curvetrace("batch" + inputs() + " --out-dir out --resume");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  EXPECT_NE(r.out.find("3 to render"), std::string::npos)
      << r.out;  // s0, s3 and the sheet built on s0
  std::set<std::string> rendered;
  for (const auto& e : manifest("out/manifest.json").entries)
    if (e.status == "rendered") rendered.insert(fs::path(e.input).filename().string());
  EXPECT_EQ(rendered, (std::set<std::string>{"s0.json", "s3.json", "sheet.json"}));
  EXPECT_EQ(fs::last_write_time(path("out/s1.png")), before.at("s1.png"));

  // Other options (here spp) make every output stale; a deleted output is redone.
  fs::remove(path("out/s4.png"));
  EXPECT_NE(
      curvetrace("batch" + inputs() + " --out-dir out --resume --dry-run").out.find("1 to render"),
      std::string::npos);
  r = curvetrace("batch" + inputs() + " --out-dir out --resume --spp 2 --dry-run");
  EXPECT_NE(r.out.find("6 to render"), std::string::npos) << r.out;
}

TEST_F(BatchCli, FailuresAreRecordedAndOtherInputsStillRender) {
  write("in/broken.json", "{\"curves\": [{\"type\": \"bezier\"}]}");
  write("other/s1.json", scene(1));
  auto r = curvetrace("batch in/s1.json in/broken.json in/s2.json --out-dir out -q");
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("broken.json"), std::string::npos) << r.err;
  const ct::BatchManifest m = manifest("out/manifest.json");
  ASSERT_EQ(m.entries.size(), 3u);
  EXPECT_EQ(m.entries[0].status, "failed");
  EXPECT_NE(m.entries[0].error.find("points"), std::string::npos) << m.entries[0].error;
  EXPECT_EQ(m.entries[1].status, "rendered");
  EXPECT_EQ(m.entries[2].status, "rendered");
  EXPECT_TRUE(fs::exists(path("out/s2.png")));

  // Two inputs that would write the same file are refused before anything renders.
  r = curvetrace("batch in/s1.json other/s1.json --out-dir clash");
  EXPECT_EQ(r.exitCode, 1);
  EXPECT_NE(r.err.find("would both write"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(path("clash/s1.png")));
}

}  // namespace
