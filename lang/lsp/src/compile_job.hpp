// The background compile of a saved recipe: one child process, killed when a newer save or an edit makes it stale.
#pragma once

#include <string>
#include <sys/types.h>
#include <vector>

namespace weave::lsp {

class CompileJob {
public:
  /// Starts `argv` with its stdout on a pipe (stdin and stderr on /dev/null).
  CompileJob(const std::vector<std::string>& argv, std::string uri);
  /// Kills and reaps the child if it still runs.
  ~CompileJob();
  CompileJob(const CompileJob&) = delete;
  CompileJob& operator=(const CompileJob&) = delete;

  const std::string& uri() const { return uri_; }
  int fd() const { return fd_; }
  /// Reads what is available; true once the output ended and the child was reaped.
  bool read_some();
  const std::string& output() const { return output_; }
  /// The child's exit status (WEXITSTATUS), -1 when it was killed or did not start.
  int status() const { return status_; }

private:
  std::string uri_;
  pid_t pid_ = -1;
  int fd_ = -1;
  std::string output_;
  int status_ = -1;
};

}  // namespace weave::lsp
