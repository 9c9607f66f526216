// The bad-input corpus (tests/bad_inputs/cases.json): every malformed input is
// run through the real curvetrace binary, each case in a fresh output folder,
// and must fail with the expected exit status and message fragments, within a
// time limit, without a crash, and without leaving any file behind. One test
// per category; the cases of a category run on parallel threads, since each is a
// process of its own (with the image module to load for the image commands).

#include "support/shell_run.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

/// A run taking longer is killed and fails (a case may allow more with "timeout").
constexpr double kTimeoutSeconds = 20.0;
/// Address-space cap of each run: a missing limit shows as an allocation failure, not as
/// the machine running out of memory.
constexpr rlim_t kMemoryLimit = rlim_t{6} << 30;

/// The sanitizer build (scripts/test exports CT_SANITIZER_BUILD=1): ASan reserves terabytes
/// of address space for its shadow memory, so an address-space cap would stop every run at
/// start-up. There the cap is ASan's own max_allocation_size_mb (an allocation above it is
/// a sanitizer report, which fails the case), and runs get more time.
bool sanitizerBuild() {
  const char* v = std::getenv("CT_SANITIZER_BUILD");
  return v != nullptr && *v != '\0' && std::string(v) != "0";
}

/// Sets the children's ASan allocation cap once, before any test thread forks.
[[maybe_unused]] const bool kSanitizerOptionsSet = [] {
  if (!sanitizerBuild()) return false;
  const char* old = std::getenv("ASAN_OPTIONS");
  std::string options = old ? std::string(old) + ":" : std::string();
  options += "max_allocation_size_mb=" + std::to_string(kMemoryLimit >> 20);
  ::setenv("ASAN_OPTIONS", options.c_str(), 1);
  return true;
}();

/// Time allowed under the sanitizer build, relative to the normal one.
constexpr double kSanitizerSlowdown = 5.0;

const fs::path kCorpus = fs::path(CT_SOURCE_DIR) / "tests" / "bad_inputs";

using ct::test::readFile;

const json& manifest() {
  static const json m = json::parse(readFile(kCorpus / "cases.json"));
  return m;
}

std::vector<std::string> categories() {
  std::set<std::string> names;
  for (const json& c : manifest().at("cases")) names.insert(c.at("category").get<std::string>());
  return {names.begin(), names.end()};
}

std::string substitute(std::string s, const fs::path& out) {
  for (const auto& [key, value] :
       {std::pair<std::string, std::string>{"{in}", kCorpus.string()}, {"{out}", out.string()}}) {
    for (std::size_t pos = s.find(key); pos != std::string::npos; pos = s.find(key, pos))
      s.replace(pos, key.size(), value), pos += value.size();
  }
  return s;
}

struct RunResult {
  bool exited = false;  ///< false: killed by a signal (or by the timeout)
  int status = -1;      ///< exit status, or the signal number
  bool timedOut = false;
  double seconds = 0.0;
  std::string out, err;
};

