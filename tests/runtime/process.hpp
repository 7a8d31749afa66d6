// Test helper: run the built `weave` in a child process (own session, no terminal), capture its output, or kill it.
#pragma once

#include <csignal>
#include <fcntl.h>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

#include "data_path.hpp"
#include "temp_dir.hpp"
#include "weave/diag/atomic_file.hpp"

namespace weave::test {

struct ProcessResult {
  int exit_code = -1;   ///< exit status, or -signal when killed
  std::string out;
  std::string err;
};

/// Starts `args` (args[0] is the program) with stdin from `stdin_path` ("" = /dev/null),
/// stdout/stderr into the given files, in a new session so that it has no controlling
/// terminal (prompts cannot reach the developer's terminal). `env` entries ("NAME=value") are
/// added to the child's environment. Returns the pid.
inline pid_t spawn(const std::vector<std::string>& args, const std::string& out_path, const std::string& err_path,
                   const std::string& stdin_path = "", const std::vector<std::string>& env = {}) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setsid();
    for (const auto& e : env) ::putenv(const_cast<char*>(e.c_str()));
    const int in = ::open(stdin_path.empty() ? "/dev/null" : stdin_path.c_str(), O_RDONLY);
    const int out = ::open(out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err = ::open(err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(in, 0);
    ::dup2(out, 1);
    ::dup2(err, 2);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    ::_exit(127);
  }
  return pid;
}

inline int wait_exit(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return -WTERMSIG(status);
  return -1;
}

/// Whether `pid` (a child) has exited, without reaping it (wait_exit still returns its status).
inline bool has_exited(pid_t pid) {
  siginfo_t info{};
  info.si_pid = 0;
  if (::waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) != 0) return true;
  return info.si_pid == pid;
}

/// Runs to completion and returns exit code and output. `dir` holds the capture files; `env` as for spawn().
inline ProcessResult run(const std::vector<std::string>& args, const std::string& dir, const std::string& stdin_text = "",
                         const std::vector<std::string>& env = {}) {
  std::string in_path;
  if (!stdin_text.empty()) {
    in_path = dir + "/stdin.txt";
    diag::write_file_atomic(in_path, stdin_text);
  }
  const pid_t pid = spawn(args, dir + "/out.txt", dir + "/err.txt", in_path, env);
  ProcessResult r;
  r.exit_code = wait_exit(pid);
  diag::read_file_if_exists(dir + "/out.txt", r.out);
  diag::read_file_if_exists(dir + "/err.txt", r.err);
  return r;
}

/// `weave ARGS` run to completion in `dir` (which also holds the capture files), `stdin_text` on its stdin.
inline ProcessResult run_weave(const TempDir& dir, std::vector<std::string> args, const std::string& stdin_text = "",
                               const std::vector<std::string>& env = {}) {
  args.insert(args.begin(), weave_exe());
  return run(args, dir.path().string(), stdin_text, env);
}

}  // namespace weave::test
