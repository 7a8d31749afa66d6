// Content-Length framing: header parsing with limits, skipping of refused frames, JSON decoding.
#include "weave/lsp/transport.hpp"

#include <algorithm>
#include <cctype>

namespace weave::lsp {

namespace {

std::string lower(std::string_view s) {
  std::string out(s);
  std::transform(out.begin(), out.end(), out.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return out;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

// The body length of a header block, or a refusal. Digits only, overflow-checked: the value
// is compared with the limit digit by digit, so `Content-Length: 99999999999999999999` is refused
// without being stored or allocated for.
Frame content_length(std::string_view header, std::size_t& length) {
  std::optional<std::size_t> found;
  while (!header.empty()) {
    const std::size_t eol = header.find('\n');
    std::string_view line = trim(header.substr(0, eol));
    header = eol == std::string_view::npos ? std::string_view() : header.substr(eol + 1);
    if (line.empty()) continue;
    const std::size_t colon = line.find(':');
    if (colon == std::string_view::npos) return {{}, parse_error, "a header line without `:`"};
    if (lower(trim(line.substr(0, colon))) != "content-length") continue;
    const std::string_view value = trim(line.substr(colon + 1));
    if (value.empty() || value.size() > 20 || !std::all_of(value.begin(), value.end(), [](char c) { return c >= '0' && c <= '9'; }))
      return {{}, parse_error, "Content-Length is not a number"};
    std::size_t n = 0;
    for (const char c : value) {
      n = n * 10 + static_cast<std::size_t>(c - '0');
      if (n > kMaxFrameBytes) {
        length = n;
        return {{}, parse_error, "Content-Length is over the limit of 64 MiB"};
      }
    }
    found = n;
  }
  if (!found) return {{}, parse_error, "a frame without a Content-Length header"};
  length = *found;
  return {};
}

}  // namespace

void FrameReader::feed(std::string_view bytes) {
  if (skip_) {
    const std::size_t n = std::min(skip_, bytes.size());
    skip_ -= n;
    bytes.remove_prefix(n);
  }
  buf_.append(bytes);
}

std::optional<Frame> FrameReader::next() {
  if (skip_) {
    const std::size_t n = std::min(skip_, buf_.size());
    skip_ -= n;
    buf_.erase(0, n);
    if (skip_) return std::nullopt;
  }
  if (!in_body_) {
    std::size_t end = buf_.find("\r\n\r\n");
    std::size_t sep = 4;
    if (end == std::string::npos) {
      end = buf_.find("\n\n");  // lenient: bare new lines
      sep = 2;
    }
    if (end == std::string::npos) {
      if (buf_.size() <= kMaxHeaderBytes) return std::nullopt;
      buf_.clear();
      return Frame{{}, parse_error, "a header block longer than 8 KiB without its blank line"};
    }
    if (end > kMaxHeaderBytes) {
      buf_.erase(0, end + sep);
      return Frame{{}, parse_error, "a header block longer than 8 KiB"};
    }
    std::size_t length = 0;
    Frame refused = content_length(std::string_view(buf_).substr(0, end), length);
    buf_.erase(0, end + sep);
    if (refused.error) {
      if (length > kMaxFrameBytes) skip_ = length;  // drop the body as it comes
      return refused;
    }
    body_ = length;
    in_body_ = true;
  }
  if (buf_.size() < body_) return std::nullopt;
  in_body_ = false;
  Frame f;
  f.message = json::parse(buf_.begin(), buf_.begin() + static_cast<std::ptrdiff_t>(body_), nullptr, false);
  buf_.erase(0, body_);
  if (f.message.is_discarded()) {
    f.message = json();
    f.error = parse_error;
    f.why = "the frame's body is not JSON";
  }
  return f;
}

std::string frame(const json& message) {
  const std::string body = message.dump(-1, ' ', false, json::error_handler_t::replace);
  return "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
}

}  // namespace weave::lsp
