// Test helper: run the weave executable in a scratch folder and keep its exit code, stdout and stderr.
#pragma once

#include <sys/wait.h>

#include <cstdlib>
#include <string>

#include "chromium.hpp"
#include "data_path.hpp"
#include "test_files.hpp"

namespace weave::test {

struct Run {
  int code = -1;
  std::string out, err;
};

/// `weave ARGS` (shell words) run in `s`.
inline Run run_weave(const Scratch& s, const std::string& args) {
  const std::string cmd = "cd " + shell_quote(s.dir.string()) + " && " + shell_quote(weave_exe()) + " " + args + " >" +
                          shell_quote((s / ".out").string()) + " 2>" + shell_quote((s / ".err").string());
  const int status = std::system(cmd.c_str());
  Run r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(s / ".out");
  r.err = slurp(s / ".err");
  return r;
}

}  // namespace weave::test
