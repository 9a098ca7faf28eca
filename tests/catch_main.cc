// The one Catch2 runner main shared by every test executable.
//
// Each test case gets a scratch directory of its own under the build tree,
// as TMPDIR: std::filesystem::temp_directory_path() and the cemdem processes a
// test starts write there, so that two ctest runs at once (two build trees,
// or the same test in two worktrees) never share an output directory, as they
// did in fixed /tmp/cemdem-test-* paths.
#define CATCH_CONFIG_MAIN
#include <catch2/catch.hpp>

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace {

// The test case's name as one path component.
std::string directory_name(const std::string& test) {
  std::string s;
  for (char c : test)
    s += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.') ? c : '_';
  return s.substr(0, 120);
}

struct ScratchDirectory : Catch::TestEventListenerBase {
  using TestEventListenerBase::TestEventListenerBase;
  void testCaseStarting(const Catch::TestCaseInfo& info) override {
    const std::filesystem::path d =
        std::filesystem::path(CEMDEM_TEST_SCRATCH) / directory_name(info.name);
    std::filesystem::create_directories(d);
    ::setenv("TMPDIR", d.c_str(), 1);
  }
};

} // namespace

CATCH_REGISTER_LISTENER(ScratchDirectory)
