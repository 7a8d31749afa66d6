// The server in process: lifecycle errors, diagnostics with related notes, features, the background compile.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <poll.h>
#include <regex>
#include <set>

#include "data_path.hpp"
#include "slurp.hpp"
#include "weave/lsp/server.hpp"

namespace {

using weave::lsp::Frame;
using weave::lsp::json;
using weave::lsp::Server;

// A client in process: requests get increasing ids; replies and notifications are kept.
struct Client {
  Server server;
  int next_id = 1;
  std::vector<json> notes;  // notifications from the server

  explicit Client(weave::lsp::ServerOptions o = {}) : server(std::move(o)) {
    request("initialize", json::object());
    notify("initialized", json::object());
  }
  std::vector<json> send(std::vector<json> messages) {
    std::vector<Frame> batch;
    for (auto& m : messages) batch.push_back(Frame{std::move(m), 0, ""});
    std::vector<json> out = server.receive(batch);
    for (const auto& m : out)
      if (m.contains("method")) notes.push_back(m);
    return out;
  }
  json request(const std::string& method, json params) {
    const int id = next_id++;
    for (const json& m : send({{{"jsonrpc", "2.0"}, {"id", id}, {"method", method}, {"params", std::move(params)}}}))
      if (m.contains("id") && m["id"] == id) return m;
    return nullptr;
  }
  void notify(const std::string& method, json params) { send({{{"jsonrpc", "2.0"}, {"method", method}, {"params", std::move(params)}}}); }
  json last_diagnostics(const std::string& uri) const {
    for (auto it = notes.rbegin(); it != notes.rend(); ++it)
      if ((*it)["method"] == "textDocument/publishDiagnostics" && (*it)["params"]["uri"] == uri) return (*it)["params"];
    return nullptr;
  }
};

std::string uri_of(const std::string& path) { return "file://" + path; }

json at(const std::string& uri, int line, int character) {
  return {{"textDocument", {{"uri", uri}}}, {"position", {{"line", line}, {"character", character}}}};
}

void open(Client& c, const std::string& uri, const std::string& text) {
  c.notify("textDocument/didOpen", {{"textDocument", {{"uri", uri}, {"languageId", "weave"}, {"version", 1}, {"text", text}}}});
}

std::set<std::string> labels(const json& reply) {
  std::set<std::string> out;
  for (const auto& i : reply["result"]) out.insert(i["label"].get<std::string>());
  return out;
}

const std::string kRecipe = weave::test::data_path("lsp/mistake.weave");

// Opens tests/data/lsp/mistake.weave; returns its URI.
std::string open_mistake(Client& c) {
  const std::string uri = uri_of(kRecipe);
  open(c, uri, weave::test::slurp(kRecipe));
  return uri;
}

}  // namespace

TEST_CASE("lsp server: requests before initialize and after shutdown are refused, exit says whether shutdown came", "[lsp]") {
  Server s({});
  auto out = s.receive({Frame{{{"jsonrpc", "2.0"}, {"id", 1}, {"method", "textDocument/hover"}, {"params", json::object()}}, 0, ""}});
  REQUIRE(out.size() == 1);
  CHECK(out[0]["error"]["code"] == weave::lsp::server_not_initialized);
  out = s.receive({Frame{{{"jsonrpc", "2.0"}, {"id", 2}, {"method", "initialize"}, {"params", json::object()}}, 0, ""},
                   Frame{{{"jsonrpc", "2.0"}, {"id", 3}, {"method", "initialize"}}, 0, ""},
                   Frame{{{"jsonrpc", "2.0"}, {"id", 4}, {"method", "shutdown"}}, 0, ""},
                   Frame{{{"jsonrpc", "2.0"}, {"id", 5}, {"method", "textDocument/hover"}}, 0, ""}});
  REQUIRE(out.size() == 4);
  CHECK(out[0]["result"]["capabilities"]["hoverProvider"] == true);
  CHECK(out[1]["error"]["code"] == weave::lsp::invalid_request);
  CHECK(out[2]["result"].is_null());
  CHECK(out[3]["error"]["code"] == weave::lsp::invalid_request);
  CHECK(!s.exit_code());
  s.receive({Frame{{{"jsonrpc", "2.0"}, {"method", "exit"}}, 0, ""}});
  CHECK(s.exit_code() == 0);
  Server t({});
  t.receive({Frame{{{"jsonrpc", "2.0"}, {"method", "exit"}}, 0, ""}});
  CHECK(t.exit_code() == 1);
}

