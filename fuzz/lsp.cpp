// Fuzz target `lsp`: a byte stream through the language server's framing and method table; nothing may escape or crash.
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "weave/lsp/server.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace weave::lsp;
  // What is the same for every input is made once a process (under libFuzzer and ASan each
  // allocation is dear): the `initialize` frame, the standard library as the server reads it
  // (it never changes once read), the batch's storage. The server is new for each input, so
  // that no input's verdict depends on the one before.
  static const std::string initialize =
      frame({{"jsonrpc", "2.0"}, {"id", 0}, {"method", "initialize"}, {"params", json::object()}});
  static const std::shared_ptr<const Library> library = read_library(weave::lang::LoadOptions{});
  static std::vector<Frame> batch;
  // The input is what a client writes after `initialize`, read in pieces of varying size (the
  // first byte picks them), so that split headers and bodies and batches with cancellations occur.
  ServerOptions options;
  options.library = library;
  Server server(std::move(options));
  FrameReader reader;
  reader.feed(initialize);
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::size_t piece = size ? 1 + static_cast<std::size_t>(data[0]) * 8 : 1;
  for (std::size_t at = 0; at < text.size() && !server.exit_code(); at += piece) {
    reader.feed(text.substr(at, piece));
    batch.clear();
    while (auto f = reader.next()) batch.push_back(std::move(*f));
    for (const json& out : server.receive(batch))
      if (!out.is_object() || out.value("jsonrpc", "") != "2.0") std::abort();  // every reply is JSON-RPC
    if (reader.buffered() > kMaxHeaderBytes + kMaxFrameBytes + piece) std::abort();  // the reader's bound
  }
  batch.clear();
  return 0;
}
