// Content-Length framing: split and joined frames, refused headers and bodies, resynchronisation.
#include <catch2/catch.hpp>

#include "weave/lsp/transport.hpp"

using weave::lsp::Frame;
using weave::lsp::FrameReader;
using weave::lsp::json;

namespace {

std::vector<Frame> drain(FrameReader& r) {
  std::vector<Frame> out;
  while (auto f = r.next()) out.push_back(std::move(*f));
  return out;
}

std::string framed(const std::string& body) { return "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body; }

}  // namespace

TEST_CASE("lsp transport: frames arrive whole whatever the pieces they are read in", "[lsp]") {
  const std::string bytes = framed(R"({"a":1})") + framed(R"({"b":"\u00e9"})");
  FrameReader r;
  std::vector<Frame> got;
  for (const char c : bytes) {
    r.feed(std::string_view(&c, 1));
    for (auto& f : drain(r)) got.push_back(std::move(f));
  }
  REQUIRE(got.size() == 2);
  CHECK(got[0].message == json{{"a", 1}});
  CHECK(got[1].message["b"] == "\xC3\xA9");
  CHECK(r.buffered() == 0);
}

TEST_CASE("lsp transport: a bad header is refused and the next frame still read", "[lsp]") {
  FrameReader r;
  r.feed("Content-Length: abc\r\n\r\n" + framed("{}") + "Content-Type: x\r\n\r\n" + framed("[1]") + "junk line\r\n\r\n" +
         "content-length: 2\r\n\r\n{}");
  const auto got = drain(r);
  REQUIRE(got.size() == 6);
  CHECK(got[0].error == weave::lsp::parse_error);
  CHECK(got[0].why == "Content-Length is not a number");
  CHECK(got[1].message == json::object());
  CHECK(got[2].why == "a frame without a Content-Length header");
  CHECK(got[3].message == json::array({1}));
  CHECK(got[4].why == "a header line without `:`");
  CHECK(got[5].message == json::object());  // the header's name in any case
  CHECK(r.buffered() == 0);
}

TEST_CASE("lsp transport: a body that is not JSON is a parse error", "[lsp]") {
  FrameReader r;
  r.feed(framed("{\"a\": ") + framed("\xFF\xFE") + framed("{}"));
  const auto got = drain(r);
  REQUIRE(got.size() == 3);
  CHECK(got[0].why == "the frame's body is not JSON");
  CHECK(got[1].error == weave::lsp::parse_error);
  CHECK(got[2].error == 0);
}

TEST_CASE("lsp transport: an oversized Content-Length is refused and its body skipped unstored", "[lsp]") {
  FrameReader r;
  const std::size_t huge = weave::lsp::kMaxFrameBytes + 10;
  r.feed("Content-Length: " + std::to_string(huge) + "\r\n\r\n");
  auto got = drain(r);
  REQUIRE(got.size() == 1);
  CHECK(got[0].why == "Content-Length is over the limit of 64 MiB");
  const std::string chunk(1u << 20, 'x');
  for (std::size_t sent = 0; sent + chunk.size() <= huge; sent += chunk.size()) {
    r.feed(chunk);
    CHECK(drain(r).empty());
    CHECK(r.buffered() == 0);  // nothing of the refused body is kept
  }
  r.feed(std::string(huge % chunk.size(), 'x') + framed("{\"after\":true}"));
  got = drain(r);
  REQUIRE(got.size() == 1);
  CHECK(got[0].message["after"] == true);
  r.feed("Content-Length: 99999999999999999999999999\r\n\r\n");
  got = drain(r);
  REQUIRE(got.size() == 1);
  CHECK(got[0].error == weave::lsp::parse_error);
}

TEST_CASE("lsp transport: a header block without its end is bounded", "[lsp]") {
  FrameReader r;
  r.feed(std::string(weave::lsp::kMaxHeaderBytes + 1, 'h'));
  const auto got = drain(r);
  REQUIRE(got.size() == 1);
  CHECK(got[0].why == "a header block longer than 8 KiB without its blank line");
  CHECK(r.buffered() == 0);
}

TEST_CASE("lsp transport: frame() writes a length in bytes and replaces invalid UTF-8", "[lsp]") {
  const std::string f = weave::lsp::frame(json{{"s", std::string("\xC3\xA9\xFF")}});
  FrameReader r;
  r.feed(f);
  const auto got = drain(r);
  REQUIRE(got.size() == 1);
  CHECK(got[0].message["s"] == "\xC3\xA9\xEF\xBF\xBD");
}
