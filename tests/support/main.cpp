// The one Catch2 main shared by every test executable: a run that matches no test case fails, and so do a case that checks nothing, a case ctest cannot register or never runs, and a run that damaged the machine's files.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <string>

#include <sys/stat.h>

namespace {

/// What a test run left broken outside its own folders, or "" (issue 25: an output path
/// that replaced /dev/full with a regular file, a dangling link that made /nonexist): each
/// test executable checks after its run, so the suite cannot pass having done either.
std::string machine_damage(bool nonexist_before) {
  struct stat st {};
  if (::lstat("/dev/full", &st) != 0 || !S_ISCHR(st.st_mode)) return "/dev/full is no longer a character device";
  if (!nonexist_before && ::lstat("/nonexist", &st) == 0) return "/nonexist was created";
  return "";
}

/// Why ctest (through catch_discover_tests) would not run the test case `name` as one
/// entry that selects exactly it, or "" when it would. `;` splits a CMake list into
/// entries that match nothing; `*` and `\` and a leading `~` change what the name selects
/// as a Catch test spec; `"` and surrounding blanks do not survive the CTest script.
std::string unregistrable(const std::string& name) {
  for (const char c : std::string(";*\\\"\n\r\t"))
    if (name.find(c) != std::string::npos) return std::string("it contains '") + (c == '\n' ? std::string("\\n") : std::string(1, c)) + "'";
  if (name.empty()) return "it is empty";
  if (name.front() == '~') return "it starts with '~'";
  if (name.front() == ' ' || name.back() == ' ') return "it starts or ends with a space";
  return "";
}

/// A hidden case (`[.]`) is not listed for catch_discover_tests, so ctest never runs it: it
/// passes only as a benchmark, tagged `[benchmark]` and run by hand.
bool hidden_test(const Catch::TestCase& tc) {
  return tc.isHidden() && std::find(tc.tags.begin(), tc.tags.end(), "benchmark") == tc.tags.end();
}

}  // namespace

int main(int argc, char* argv[]) {
  Catch::Session session;
  if (const int rc = session.applyCommandLine(argc, argv)) return rc;
  Catch::ConfigData& config = session.configData();
  // Without NoTests, a test spec that matches nothing ("No test cases matched") exits 0 and
  // ctest counts a test that never ran as passed; without NoAssertions, a test case (or a
  // section) that checks nothing passes.
  config.warnings = static_cast<Catch::WarnAbout::What>(config.warnings | Catch::WarnAbout::NoTests |
                                                        Catch::WarnAbout::NoAssertions);
  const bool listing = config.listTests || config.listTags || config.listReporters || config.listTestNamesOnly;
  if (!listing) {
    int bad = 0;
    for (const Catch::TestCase& tc : Catch::getRegistryHub().getTestCaseRegistry().getAllTests()) {
      std::string why = unregistrable(tc.name);
      if (!why.empty()) why += "; rename it";
      if (why.empty() && hidden_test(tc))
        why = "it is hidden ([.]) and ctest never runs it: remove [.], or tag it [benchmark] and document how to run it";
      if (why.empty()) continue;
      std::fprintf(stderr, "%s:%zu: test case \"%s\" cannot be registered with ctest: %s\n",
                   tc.lineInfo.file, tc.lineInfo.line, tc.name.c_str(), why.c_str());
      ++bad;
    }
    if (bad > 0) return 1;
  }
  struct stat st {};
  const bool nonexist_before = ::lstat("/nonexist", &st) == 0;
  const int rc = session.run();
  if (const std::string damage = machine_damage(nonexist_before); !listing && !damage.empty()) {
    std::fprintf(stderr, "%s: the tests damaged the machine: %s\n", argv[0], damage.c_str());
    return 1;
  }
  return rc;
}
