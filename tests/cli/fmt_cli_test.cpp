// `weave fmt` end to end: in place, --check, --diff, stdin, and files with syntax errors left untouched.
#include <catch2/catch.hpp>

#include <regex>
#include <string>

#include "../runtime/process.hpp"
#include "../runtime/temp_dir.hpp"
#include "data_path.hpp"
#include "slurp.hpp"
#include "weave/diag/atomic_file.hpp"

using namespace weave;
using test::ProcessResult;
using test::TempDir;
using test::run_weave;
using test::slurp;

namespace {

const char* const kMessy = "import \"materials\"\npiece p {surface=hemisphere(radius=46mm)\n  stitch = 2mm by 1mm # w by h\n"
                           "warp = cotton; weft = cotton}\n";
const char* const kTidy = "import \"materials\"\n\npiece p {\n  surface = hemisphere(radius = 46 mm)\n"
                          "  stitch = 2 mm by 1 mm  # w by h\n  warp = cotton\n  weft = cotton\n}\n";

/// `weave fmt FLAGS FILE` on a FILE that is already tidy: exit 0, nothing printed, FILE unchanged.
void check_tidy_untouched(const TempDir& dir, std::vector<std::string> flags, const std::string& file) {
  flags.insert(flags.begin(), "fmt");
  flags.push_back(file);
  const ProcessResult r = run_weave(dir, flags);
  CHECK(r.exit_code == 0);
  CHECK(r.out.empty());
  CHECK(slurp(file) == kTidy);
}

}  // namespace

TEST_CASE("fmt cli: --check lists the files that would change and exits 1, changing nothing", "[cli][fmt]") {
  TempDir dir("fmt-check");
  diag::write_file_atomic(dir.file("messy.weave"), kMessy);
  diag::write_file_atomic(dir.file("tidy.weave"), kTidy);
  const ProcessResult r = run_weave(dir, {"fmt", "--check", dir.file("messy.weave"), dir.file("tidy.weave")});
  CHECK(r.exit_code == 1);
  CHECK(r.out == dir.file("messy.weave") + "\n");
  CHECK(slurp(dir.file("messy.weave")) == kMessy);
  check_tidy_untouched(dir, {"--check"}, dir.file("tidy.weave"));
}

TEST_CASE("fmt cli: --diff prints a unified diff and changes nothing", "[cli][fmt]") {
  TempDir dir("fmt-diff");
  diag::write_file_atomic(dir.file("messy.weave"), kMessy);
  const ProcessResult r = run_weave(dir, {"fmt", "--diff", dir.file("messy.weave")});
  CHECK(r.exit_code == 0);
  CHECK(slurp(dir.file("messy.weave")) == kMessy);
  CHECK_THAT(r.out, Catch::StartsWith("--- " + dir.file("messy.weave") + "\n+++ " + dir.file("messy.weave") +
                                      " (formatted)\n@@ -1,4 +1,8 @@\n import \"materials\"\n-piece p {"));
  CHECK_THAT(r.out, Catch::Contains("\n+  stitch = 2 mm by 1 mm  # w by h\n"));
  // The diff's kept and added lines are the formatted file, its kept and removed lines the original.
  std::string plus, minus;
  std::istringstream lines(r.out.substr(r.out.find("@@")));
  for (std::string l; std::getline(lines, l);) {
    if (l.rfind("@@", 0) == 0) continue;
    if (l[0] != '-') plus += l.substr(1) + "\n";
    if (l[0] != '+') minus += l.substr(1) + "\n";
  }
  CHECK(plus == kTidy);
  CHECK(minus == kMessy);
  // --check --diff: both, and exit 1; a tidy file prints no diff.
  CHECK(run_weave(dir, {"fmt", "--check", "--diff", dir.file("messy.weave")}).exit_code == 1);
  diag::write_file_atomic(dir.file("tidy.weave"), kTidy);
  check_tidy_untouched(dir, {"--diff"}, dir.file("tidy.weave"));
}

TEST_CASE("fmt cli: without flags the files are rewritten in place, and '-' formats stdin to stdout", "[cli][fmt]") {
  TempDir dir("fmt-write");
  diag::write_file_atomic(dir.file("messy.weave"), kMessy);
  const ProcessResult r = run_weave(dir, {"fmt", dir.file("messy.weave")});
  CHECK(r.exit_code == 0);
  CHECK(r.out.empty());
  CHECK(slurp(dir.file("messy.weave")) == kTidy);
  check_tidy_untouched(dir, {"--check"}, dir.file("messy.weave"));
  check_tidy_untouched(dir, {}, dir.file("messy.weave"));  // formatting a tidy file again changes nothing
  const ProcessResult in = run_weave(dir, {"fmt", "-"}, kMessy);
  CHECK(in.exit_code == 0);
  CHECK(in.out == kTidy);
}

TEST_CASE("fmt cli: a file with a syntax error is refused at its place and never rewritten", "[cli][fmt][diag]") {
  TempDir dir("fmt-bad");
  const std::string bad = "piece p {\n  stitch = 2 mm x 1 mm\n}\n";
  diag::write_file_atomic(dir.file("bad.weave"), bad);
  diag::write_file_atomic(dir.file("messy.weave"), kMessy);
  const ProcessResult r = run_weave(dir, {"fmt", dir.file("bad.weave"), dir.file("messy.weave")});
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Catch::StartsWith(dir.file("bad.weave") + ":2:17: error: unexpected `x` after the value"));
  CHECK(slurp(dir.file("bad.weave")) == bad);
  CHECK(slurp(dir.file("messy.weave")) == kTidy);  // the other files are still formatted
  const ProcessResult in = run_weave(dir, {"fmt", "-"}, bad);
  CHECK(in.exit_code == 1);
  CHECK(in.out.empty());
  CHECK_THAT(in.err, Catch::StartsWith("<stdin>:2:17: error:"));
  const ProcessResult missing = run_weave(dir, {"fmt", dir.file("none.weave")});
  CHECK(missing.exit_code == 1);
  CHECK_THAT(missing.err, Catch::Contains("none.weave"));
  CHECK(run_weave(dir, {"fmt"}).exit_code == 2);
  const ProcessResult help = run_weave(dir, {"fmt", "--help"});
  CHECK(help.exit_code == 0);
  CHECK_THAT(help.out, Catch::Contains("--check") && Catch::Contains("--diff") && Catch::Contains("docs/language.md"));
}
