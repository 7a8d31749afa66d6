// The durable-write protocol seen from outside with strace: data flushed before the rename that publishes it, the folder flushed after.
#include <catch2/catch.hpp>

#include <regex>
#include <sstream>

#include "data_path.hpp"
#include "process.hpp"
#include "temp_dir.hpp"
#include "slurp.hpp"

using namespace weave;
using weave::test::TempDir;
using weave::test::slurp;

namespace {

struct Call {
  std::string name;  ///< system call
  std::string args;  ///< its arguments as strace prints them (up to an "<unfinished" cut)
  std::string ret;   ///< its result, "" when strace split the line
  std::size_t done = 0;  ///< the log line where it returned (its `resumed` line when split)
};

/// The calls of an `strace -f -o LOG` log in order; a call split by another thread keeps its
/// place at the line where it started (its arguments are complete there).
std::vector<Call> read_trace(const std::string& text) {
  std::vector<Call> calls;
  std::vector<std::pair<std::string, std::size_t>> unfinished;  // thread and call, in order
  std::istringstream in(text);
  std::string line;
  const std::regex call(R"(^(\d+)\s+([a-z0-9_]+)\((.*?)(?:\) += (.*)|( <unfinished \.\.\.>))$)");
  const std::regex resumed(R"(^(\d+)\s+<\.\.\. ([a-z0-9_]+) resumed>.*)");
  std::smatch m;
  for (std::size_t n = 0; std::getline(in, line); ++n) {
    if (std::regex_match(line, m, call)) {
      calls.push_back({m[2], m[3], m[4], n});
      if (m[5].matched) unfinished.emplace_back(m[1], calls.size() - 1);
    } else if (std::regex_match(line, m, resumed)) {
      for (auto u = unfinished.begin(); u != unfinished.end(); ++u)
        if (u->first == m[1] && calls[u->second].name == m[2]) {
          calls[u->second].done = n;
          unfinished.erase(u);
          break;
        }
    }
  }
  return calls;
}

std::string first_arg(const std::string& args) { return args.substr(0, args.find(',')); }

/// Whether the temporary `tmp` was opened before calls[until] and an fsync (or fdatasync) of that
/// descriptor, on whichever thread, had returned before calls[until] did.
bool flushed_before(const std::vector<Call>& calls, const std::string& tmp, std::size_t until) {
  std::string fd;
  std::size_t opened = calls.size();
  for (std::size_t i = 0; i < until; ++i)
    if (calls[i].name == "openat" && calls[i].args.find("\"" + tmp + "\"") != std::string::npos) {
      opened = i;
      fd = calls[i].ret;
    }
  if (opened == calls.size() || fd.empty()) return false;
  for (std::size_t i = opened + 1; i < until; ++i)
    if ((calls[i].name == "fsync" || calls[i].name == "fdatasync") && first_arg(calls[i].args) == fd &&
        calls[i].done < calls[until].done)
      return true;
  return false;
}

/// Whether `folder` is opened and fsynced after calls[from].
bool folder_flushed_after(const std::vector<Call>& calls, std::size_t from, const std::string& folder) {
  for (std::size_t i = from + 1; i < calls.size(); ++i) {
    if (calls[i].name != "openat" || calls[i].args.find("O_DIRECTORY") == std::string::npos ||
        calls[i].args.find("\"" + folder + "\"") == std::string::npos)
      continue;
    for (std::size_t j = i + 1; j < calls.size(); ++j)
      if (calls[j].name == "fsync" && first_arg(calls[j].args) == calls[i].ret) return true;
  }
  return false;
}

}  // namespace

TEST_CASE("outputs: a file is flushed before the rename that publishes it, and its folder after", "[outputs][durability]") {
  TempDir dir("durable");
  const std::string out = dir.file("job.wcode");
  const std::string log = dir.file("strace.log");
  // LeakSanitizer cannot run under ptrace: the traced weave of a sanitized build runs without it.
  const auto r = test::run({"/usr/bin/strace", "-f", "-qq", "-o", log, "-E",
                            "ASAN_OPTIONS=detect_leaks=0:halt_on_error=1:abort_on_error=1", "-e",
                            "trace=openat,fsync,fdatasync,rename,renameat,renameat2,linkat", test::weave_exe(),
                            "knit2wcode", test::data_path("acceptance/knit/sample1.knit"), "--strict", "-o", out},
                           dir.path().string());
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto calls = read_trace(slurp(log));
  REQUIRE(!calls.empty());

  // The rename onto the output names a temporary in the same folder.
  std::size_t publish = calls.size();
  std::string tmp;
  for (std::size_t i = 0; i < calls.size(); ++i) {
    const auto& c = calls[i];
    if ((c.name == "rename" || c.name == "renameat" || c.name == "renameat2") &&
        c.args.find("\"" + out + "\"") != std::string::npos) {
      publish = i;
      const auto q = c.args.find('"');
      tmp = c.args.substr(q + 1, c.args.find('"', q + 1) - q - 1);
    }
  }
  INFO(slurp(log));
  REQUIRE(publish < calls.size());
  REQUIRE(tmp.rfind(dir.path().string() + "/", 0) == 0);

  // The temporary was opened, and fsynced on that descriptor before the rename.
  CHECK(flushed_before(calls, tmp, publish));

  // After the rename, the folder itself is opened and fsynced (so the new name survives a crash).
  CHECK(folder_flushed_after(calls, publish, dir.path().string()));
}

TEST_CASE("outputs: every output of a compile is flushed before any is renamed, their folder after", "[outputs][durability]") {
  TempDir dir("durable-set");
  const std::string out = dir.file("out"), log = dir.file("strace.log");
  const auto r = test::run({"/usr/bin/strace", "-f", "-qq", "-o", log, "-E",
                            "ASAN_OPTIONS=detect_leaks=0:halt_on_error=1:abort_on_error=1", "-e",
                            "trace=openat,fsync,fdatasync,rename,renameat,renameat2,linkat", test::weave_exe(),
                            "compile", test::source_path("examples/hemisphere.weave"), "-o", out, "-q", "--no-predict"},
                           dir.path().string());
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto calls = read_trace(slurp(log));
  INFO(slurp(log));

  // Each rename into out/ names a temporary; the first one's line bounds every flush.
  std::vector<std::string> temporaries;
  std::size_t first_rename = calls.size();
  for (std::size_t i = 0; i < calls.size(); ++i) {
    const auto& c = calls[i];
    if ((c.name == "rename" || c.name == "renameat" || c.name == "renameat2") && c.args.find("\"" + out + "/") != std::string::npos) {
      first_rename = std::min(first_rename, i);
      const auto q = c.args.find('"');
      temporaries.push_back(c.args.substr(q + 1, c.args.find('"', q + 1) - q - 1));
    }
  }
  REQUIRE(temporaries.size() >= 7);  // .wcode .knit .wif .png .jacquard.png .html .report.json
  for (const std::string& tmp : temporaries) {
    INFO(tmp);
    // Each fsync may run on a thread of its own: it must have returned before the first rename.
    CHECK(flushed_before(calls, tmp, first_rename));
  }

  // After the renames, the folder is opened and fsynced.
  CHECK(folder_flushed_after(calls, first_rename, out));
}
