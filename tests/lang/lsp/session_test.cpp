// Raw JSON-RPC sessions replayed through the real `weave lsp` over its stdin and stdout, malformed frames included.
#include <catch2/catch.hpp>

#include <filesystem>
#include <random>

#include "../../runtime/process.hpp"
#include "data_path.hpp"
#include "slurp.hpp"
#include "weave/lsp/transport.hpp"

namespace {

using weave::lsp::json;

std::string framed(const std::string& body) { return "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body; }
std::string msg(const json& j) { return framed(j.dump()); }
std::string req(int id, const std::string& method, json params = json::object()) {
  return msg({{"jsonrpc", "2.0"}, {"id", id}, {"method", method}, {"params", std::move(params)}});
}
std::string note(const std::string& method, json params = json::object()) {
  return msg({{"jsonrpc", "2.0"}, {"method", method}, {"params", std::move(params)}});
}
const std::string kInit = req(1, "initialize") + note("initialized");
const std::string kBye = req(999, "shutdown") + note("exit");

struct Session {
  int exit_code = -1;
  std::vector<json> frames;
  std::vector<json> errors;  // frames that are not JSON-RPC replies the reader can take
  json reply(const json& id) const {
    for (const auto& f : frames)
      if (f.contains("id") && f["id"] == id && !f.contains("method")) return f;
    return nullptr;
  }
  std::vector<json> null_id_errors() const {
    std::vector<json> out;
    for (const auto& f : frames)
      if (f.contains("id") && f["id"].is_null()) out.push_back(f);
    return out;
  }
};

// Runs `weave lsp` with `input` as its whole standard input and reads every frame it wrote.
Session replay(const std::string& name, const std::string& input) {
  const std::string dir = (std::filesystem::current_path() / ("lsp-session-" + name)).string();
  std::filesystem::create_directories(dir);
  const auto r = weave::test::run({weave::test::weave_exe(), "lsp", "--no-compile-on-save"}, dir, input);
  Session s;
  s.exit_code = r.exit_code;
  weave::lsp::FrameReader reader;
  reader.feed(r.out);
  while (auto f = reader.next()) {
    REQUIRE(f->error == 0);  // the server writes only well-formed frames
    s.frames.push_back(f->message);
  }
  CHECK(reader.buffered() == 0);
  return s;
}

json open_params(const std::string& uri, const std::string& text) {
  return {{"textDocument", {{"uri", uri}, {"languageId", "weave"}, {"version", 1}, {"text", text}}}};
}

}  // namespace

TEST_CASE("lsp session: the lifecycle, with exit code 0 after shutdown and 1 without", "[lsp][cli]") {
  Session s = replay("lifecycle", req(1, "textDocument/hover") + kInit + req(2, "weave/unknown") + note("weave/unknown") +
                                      note("$/setTrace", {{"value", "off"}}) + kBye);
  CHECK(s.exit_code == 0);
  CHECK(s.reply(1)["error"]["code"] == weave::lsp::server_not_initialized);
  CHECK(s.reply(1)["result"].is_null());
  CHECK(s.reply(2)["error"]["code"] == weave::lsp::method_not_found);
  CHECK(s.reply(999)["result"].is_null());
  CHECK(s.frames.size() == 4);  // nothing for the notifications
  CHECK(replay("no-shutdown", kInit + note("exit")).exit_code == 1);
  CHECK(replay("eof", kInit).exit_code == 1);
}

TEST_CASE("lsp session: malformed frames get JSON-RPC errors and the session goes on", "[lsp][cli]") {
  const std::string uri = "file:///tmp/weave-lsp-session/a.weave";
  const std::string input = kInit + "Content-Length: twelve\r\n\r\n" + "Content-Type: application/json\r\n\r\n" +
                            framed("{\"jsonrpc\": \"2.0\", \"id\": 3, ") + framed("[1, 2]") + framed("\"just a string\"") +
                            msg({{"jsonrpc", "2.0"}, {"id", 4}, {"method", 5}}) +
                            msg({{"jsonrpc", "1.0"}, {"id", 5}, {"method", "shutdown"}}) +
                            msg({{"jsonrpc", "2.0"}, {"id", {{"no", "object ids"}}}, {"method", "shutdown"}}) +
                            msg({{"jsonrpc", "2.0"}, {"id", 6}, {"method", "textDocument/hover"}, {"params", "text"}}) +
                            note("textDocument/didOpen", open_params(uri, "piece p {\n  surface = hemisphere(radius = 1 cm)\n}\n")) +
                            req(7, "textDocument/hover", {{"textDocument", {{"uri", uri}}}, {"position", {{"line", "one"}, {"character", 0}}}}) +
                            note("textDocument/didOpen", {{"textDocument", 3}}) +
                            req(8, "textDocument/hover", {{"textDocument", {{"uri", uri}}}, {"position", {{"line", 1}, {"character", 32}}}}) +
                            kBye;
  Session s = replay("malformed", input);
  CHECK(s.exit_code == 0);
  const auto errs = s.null_id_errors();
  REQUIRE(errs.size() == 6);
  for (int i : {0, 1, 2}) CHECK(errs[i]["error"]["code"] == weave::lsp::parse_error);
  for (int i : {3, 4, 5}) CHECK(errs[i]["error"]["code"] == weave::lsp::invalid_request);
  CHECK(s.reply(4)["error"]["code"] == weave::lsp::invalid_request);
  CHECK(s.reply(5)["error"]["code"] == weave::lsp::invalid_request);
  CHECK(s.reply(6)["error"]["code"] == weave::lsp::invalid_request);
  CHECK(s.reply(7)["error"]["code"] == weave::lsp::invalid_params);
  CHECK(s.reply(8)["result"]["contents"]["value"] == "`1 cm`: length = 10 mm");
}

TEST_CASE("lsp session: a cancelled request is answered RequestCancelled", "[lsp][cli]") {
  const std::string uri = "file:///tmp/weave-lsp-session/c.weave";
  Session s = replay("cancel", kInit + note("textDocument/didOpen", open_params(uri, "piece p {}\n")) +
                                   req(2, "textDocument/documentSymbol", {{"textDocument", {{"uri", uri}}}}) +
                                   note("$/cancelRequest", {{"id", 2}}) + kBye);
  CHECK(s.reply(2)["error"]["code"] == weave::lsp::request_cancelled);
}

TEST_CASE("lsp session: an oversized Content-Length is refused without reading the body", "[lsp][cli]") {
  Session s = replay("oversized", kInit + "Content-Length: 99999999999\r\n\r\n{}");
  CHECK(s.exit_code == 1);  // the input ends inside the refused body: no exit came
  const auto errs = s.null_id_errors();
  REQUIRE(errs.size() == 1);
  CHECK(errs[0]["error"]["message"] == "Content-Length is over the limit of 64 MiB");
}

TEST_CASE("lsp session: a 10 MB document and one of binary junk are analysed, bounded, and the server answers", "[lsp][cli]") {
  std::string big;
  while (big.size() < 10'000'000) big += "piece p {\n  surface = hemisphre(radius = 46 mm)\n}\n";
  std::mt19937 rng(24);
  std::string junk;
  for (int i = 0; i < 200000; ++i) {
    // Any code point but the surrogates, so the document is valid JSON text.
    std::uint32_t cp = rng() % 0x110000;
    if (cp >= 0xD800 && cp < 0xE000) cp = 0xFFFD;
    if (cp < 0x80) junk += static_cast<char>(cp);
    else if (cp < 0x800) junk += {static_cast<char>(0xC0 | (cp >> 6)), static_cast<char>(0x80 | (cp & 0x3F))};
    else if (cp < 0x10000)
      junk += {static_cast<char>(0xE0 | (cp >> 12)), static_cast<char>(0x80 | ((cp >> 6) & 0x3F)), static_cast<char>(0x80 | (cp & 0x3F))};
    else
      junk += {static_cast<char>(0xF0 | (cp >> 18)), static_cast<char>(0x80 | ((cp >> 12) & 0x3F)),
               static_cast<char>(0x80 | ((cp >> 6) & 0x3F)), static_cast<char>(0x80 | (cp & 0x3F))};
  }
  const std::string big_uri = "file:///tmp/weave-lsp-session/big.weave", junk_uri = "file:///tmp/weave-lsp-session/junk.weave";
  Session s = replay("big", kInit + note("textDocument/didOpen", open_params(big_uri, big)) +
                                note("textDocument/didOpen", open_params(junk_uri, junk)) +
                                req(2, "textDocument/hover", {{"textDocument", {{"uri", big_uri}}}, {"position", {{"line", 1}, {"character", 33}}}}) +
                                req(3, "textDocument/documentSymbol", {{"textDocument", {{"uri", junk_uri}}}}) +
                                req(4, "textDocument/formatting", {{"textDocument", {{"uri", junk_uri}}}}) +
                                req(5, "textDocument/completion", {{"textDocument", {{"uri", junk_uri}}}, {"position", {{"line", 3}, {"character", 3}}}}) + kBye);
  CHECK(s.exit_code == 0);
  CHECK(s.reply(2)["result"]["contents"]["value"] == "`46 mm`: length = 46 mm");
  CHECK(s.reply(3)["result"].is_array());
  CHECK(s.reply(4)["result"].is_array());
  CHECK(s.reply(5)["result"].is_array());
  int published = 0;
  for (const auto& f : s.frames)
    if (f.value("method", "") == "textDocument/publishDiagnostics") {
      ++published;
      const auto& d = f["params"]["diagnostics"];
      REQUIRE(!d.empty());
      CHECK(d.size() <= 101);
      if (f["params"]["uri"] == big_uri) CHECK_THAT(d[0]["message"].get<std::string>(), Catch::Contains("analyses recipes up to 1 MiB"));
    }
  CHECK(published == 2);
}
