// JSON-RPC 2.0 framing of the Language Server Protocol: `Content-Length` headers, bounded, with nothing about recipes.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace weave::lsp {

using json = nlohmann::json;

/// JSON-RPC error codes (JSON-RPC 2.0 and LSP 3.17).
enum ErrorCode : int {
  parse_error = -32700,
  invalid_request = -32600,
  method_not_found = -32601,
  invalid_params = -32602,
  internal_error = -32603,
  server_not_initialized = -32002,
  request_cancelled = -32800,
};

/// The largest frame body accepted; a longer `Content-Length` is refused before anything is allocated.
inline constexpr std::size_t kMaxFrameBytes = 64u << 20;
/// The longest header block (all header lines) accepted.
inline constexpr std::size_t kMaxHeaderBytes = 8u << 10;

/// One frame read from the stream: a JSON value, or why the frame was refused (then `error`
/// is a JSON-RPC code and `why` says what was wrong; the reader has already skipped it).
struct Frame {
  json message;
  int error = 0;
  std::string why;
};

/// Splits a byte stream into frames. Bytes go in with feed() in pieces of any size; next()
/// returns each complete frame once. A refused header is skipped up to its blank line, a body
/// over kMaxFrameBytes is skipped as it arrives (never stored), so one bad frame never stalls
/// the ones after it. Memory is bounded by kMaxHeaderBytes + kMaxFrameBytes + one feed().
class FrameReader {
public:
  void feed(std::string_view bytes);
  std::optional<Frame> next();
  /// Bytes held that do not form a whole frame yet.
  std::size_t buffered() const { return buf_.size(); }

private:
  std::string buf_;
  std::size_t body_ = 0;     ///< length of the body being waited for (when in_body_)
  bool in_body_ = false;
  std::size_t skip_ = 0;     ///< bytes of a refused body still to drop
};

/// `message` as one frame: `Content-Length: N\r\n\r\n` and the JSON (invalid UTF-8 replaced).
std::string frame(const json& message);

}  // namespace weave::lsp
