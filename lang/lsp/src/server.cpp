// The method table of `weave lsp` and its lifecycle: one row per LSP method, the handlers, the stdio loop.
#include "weave/lsp/server.hpp"

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <poll.h>
#include <unistd.h>

#include <fmt/core.h>

#include "compile_job.hpp"
#include "document.hpp"

namespace weave::lsp {

namespace {

struct RpcError {
  int code;
  std::string message;
};

// Messages are built member by member: a braced list builds each pair as a two-element array
// first and copies what it names (under the fuzzer that was a fifth of the time of an input).
json response(const json& id, const char* key, json value) {
  json out = json::object();
  out["jsonrpc"] = "2.0";
  out["id"] = id;
  out[key] = std::move(value);
  return out;
}

json error_response(const json& id, int code, const std::string& message) {
  json error = json::object();
  error["code"] = code;
  error["message"] = message;
  return response(id, "error", std::move(error));
}

const std::string& string_at(const json& j, const char* key) {
  const json& v = j.at(key);
  if (!v.is_string()) throw RpcError{invalid_params, fmt::format("`{}` must be a string", key)};
  return v.get_ref<const std::string&>();
}

// A line or column of the compile's summary: a small non-negative integer, else 0.
int int_value(const json& j, const char* key) {
  const json v = j.value(key, json());
  return v.is_number_unsigned() && v.get<std::uint64_t>() < (1u << 30) ? static_cast<int>(v.get<std::uint64_t>()) : 0;
}

}  // namespace

struct Server::Method {
  std::string_view name;
  bool request;  ///< answered (a request) or not (a notification)
  json (Server::*handler)(const json& params);
};

// Every method the server implements; initialize advertises exactly these capabilities.
const std::vector<Server::Method>& Server::methods() {
  static const std::vector<Method> table{
      {"initialize", true, &Server::initialize},
      {"initialized", false, &Server::initialized},
      {"shutdown", true, &Server::shutdown},
      {"exit", false, &Server::exit},
      {"textDocument/didOpen", false, &Server::did_open},
      {"textDocument/didChange", false, &Server::did_change},
      {"textDocument/didSave", false, &Server::did_save},
      {"textDocument/didClose", false, &Server::did_close},
      {"textDocument/hover", true, &Server::hover},
      {"textDocument/completion", true, &Server::completion},
      {"textDocument/definition", true, &Server::definition},
      {"textDocument/references", true, &Server::references},
      {"textDocument/documentSymbol", true, &Server::document_symbol},
      {"textDocument/formatting", true, &Server::formatting},
      {"textDocument/codeAction", true, &Server::code_action},
  };
  return table;
}

std::shared_ptr<const Library> read_library(const lang::LoadOptions& load) { return std::make_shared<const Library>(load); }

Server::Server(ServerOptions options)
    : options_(std::move(options)), library_(options_.library ? options_.library : read_library(options_.load)) {}

Server::~Server() {
  job_.reset();
  if (!scratch_.empty()) {
    std::error_code ec;
    std::filesystem::remove_all(scratch_, ec);
  }
}

std::vector<json> Server::receive(const std::vector<Frame>& batch) {
  std::vector<json> cancelled;
  for (const Frame& f : batch)
    if (!f.error && f.message.is_object() && f.message.value("method", json()) == "$/cancelRequest" &&
        f.message.contains("params") && f.message["params"].is_object() && f.message["params"].contains("id"))
      cancelled.push_back(f.message["params"]["id"]);
  std::vector<json> out;
  for (const Frame& f : batch) {
    if (exit_code_) break;
    if (f.error) out.push_back(error_response(nullptr, f.error, f.why));
    else handle(f.message, cancelled, out);
  }
  if (!exit_code_)
    for (auto& [uri, doc] : docs_)
      if (doc->dirty) publish(*doc, out);
  return out;
}

void Server::handle(const json& message, const std::vector<json>& cancelled, std::vector<json>& out) {
  if (!message.is_object()) {
    out.push_back(error_response(nullptr, invalid_request, "a message is a JSON object"));
    return;
  }
  const bool has_id = message.contains("id");
  const json id = has_id ? message["id"] : json();
  const bool id_ok = !has_id || id.is_number_integer() || id.is_string();
  if (!message.contains("method")) {
    if (has_id && (message.contains("result") || message.contains("error"))) return;  // a reply to us: we send no requests
    out.push_back(error_response(id_ok ? id : json(), invalid_request, "a request needs a `method`"));
    return;
  }
  if (message.value("jsonrpc", json()) != "2.0" || !message["method"].is_string() || !id_ok ||
      (message.contains("params") && !message["params"].is_object() && !message["params"].is_array())) {
    out.push_back(error_response(id_ok ? id : json(), invalid_request,
                                 "not a JSON-RPC 2.0 message (`jsonrpc`: \"2.0\", a string `method`, an integer or string `id`, "
                                 "object or array `params`)"));
    return;
  }
  const std::string& name = message["method"].get_ref<const std::string&>();
  static const json no_params = json::object();
  const json& params = message.contains("params") ? message["params"] : no_params;
  const auto it = std::find_if(methods().begin(), methods().end(), [&](const Method& m) { return m.name == name; });
  const bool request = has_id;
  if (name == "exit") {
    exit_code_ = shutdown_ ? 0 : 1;
    return;
  }
  if (!request) {
    // Notifications: unknown ones (and `$/...`) are ignored, as are all before initialize and after shutdown.
    if (it == methods().end() || it->request || !initialized_ || shutdown_) return;
    try {
      (this->*(it->handler))(params);
    } catch (const RpcError&) {
    } catch (const std::exception&) {
      // A notification has no reply; a bad one changes nothing.
    }
    return;
  }
  // A request sees the documents as the notifications before it left them: their diagnostics go first.
  for (auto& [uri, doc] : docs_)
    if (doc->dirty && initialized_ && !shutdown_) publish(*doc, out);
  auto reply = [&](json result) { out.push_back(response(id, "result", std::move(result))); };
  if (std::find(cancelled.begin(), cancelled.end(), id) != cancelled.end())
    return out.push_back(error_response(id, request_cancelled, "cancelled"));
  if (it == methods().end() || !it->request) return out.push_back(error_response(id, method_not_found, "no method `" + name + "`"));
  if (!initialized_ && name != "initialize") return out.push_back(error_response(id, server_not_initialized, "initialize first"));
  if (initialized_ && name == "initialize") return out.push_back(error_response(id, invalid_request, "initialize was already called"));
  if (shutdown_) return out.push_back(error_response(id, invalid_request, "the server is shut down: only `exit` is accepted"));
  try {
    reply((this->*(it->handler))(params));
  } catch (const RpcError& e) {
    out.push_back(error_response(id, e.code, e.message));
  } catch (const json::exception& e) {
    out.push_back(error_response(id, invalid_params, std::string("bad params: ") + e.what()));
  } catch (const std::exception& e) {
    out.push_back(error_response(id, internal_error, std::string("internal error (a bug in weave): ") + e.what()));
  }
}

void Server::publish(Document& doc, std::vector<json>& out) {
  if (doc.dirty) analyse(doc, *library_);
  doc.published = lsp_diagnostics(doc);
  json params = json::object();
  params["uri"] = doc.uri;
  params["version"] = doc.version;
  params["diagnostics"] = doc.published;
  json note = json::object();
  note["jsonrpc"] = "2.0";
  note["method"] = "textDocument/publishDiagnostics";
  note["params"] = std::move(params);
  out.push_back(std::move(note));
}

Document& Server::document(const json& params) {
  const std::string& uri = string_at(params.at("textDocument"), "uri");
  const auto it = docs_.find(uri);
  if (it == docs_.end()) throw RpcError{invalid_params, "the document is not open: " + uri};
  if (it->second->dirty) analyse(*it->second, *library_);
  return *it->second;
}

json Server::initialize(const json&) {
  initialized_ = true;
  // The same for every server: built once.
  static const json result = {{"capabilities",
           {{"positionEncoding", "utf-16"},
            {"textDocumentSync", {{"openClose", true}, {"change", 2}, {"save", {{"includeText", false}}}}},
            {"hoverProvider", true},
            {"completionProvider", {{"triggerCharacters", {" ", "(", ",", "=", "\""}}}},
            {"definitionProvider", true},
            {"referencesProvider", true},
            {"documentSymbolProvider", true},
            {"documentFormattingProvider", true},
            {"codeActionProvider", {{"codeActionKinds", {"quickfix"}}}}}},
          {"serverInfo", {{"name", "weave"}}}};
  return result;
}

json Server::initialized(const json&) { return nullptr; }

json Server::shutdown(const json&) {
  shutdown_ = true;
  job_.reset();
  return nullptr;
}

json Server::exit(const json&) { return nullptr; }

json Server::did_open(const json& params) {
  const json& td = params.at("textDocument");
  auto doc = std::make_unique<Document>();
  doc->uri = string_at(td, "uri");
  doc->path = uri_to_path(doc->uri);
  doc->text = string_at(td, "text");
  if (td.contains("version") && td["version"].is_number_integer()) doc->version = td["version"].get<long long>();
  docs_[doc->uri] = std::move(doc);
  return nullptr;
}

json Server::did_change(const json& params) {
  const std::string& uri = string_at(params.at("textDocument"), "uri");
  const auto it = docs_.find(uri);
  if (it == docs_.end()) return nullptr;
  Document& doc = *it->second;
  for (const json& c : params.at("contentChanges")) {
    if (c.contains("range")) apply_change(doc.text, range_from(c["range"]), string_at(c, "text"));
    else doc.text = string_at(c, "text");
  }
  if (params["textDocument"].contains("version") && params["textDocument"]["version"].is_number_integer())
    doc.version = params["textDocument"]["version"].get<long long>();
  doc.dirty = true;
  // The saved file's compile no longer describes this text: a running one is stale.
  doc.compile.clear();
  if (job_ && job_->uri() == uri) job_.reset();
  return nullptr;
}

json Server::did_save(const json& params) {
  Document& doc = document(params);
  doc.dirty = true;  // republish (with the compile's warnings once it reports)
  job_.reset();      // latest wins
  if (options_.compile_command.empty()) return nullptr;
  if (std::any_of(doc.front.begin(), doc.front.end(), [](const diag::Diagnostic& d) { return d.severity == diag::Severity::error; }))
    return nullptr;  // the front end's errors come first
  if (scratch_.empty()) {
    const char* tmp = std::getenv("TMPDIR");
    std::string tmpl = std::string(tmp && *tmp ? tmp : "/tmp") + "/weave-lsp-XXXXXX";
    if (!::mkdtemp(tmpl.data())) return nullptr;
    scratch_ = tmpl;
  }
  std::vector<std::string> argv = options_.compile_command;
  argv.insert(argv.end(), {doc.path, "-o", scratch_, "--json"});
  // The stdlib the document was analysed with (the library's, resolved once), so that the
  // compile's diagnostics describe the same recipe as the front end's.
  if (!library_->load.stdlib_dir.empty()) argv.insert(argv.end(), {"--stdlib", library_->load.stdlib_dir});
  job_ = std::make_unique<CompileJob>(argv, doc.uri);
  return nullptr;
}

json Server::did_close(const json& params) {
  const std::string& uri = string_at(params.at("textDocument"), "uri");
  if (job_ && job_->uri() == uri) job_.reset();
  docs_.erase(uri);
  return nullptr;
}

int Server::compile_fd() const { return job_ ? job_->fd() : -1; }

std::vector<json> Server::on_compile_output() {
  std::vector<json> out;
  if (!job_ || !job_->read_some()) return out;
  const auto it = docs_.find(job_->uri());
  if (it != docs_.end() && !exit_code_) {
    Document& doc = *it->second;
    doc.compile.clear();
    const json summary = json::parse(job_->output(), nullptr, false);
    if (summary.is_object() && summary.contains("diagnostics") && summary["diagnostics"].is_array()) {
      for (const json& d : summary["diagnostics"]) {
        if (!d.is_object() || d.value("file", "") != doc.path) continue;
        const std::string sev = d.value("severity", "");
        diag::Diagnostic diag = diag::Diagnostic::at(
            sev == "error" ? diag::Severity::error : sev == "warning" ? diag::Severity::warning : diag::Severity::note,
            diag::Location{doc.path, int_value(d, "line"), int_value(d, "column")}, d.value("message", ""));
        const bool known = std::any_of(doc.front.begin(), doc.front.end(), [&](const diag::Diagnostic& f) {
          return f.message == diag.message && f.where.line == diag.where.line;
        });
        if (!known) doc.compile.push_back(std::move(diag));
      }
    } else {
      doc.compile.push_back(diag::Diagnostic::at(diag::Severity::warning, diag::Location{doc.path, 1, 0},
                                                 fmt::format("the background compile gave no summary (exit status {})", job_->status())));
    }
    publish(doc, out);
  }
  job_.reset();
  return out;
}

json Server::hover(const json& p) { return lsp::hover(document(p), *library_, position_from(p.at("position"))); }
json Server::completion(const json& p) { return lsp::completion(document(p), *library_, position_from(p.at("position"))); }
json Server::definition(const json& p) { return lsp::definition(document(p), *library_, position_from(p.at("position"))); }
json Server::references(const json& p) {
  const bool decl = p.contains("context") && p["context"].is_object() && p["context"].value("includeDeclaration", false);
  return lsp::references(document(p), *library_, position_from(p.at("position")), decl);
}
json Server::document_symbol(const json& p) { return document_symbols(document(p)); }
json Server::formatting(const json& p) { return lsp::formatting(document(p)); }
json Server::code_action(const json& p) { return code_actions(document(p), range_from(p.at("range"))); }

int serve(Server& server, int in_fd, int out_fd) {
  std::signal(SIGPIPE, SIG_IGN);  // a client gone: write() fails with EPIPE and the loop ends
  FrameReader reader;
  std::vector<char> buf(1u << 20);
  auto send = [&](const std::vector<json>& messages) {
    for (const json& m : messages) {
      const std::string bytes = frame(m);
      for (std::size_t done = 0; done < bytes.size();) {
        const ssize_t n = ::write(out_fd, bytes.data() + done, bytes.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return false;
        done += static_cast<std::size_t>(n);
      }
    }
    return true;
  };
  for (;;) {
    pollfd fds[2] = {{in_fd, POLLIN, 0}, {server.compile_fd(), POLLIN, 0}};
    const int n = ::poll(fds, fds[1].fd >= 0 ? 2 : 1, -1);
    if (n < 0) {
      if (errno == EINTR) continue;
      return 1;
    }
    if (fds[1].fd >= 0 && fds[1].revents) {
      if (!send(server.on_compile_output())) return 1;
    }
    if (!fds[0].revents) continue;
    const ssize_t got = ::read(in_fd, buf.data(), buf.size());
    if (got < 0 && errno == EINTR) continue;
    if (got <= 0) return server.exit_code().value_or(1);  // the client went away without `exit`
    reader.feed(std::string_view(buf.data(), static_cast<std::size_t>(got)));
    std::vector<Frame> batch;
    while (auto f = reader.next()) batch.push_back(std::move(*f));
    if (!batch.empty() && !send(server.receive(batch))) return 1;
    if (server.exit_code()) return *server.exit_code();
  }
}

}  // namespace weave::lsp