TEST_CASE("lsp server: the capabilities advertise exactly the methods it answers", "[lsp]") {
  Client c;
  const std::string uri = open_mistake(c);
  const std::map<std::string, std::string> provider{{"hoverProvider", "textDocument/hover"},
                                                    {"completionProvider", "textDocument/completion"},
                                                    {"definitionProvider", "textDocument/definition"},
                                                    {"referencesProvider", "textDocument/references"},
                                                    {"documentSymbolProvider", "textDocument/documentSymbol"},
                                                    {"documentFormattingProvider", "textDocument/formatting"},
                                                    {"codeActionProvider", "textDocument/codeAction"}};
  Server fresh({});
  const json caps = fresh.receive({Frame{{{"jsonrpc", "2.0"}, {"id", 1}, {"method", "initialize"}}, 0, ""}})[0]["result"]["capabilities"];
  for (const auto& [key, value] : caps.items()) {
    if (key == "positionEncoding" || key == "textDocumentSync") continue;
    INFO(key);
    REQUIRE(provider.count(key));
    json params = at(uri, 0, 0);
    params["range"] = {{"start", {{"line", 0}, {"character", 0}}}, {"end", {{"line", 0}, {"character", 0}}}};
    CHECK(c.request(provider.at(key), params).contains("result"));
  }
  CHECK(caps.size() == provider.size() + 2);
  CHECK(c.request("textDocument/rename", at(uri, 0, 0))["error"]["code"] == weave::lsp::method_not_found);
}

TEST_CASE("lsp server: diagnostics carry the front end's message, range, notes and quick fix", "[lsp]") {
  Client c;
  const std::string uri = "file:///tmp/weave-lsp-test/two.weave";
  open(c, uri, "machine prototype\nmachine prototype\npiece p {\n  surface = hemisphre(radius = 4 cm)\n}\n");
  const json d = c.last_diagnostics(uri);
  REQUIRE(d.is_object());
  const json& list = d["diagnostics"];
  REQUIRE(list.size() >= 2);
  CHECK(list[0]["message"] == "a recipe selects one machine: this is the second `machine NAME` line");
  CHECK(list[0]["range"] == json{{"start", {{"line", 1}, {"character", 8}}}, {"end", {{"line", 1}, {"character", 17}}}});
  REQUIRE(list[0].contains("relatedInformation"));
  CHECK(list[0]["relatedInformation"][0]["message"] == "the first is here");
  CHECK(list[0]["relatedInformation"][0]["location"]["range"]["start"] == json{{"line", 0}, {"character", 8}});
  const auto fix = std::find_if(list.begin(), list.end(), [](const json& x) { return x.contains("data"); });
  REQUIRE(fix != list.end());
  CHECK((*fix)["data"]["replacement"] == "hemisphere");
  json params = at(uri, 3, 0);
  params["range"] = {{"start", {{"line", 3}, {"character", 0}}}, {"end", {{"line", 3}, {"character", 0}}}};
  const json actions = c.request("textDocument/codeAction", params)["result"];
  REQUIRE(actions.size() == 1);
  CHECK(actions[0]["title"] == "Replace `hemisphre` with `hemisphere`");
  CHECK(actions[0]["edit"]["changes"][uri][0]["range"] == (*fix)["range"]);
}

TEST_CASE("lsp server: the quick fix of a misspelt module keeps its quotes", "[lsp]") {
  Client c;
  const std::string uri = "file:///tmp/weave-lsp-test/imp.weave";
  open(c, uri, "import \"materils\"\n");
  json params = at(uri, 0, 0);
  params["range"] = {{"start", {{"line", 0}, {"character", 0}}}, {"end", {{"line", 0}, {"character", 0}}}};
  const json actions = c.request("textDocument/codeAction", params)["result"];
  REQUIRE(actions.size() == 1);
  const json edit = actions[0]["edit"]["changes"][uri][0];
  CHECK(edit["newText"] == "\"materials\"");
  CHECK(edit["range"] == json{{"start", {{"line", 0}, {"character", 7}}}, {"end", {{"line", 0}, {"character", 17}}}});
}

