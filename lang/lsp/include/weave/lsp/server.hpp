// `weave lsp`: the recipe language server, a table of LSP methods over the front end (no compiler, no CGAL here).
#pragma once

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "weave/lang/front_end.hpp"
#include "weave/lsp/transport.hpp"

namespace weave::lsp {

struct Document;
class CompileJob;
struct Library;

/// The standard library as the server reads it (its folder resolved once, the prelude's
/// declarations, the module names). Servers with the same load options may share one: it is
/// never changed after it is read.
std::shared_ptr<const Library> read_library(const lang::LoadOptions& load);

struct ServerOptions {
  lang::LoadOptions load;  ///< the stdlib the recipes are analysed with
  /// The command that compiles a saved recipe in the background, as argv before `FILE -o DIR --json`
  /// (`weave lsp` passes `/proc/self/exe compile`); empty: no background compile.
  std::vector<std::string> compile_command;
  /// `read_library(load)` read before (the fuzz target makes a server per input); null: the
  /// server reads it. Its stdlib folder is the one both the analysis and the background compile use.
  std::shared_ptr<const Library> library;
};

/// The server's state and its method table. Frames go in by batches (what the transport had
/// read at once: a `$/cancelRequest` in a batch cancels the earlier requests of that batch it
/// names, and each document changed in it is analysed and published once, after the batch);
/// frames to send come back. Never throws for what a client sends: a bad frame, params of the
/// wrong type or a recipe the front end rejects each gets its JSON-RPC error or diagnostics.
class Server {
public:
  explicit Server(ServerOptions options);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  std::vector<json> receive(const std::vector<Frame>& batch);
  /// Set once `exit` arrived: 0 after a `shutdown` request, else 1 (LSP 3.17).
  std::optional<int> exit_code() const { return exit_code_; }

  /// The background compile's output pipe to poll (-1 when none runs).
  int compile_fd() const;
  /// Reads what the background compile wrote; when it has finished, returns the diagnostics
  /// it published for the document it compiled.
  std::vector<json> on_compile_output();

private:
  struct Method;
  static const std::vector<Method>& methods();
  void handle(const json& message, const std::vector<json>& cancelled, std::vector<json>& out);
  void publish(Document& doc, std::vector<json>& out);
  Document& document(const json& params);

  json initialize(const json& params);
  json shutdown(const json& params);
  json exit(const json& params);
  json initialized(const json& params);
  json did_open(const json& params);
  json did_change(const json& params);
  json did_save(const json& params);
  json did_close(const json& params);
  json hover(const json& params);
  json completion(const json& params);
  json definition(const json& params);
  json references(const json& params);
  json document_symbol(const json& params);
  json formatting(const json& params);
  json code_action(const json& params);

  ServerOptions options_;
  std::shared_ptr<const Library> library_;
  std::map<std::string, std::unique_ptr<Document>> docs_;
  std::unique_ptr<CompileJob> job_;
  std::string scratch_;  ///< folder for the background compile's outputs
  bool initialized_ = false;
  bool shutdown_ = false;
  std::optional<int> exit_code_;
};

/// Runs `server` over file descriptors (stdin and stdout for `weave lsp`) until `exit` or the
/// end of the input; returns the exit code (1 when the input ended without shutdown and exit).
int serve(Server& server, int in_fd, int out_fd);

}  // namespace weave::lsp
