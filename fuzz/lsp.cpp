// Fuzz target `lsp`: a byte stream through the language server's framing and method table; nothing may escape or crash.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "fuzz_support.hpp"
#include "weave/lsp/server.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace weave::lsp;
  // The input is what a client writes after `initialize`, read in pieces of varying size (the
  // first byte picks them), so that split headers and bodies and batches with cancellations occur.
  Server server(ServerOptions{});
  FrameReader reader;
  reader.feed(frame({{"jsonrpc", "2.0"}, {"id", 0}, {"method", "initialize"}, {"params", json::object()}}));
  const std::string text = weave::fuzz::text_of(data, size);
  const std::size_t piece = size ? 1 + static_cast<unsigned char>(text[0]) * 8 : 1;
  for (std::size_t at = 0; at < text.size() && !server.exit_code(); at += piece) {
    reader.feed(std::string_view(text).substr(at, piece));
    std::vector<Frame> batch;
    while (auto f = reader.next()) batch.push_back(std::move(*f));
    for (const json& out : server.receive(batch))
      if (!out.is_object() || out.value("jsonrpc", "") != "2.0") std::abort();  // every reply is JSON-RPC
    if (reader.buffered() > kMaxHeaderBytes + kMaxFrameBytes + piece) std::abort();  // the reader's bound
  }
  return 0;
}
