#pragma once
// What the tests that run programs through the shell have in common: quoting paths, reading
// the files a program wrote, capturing its output and exit status, a fresh folder per test.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

namespace ct::test {

/// The whole file as bytes; "" when it cannot be opened.
inline std::string readFile(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// "path" for a shell command line (test paths hold no quotes or dollars; built with += to
/// dodge a GCC 12 -Wrestrict false positive).
inline std::string shellQuote(const std::filesystem::path& p) {
  std::string q = "\"";
  q += p.string();
  q += '"';
  return q;
}

struct ShellResult {
  int status = -1;  ///< exit status; -1 when the program did not exit (a signal)
  std::string out;
  std::string err;
};

/// Runs `command` with /bin/sh, its stdout and stderr captured in files in `scratch`
/// (removed again).
inline ShellResult runShell(const std::string& command, const std::filesystem::path& scratch) {
  const std::filesystem::path out = scratch / ".stdout", err = scratch / ".stderr";
  std::string cmd = command;
  cmd += " >" + shellQuote(out) + " 2>" + shellQuote(err);
  const int raw = std::system(cmd.c_str());
  ShellResult r;
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  r.out = readFile(out);
  r.err = readFile(err);
  std::error_code ec;
  std::filesystem::remove(out, ec);
  std::filesystem::remove(err, ec);
  return r;
}

/// An empty folder <temp>/<prefix><name of the running test>_<pid> (the pid keeps two builds'
/// suites running at once apart).
inline std::filesystem::path freshTestDir(const std::string& prefix) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      (prefix + ::testing::UnitTest::GetInstance()->current_test_info()->name() + "_" +
       std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

}  // namespace ct::test