TEST_CASE("lsp server: an incremental change is analysed and published once per batch", "[lsp]") {
  Client c;
  const std::string uri = open_mistake(c);
  REQUIRE(c.last_diagnostics(uri)["diagnostics"].size() == 1);
  const std::size_t before = c.notes.size();
  auto change = [&](int version, int ch, const std::string& text) {
    return json{{"jsonrpc", "2.0"},
                {"method", "textDocument/didChange"},
                {"params", {{"textDocument", {{"uri", uri}, {"version", version}}},
                            {"contentChanges", json::array({{{"range", {{"start", {{"line", 12}, {"character", ch}}},
                                                                         {"end", {{"line", 12}, {"character", ch}}}}},
                                                             {"text", text}}})}}}};
  };
  c.send({change(2, 11, "t"), change(3, 9, "")});
  CHECK(c.notes.size() == before + 1);
  const json d = c.last_diagnostics(uri);
  CHECK(d["version"] == 3);
  CHECK(d["diagnostics"].empty());
}

TEST_CASE("lsp server: hover explains keywords, materials, machines, surfaces and quantities", "[lsp]") {
  Client c;
  const std::string uri = open_mistake(c);
  auto hover = [&](int line, int ch) {
    const json r = c.request("textDocument/hover", at(uri, line, ch));
    return r["result"].is_null() ? std::string() : r["result"]["contents"]["value"].get<std::string>();
  };
  CHECK_THAT(hover(2, 2), Catch::Contains("(keyword)"));
  CHECK_THAT(hover(2, 10), Catch::Contains("warps = 100") && Catch::Contains("reed_pitch = 2 mm"));
  CHECK_THAT(hover(4, 17), Catch::Contains("material cotton") && Catch::Contains("diameter = 0.8 mm"));
  CHECK_THAT(hover(9, 14), Catch::Contains("radius: length (0 < v <= "));
  CHECK(hover(9, 34) == "`46 mm`: length = 46 mm");
  CHECK(hover(11, 11) == "`2 mm`: length = 2 mm");
  CHECK(hover(0, 5).empty());  // a comment
}

TEST_CASE("lsp server: at most 100 diagnostics are published, then how many more", "[lsp]") {
  Client c;
  const std::string uri = "file:///tmp/weave-lsp-test/many.weave";
  std::string text = "import \"materials\"\n";
  for (int i = 0; i < 300; ++i) text += "piece p" + std::to_string(i) + " {\n  surface = hemisphre(radius = 1 cm)\n}\n";
  open(c, uri, text);
  const json d = c.last_diagnostics(uri)["diagnostics"];
  REQUIRE(d.size() == 101);
  CHECK_THAT(d[100]["message"].get<std::string>(), Catch::EndsWith("more diagnostics not shown"));
}

TEST_CASE("lsp server: hover on a quantity gives its millimetres", "[lsp]") {
  Client c;
  const std::string uri = "file:///tmp/weave-lsp-test/q.weave";
  open(c, uri, "piece p {\n  surface = hemisphere(radius = 4.5 cm)\n}\n");
  CHECK(c.request("textDocument/hover", at(uri, 1, 33))["result"]["contents"]["value"] == "`4.5 cm`: length = 45 mm");
}

TEST_CASE("lsp server: completion offers what fits where the cursor is", "[lsp]") {
  Client c;
  const std::string uri = "file:///tmp/weave-lsp-test/c.weave";
  open(c, uri, "import \"materials\"\n\npiece first {\n}\npiece p {\n  \n  surface = hemisphere()\n  stitch = 2 \n  warp = \n}\n");
  CHECK(labels(c.request("textDocument/completion", at(uri, 0, 8))).count("materials"));
  const auto top = labels(c.request("textDocument/completion", at(uri, 1, 0)));
  CHECK(top == std::set<std::string>{"import", "machine", "material", "piece"});
  const auto keys = labels(c.request("textDocument/completion", at(uri, 5, 2)));
  CHECK(keys.count("surface"));
  CHECK(keys.count("stitch"));
  CHECK(!keys.count("diameter"));
  const json params = c.request("textDocument/completion", at(uri, 6, 23))["result"];
  REQUIRE(params.size() == 1);
  CHECK(params[0]["label"] == "radius");
  CHECK_THAT(params[0]["detail"].get<std::string>(), Catch::Contains("length") && Catch::Contains("mm"));
  const auto units = labels(c.request("textDocument/completion", at(uri, 7, 13)));
  CHECK(units.count("mm"));
  CHECK(units.count("cm"));
  const auto names = labels(c.request("textDocument/completion", at(uri, 8, 9)));
  CHECK(names.count("cotton"));
  CHECK(names.count("prototype"));
  CHECK(names.count("hemisphere"));
  CHECK(names.count("first"));
}

