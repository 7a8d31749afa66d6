// `weave lsp`: the recipe language server on stdin/stdout (weave::lsp), saved recipes compiled by this same executable.
#include <memory>
#include <string>

#include <unistd.h>

#include "command.hpp"
#include "weave/lsp/server.hpp"

namespace weave::cli {

namespace {

struct LspOptions {
  std::string stdlib;
  bool compile_on_save = true;
};

int run_lsp(const LspOptions& o) {
  lsp::ServerOptions options;
  options.load.stdlib_dir = o.stdlib;
  // On save, the geometry's warnings, quickly: without the shape prediction (docs/editors.md).
  if (o.compile_on_save) options.compile_command = {"/proc/self/exe", "compile", "--no-predict"};
  lsp::Server server(std::move(options));
  return lsp::serve(server, STDIN_FILENO, STDOUT_FILENO);
}

}  // namespace

void register_lsp(Registry& r) {
  auto o = std::make_shared<LspOptions>();
  CLI::App* app = r.add("lsp",
                        "Run the language server for .weave recipes (LSP 3.17, JSON-RPC on stdin and stdout) for an "
                        "editor to start: diagnostics, quick fixes, hover, completion, definition, references, "
                        "symbols and formatting",
                        [o] { return run_lsp(*o); });
  app->add_option("--stdlib", o->stdlib, "folder of the standard library modules (default: the installed one)")
      ->type_name("DIR");
  app->add_flag("--compile-on-save,!--no-compile-on-save", o->compile_on_save,
                "on save, compile the recipe in the background (without the shape prediction) and show its geometry "
                "warnings (default: on)");
  app->footer(
      "Editors start it themselves; docs/editors.md shows Neovim, VS Code, Emacs (eglot) and Helix.\n"
      "Exit code: 0 after the client's shutdown and exit, 1 when the input ends without them.");
}

}  // namespace weave::cli