/// Runs curvetrace with args in folder cwd; stdout and stderr go to files in logDir.
RunResult run(const std::vector<std::string>& args, const fs::path& cwd, const fs::path& logDir,
              double timeout) {
  std::vector<std::string> argv0{CT_CURVETRACE_EXE};
  argv0.insert(argv0.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv0) argv.push_back(a.data());
  argv.push_back(nullptr);
  const std::string outPath = (logDir / "stdout").string(), errPath = (logDir / "stderr").string();
  const std::string dir = cwd.string();

  const bool capAddressSpace = !sanitizerBuild();
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = ::fork();
  if (pid == 0) {  // only async-signal-safe calls until exec
    if (capAddressSpace) {
      const rlimit limit{kMemoryLimit, kMemoryLimit};
      ::setrlimit(RLIMIT_AS, &limit);
    }
    const int o = ::open(outPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int e = ::open(errPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int in = ::open("/dev/null", O_RDONLY);
    if (o < 0 || e < 0 || in < 0 || ::chdir(dir.c_str()) != 0) ::_exit(127);
    ::dup2(in, 0);
    ::dup2(o, 1);
    ::dup2(e, 2);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  RunResult r;
  if (pid < 0) return r;
  int status = 0;
  while (true) {
    const pid_t done = ::waitpid(pid, &status, WNOHANG);
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (done == pid) break;
    if (r.seconds > timeout) {
      r.timedOut = true;
      ::kill(pid, SIGKILL);
      ::waitpid(pid, &status, 0);
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  r.exited = WIFEXITED(status);
  r.status = r.exited ? WEXITSTATUS(status) : (WIFSIGNALED(status) ? WTERMSIG(status) : -1);
  r.out = readFile(outPath);
  r.err = readFile(errPath);
  return r;
}

/// Every file and folder below root, relative to it.
std::set<std::string> listTree(const fs::path& root) {
  std::set<std::string> names;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(root, ec); it != fs::recursive_directory_iterator();
       it.increment(ec))
    names.insert(fs::relative(it->path(), root).string());
  return names;
}

/// Runs one case; returns its failures (empty when it passed).
std::vector<std::string> runCase(const json& c, const fs::path& scratch) {
  std::vector<std::string> failures;
  const std::string name = c.at("name").get<std::string>();
  std::string safe = name;
  std::replace(safe.begin(), safe.end(), '/', '_');
  const fs::path out = scratch / ("case_" + safe);
  const fs::path logs = scratch / ("log_" + safe);
  fs::create_directories(out);
  fs::create_directories(logs);

  // Inputs that the run may touch are copies; generated inputs are written here too.
  std::map<std::string, std::string> inputs;  // name in out -> content
  for (const json& f : c.value("copy", json::array())) {
    const fs::path from = kCorpus / f.get<std::string>();
    const std::string to = from.filename().string();
    fs::copy_file(from, out / to);
    inputs[to] = readFile(from);
  }
  if (c.contains("generate")) {
    const json& g = c["generate"];
    std::string text = g.value("head", "");
    const std::string repeat = g.at("repeat").get<std::string>();
    const std::size_t count = g.at("count").get<std::size_t>();
    text.reserve(text.size() + repeat.size() * count + 64);
    for (std::size_t i = 0; i < count; ++i) text += repeat;
    text += g.value("tail", "");
    const std::string file = g.at("file").get<std::string>();
    std::ofstream(out / file, std::ios::binary) << text;
    inputs[file] = std::move(text);
  }
  const std::set<std::string> before = listTree(out);

  std::vector<std::string> args;
  for (const json& a : c.at("args")) args.push_back(substitute(a.get<std::string>(), out));
  const double timeout = c.value("timeout", kTimeoutSeconds) * (sanitizerBuild() ? kSanitizerSlowdown : 1.0);
  const RunResult r = run(args, out, logs, timeout);
  std::ostringstream where;
  where << name << " (" << r.seconds << " s)";
  const auto fail = [&](const std::string& what) {
    failures.push_back(where.str() + ": " + what + "\n  stderr: " + r.err.substr(0, 2000));
  };

  if (r.timedOut) fail("did not finish within " + std::to_string(timeout) + " s");
  if (!r.exited) fail("killed by signal " + std::to_string(r.status));
  const int expected = c.at("exit").get<int>();
  if (r.exited && r.status != expected)
    fail("exit status " + std::to_string(r.status) + ", expected " + std::to_string(expected));
  const std::string& stream = c.value("stream", "stderr") == "stdout" ? r.out : r.err;
  for (const json& e : c.at("expect")) {
    const std::string fragment = substitute(e.get<std::string>(), out);
    if (stream.find(fragment) == std::string::npos) fail("message lacks `" + fragment + "`");
  }
  for (const char* bad : {"terminate called", "Segmentation", "Sanitizer", "runtime error:",
                          "Aborted", "core dumped", "std::bad_alloc", "what():"}) {
    if (r.err.find(bad) != std::string::npos || r.out.find(bad) != std::string::npos)
      fail(std::string("output mentions `") + bad + "`");
  }

  // Nothing may be left behind: no image, no temporary file, no folder.
  std::set<std::string> allowed = before;
  for (const json& a : c.value("allow", json::array())) allowed.insert(a.get<std::string>());
  for (const std::string& f : listTree(out))
    if (!allowed.count(f)) fail("left `" + f + "` behind in the output folder");
  for (const auto& [file, content] : inputs)
    if (readFile(out / file) != content) fail("input `" + file + "` was modified");

  std::error_code ec;
  if (failures.empty()) {
    fs::remove_all(out, ec);
    fs::remove_all(logs, ec);
  }
  return failures;
}

class BadInputs : public ::testing::TestWithParam<std::string> {};

TEST_P(BadInputs, FailCleanly) {
  ASSERT_TRUE(fs::is_regular_file(CT_CURVETRACE_EXE)) << CT_CURVETRACE_EXE;
  std::vector<const json*> cases;
  for (const json& c : manifest().at("cases"))
    if (c.at("category") == GetParam()) cases.push_back(&c);
  ASSERT_FALSE(cases.empty());

  const fs::path scratch = fs::temp_directory_path() /
                           ("ct_bad_inputs_" + GetParam() + "_" + std::to_string(::getpid()));
  fs::remove_all(scratch);
  fs::create_directories(scratch);
  std::vector<std::vector<std::string>> failures(cases.size());
  std::atomic<std::size_t> next{0};
  std::vector<std::thread> pool;
  const unsigned workers = std::min<unsigned>(4, static_cast<unsigned>(cases.size()));
  for (unsigned w = 0; w < workers; ++w) {
    pool.emplace_back([&] {
      for (std::size_t i = next++; i < cases.size(); i = next++) {
        try {
          failures[i] = runCase(*cases[i], scratch);
        } catch (const std::exception& e) {
          failures[i] = {cases[i]->value("name", "?") + ": test harness error: " + e.what()};
        }
      }
    });
  }
  for (std::thread& t : pool) t.join();
  bool any = false;
  for (const auto& list : failures)
    for (const std::string& f : list) {
      ADD_FAILURE() << f;
      any = true;
    }
  std::error_code ec;
  if (!any) fs::remove_all(scratch, ec);
}

INSTANTIATE_TEST_SUITE_P(Corpus, BadInputs, ::testing::ValuesIn(categories()),
                         [](const auto& info) { return info.param; });

/// The names of every case file the manifest refers to, relative to the corpus folder.
std::set<std::string> referencedFiles() {
  std::set<std::string> used;
  const std::string in = "{in}/";
  const auto scan = [&](const std::string& s) {
    for (std::size_t pos = s.find(in); pos != std::string::npos; pos = s.find(in, pos + 1)) {
      std::size_t end = pos + in.size();
      while (end < s.size() && s[end] != ',' && s[end] != '=' && s[end] != ' ') ++end;
      used.insert(s.substr(pos + in.size(), end - pos - in.size()));
    }
  };
  for (const json& c : manifest().at("cases")) {
    for (const json& a : c.at("args")) scan(a.get<std::string>());
    for (const char* key : {"copy", "uses"})
      for (const json& f : c.value(key, json::array())) used.insert(f.get<std::string>());
  }
  return used;
}

TEST(BadInputsManifest, CoversEveryFileAndEnoughCases) {
  const json& cases = manifest().at("cases");
  EXPECT_GE(cases.size(), 60u);
  std::set<std::string> names;
  for (const json& c : cases) {
    const std::string name = c.at("name").get<std::string>();
    EXPECT_TRUE(names.insert(name).second) << "duplicate case name " << name;
    EXPECT_FALSE(c.at("expect").empty()) << name << " expects no message";
    EXPECT_NE(c.at("exit").get<int>(), 0) << name << " expects success";
  }
  const std::set<std::string> used = referencedFiles();
  // Files named no_such* are missing on purpose.
  for (const std::string& f : used)
    if (fs::path(f).filename().string().rfind("no_such", 0) != 0) {
      EXPECT_TRUE(fs::exists(kCorpus / f)) << "the manifest names " << f << ", which does not exist";
    }
  for (const auto& e : fs::recursive_directory_iterator(kCorpus)) {
    if (!e.is_regular_file()) continue;
    const std::string rel = fs::relative(e.path(), kCorpus).string();
    if (rel == "cases.json" || rel == "README.md") continue;
    EXPECT_TRUE(used.count(rel)) << rel << " is in tests/bad_inputs but no case uses it";
  }
}

}  // namespace