TEST_CASE("lsp server: definition and references follow materials, parents and imports", "[lsp]") {
  Client c;
  const std::string uri = open_mistake(c);
  const json parent = c.request("textDocument/definition", at(uri, 4, 17))["result"];
  CHECK_THAT(parent["uri"].get<std::string>(), Catch::EndsWith("stdlib/materials.weave"));
  CHECK(parent["range"]["start"]["line"] == 4);  // `material cotton {`: line 5 of stdlib/materials.weave
  const json import = c.request("textDocument/definition", at(uri, 1, 10))["result"];
  CHECK_THAT(import["uri"].get<std::string>(), Catch::EndsWith("stdlib/materials.weave"));
  json params = at(uri, 13, 8);
  params["context"] = {{"includeDeclaration", true}};
  const json refs = c.request("textDocument/references", params)["result"];
  REQUIRE(refs.size() == 2);  // `material red` and `weft=red`
  CHECK(refs[0]["range"]["start"] == json{{"line", 4}, {"character", 9}});
  params["context"]["includeDeclaration"] = false;
  CHECK(c.request("textDocument/references", params)["result"].size() == 1);
}

TEST_CASE("lsp server: document symbols list machines, materials and pieces with their blocks", "[lsp]") {
  Client c;
  const std::string uri = open_mistake(c);
  const json syms = c.request("textDocument/documentSymbol", {{"textDocument", {{"uri", uri}}}})["result"];
  REQUIRE(syms.size() == 3);
  CHECK(syms[0]["name"] == "prototype");
  CHECK(syms[1]["name"] == "red");
  CHECK(syms[1]["range"]["end"] == json{{"line", 6}, {"character", 1}});
  CHECK(syms[2]["name"] == "dome");
  CHECK(syms[2]["range"]["end"]["line"] == 14);
}

TEST_CASE("lsp server: formatting is weave fmt's, and nothing for a file that does not parse", "[lsp]") {
  Client c;
  const std::string uri = open_mistake(c);
  const json edits = c.request("textDocument/formatting", {{"textDocument", {{"uri", uri}}}})["result"];
  REQUIRE(edits.size() == 1);
  CHECK_THAT(edits[0]["newText"].get<std::string>(), Catch::Contains("  weft = red\n"));
  open(c, uri, "piece {");
  CHECK(c.request("textDocument/formatting", {{"textDocument", {{"uri", uri}}}})["result"].empty());
}

TEST_CASE("lsp server: params of the wrong type are invalid params, never a crash", "[lsp]") {
  Client c;
  const std::string uri = open_mistake(c);
  CHECK(c.request("textDocument/hover", {{"textDocument", {{"uri", 7}}}})["error"]["code"] == weave::lsp::invalid_params);
  CHECK(c.request("textDocument/hover", {{"textDocument", {{"uri", uri}}}, {"position", {{"line", "x"}, {"character", 0}}}})["error"]["code"] ==
        weave::lsp::invalid_params);
  CHECK(c.request("textDocument/hover", at("file:///not/open.weave", 0, 0))["error"]["code"] == weave::lsp::invalid_params);
  CHECK(c.request("textDocument/hover", at(uri, 1 << 30, 1 << 30))["result"].is_null());
  json huge = at(uri, 0, 0);
  huge["position"]["line"] = 1e300;
  CHECK(c.request("textDocument/hover", huge)["error"]["code"] == weave::lsp::invalid_params);
  c.notify("textDocument/didChange", {{"textDocument", {{"uri", uri}}}, {"contentChanges", "nope"}});
  CHECK(c.request("textDocument/hover", at(uri, 2, 2))["result"]["contents"]["value"].is_string());
}

TEST_CASE("lsp server: every keyword of the grammar has its hover text", "[lsp]") {
  const std::string grammar = weave::test::slurp(weave::test::source_path("lang/include/weave/lang/grammar.hpp"));
  const std::regex kw(R"re(struct kw_\w+ : keyword<TAO_PEGTL_STRING\("(\w+)"\)>)re");
  std::set<std::string> words;
  for (auto it = std::sregex_iterator(grammar.begin(), grammar.end(), kw); it != std::sregex_iterator(); ++it) words.insert((*it)[1]);
  REQUIRE(words.size() > 10);
  Client c;
  const std::string uri = "file:///tmp/weave-lsp-test/k.weave";
  std::string text;
  for (const auto& w : words) text += w + "\n";
  open(c, uri, text);
  int line = 0;
  for (const auto& w : words) {
    INFO(w);
    const json r = c.request("textDocument/hover", at(uri, line++, 0))["result"];
    REQUIRE(r.is_object());
    CHECK_THAT(r["contents"]["value"].get<std::string>(), Catch::StartsWith("**" + w + "** (keyword)"));
  }
}

TEST_CASE("lsp server: on save the compile runs in the background and its notes land on the piece's line", "[lsp][compile]") {
  weave::lsp::ServerOptions o;
  o.compile_command = {weave::test::weave_exe(), "compile", "--no-predict"};
  Client c(o);
  const std::string path = weave::test::source_path("examples/triple_peak.weave");
  const std::string uri = uri_of(path);
  open(c, uri, weave::test::slurp(path));
  c.notify("textDocument/didSave", {{"textDocument", {{"uri", uri}}}});
  REQUIRE(c.server.compile_fd() >= 0);
  // A change makes the running compile stale: it is stopped at once.
  c.send({{{"jsonrpc", "2.0"}, {"method", "textDocument/didChange"},
           {"params", {{"textDocument", {{"uri", uri}, {"version", 2}}}, {"contentChanges", json::array({{{"text", weave::test::slurp(path)}}})}}}}});
  CHECK(c.server.compile_fd() < 0);
  c.notify("textDocument/didSave", {{"textDocument", {{"uri", uri}}}});
  json d;
  for (int fd; (fd = c.server.compile_fd()) >= 0;) {
    pollfd p{fd, POLLIN, 0};
    REQUIRE(::poll(&p, 1, 600000) == 1);  // bounds a hang only
    for (const json& m : c.server.on_compile_output()) d = m["params"];
  }
  REQUIRE(d.is_object());
  const auto from_compile = std::count_if(d["diagnostics"].begin(), d["diagnostics"].end(),
                                          [](const json& x) { return x["source"] == "weave compile"; });
  CHECK(from_compile > 0);
  for (const json& x : d["diagnostics"])
    if (x["source"] == "weave compile") CHECK(x["range"]["start"]["line"] == 5);  // `surface = mesh(...)`, line 6
}

TEST_CASE("lsp server: servers may share one standard library, each keeps its own documents", "[lsp]") {
  // The library given is the one analysed with: read from a folder without a prelude, every
  // document says the stdlib is missing, though the server's own load options would find it.
  weave::lang::LoadOptions nowhere;
  nowhere.stdlib_dir = weave::test::data_path("lang/no_such_stdlib");
  weave::lsp::ServerOptions missing;
  missing.library = weave::lsp::read_library(nowhere);
  Client lost(missing);
  const std::string lost_uri = open_mistake(lost);
  const json lost_d = lost.last_diagnostics(lost_uri);
  REQUIRE(lost_d.is_object());
  REQUIRE(!lost_d["diagnostics"].empty());
  CHECK_THAT(lost_d["diagnostics"][0]["message"].get<std::string>(), Catch::Contains("cannot find the standard library"));
  // Two servers on one library publish what a server reading its own publishes, byte for byte,
  // and a document one of them opens is not the other's.
  weave::lsp::ServerOptions shared;
  shared.library = weave::lsp::read_library({});
  Client own, a(shared), b(shared);
  const std::string uri = open_mistake(own);
  open_mistake(a);
  CHECK(a.last_diagnostics(uri).dump() == own.last_diagnostics(uri).dump());
  CHECK(b.last_diagnostics(uri).is_null());
  open(b, uri, "material ok { }\n");
  CHECK(a.last_diagnostics(uri).dump() == own.last_diagnostics(uri).dump());
  CHECK(b.last_diagnostics(uri).dump() != a.last_diagnostics(uri).dump());
}
