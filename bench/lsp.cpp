// `weave lsp` diagnostics latency (issue 24): 100 edits on the largest example recipe, each timed from the
// didChange written to the publishDiagnostics of that version read, through the real binary over pipes.
// Usage: weave_bench_lsp WEAVE [EDITS]; prints a markdown section; exits 1 when p95 >= 50 ms.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <sys/wait.h>
#include <unistd.h>
#include <vector>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

namespace fs = std::filesystem;
using json = nlohmann::json;

namespace {

struct Child {
  pid_t pid = -1;
  int in = -1;   // its stdin
  int out = -1;  // its stdout
};

Child start(const std::string& weave) {
  int to[2], from[2];
  if (::pipe(to) != 0 || ::pipe(from) != 0) std::exit(2);
  Child c;
  c.pid = ::fork();
  if (c.pid == 0) {
    ::dup2(to[0], 0);
    ::dup2(from[1], 1);
    ::close(to[1]);
    ::close(from[0]);
    ::execl(weave.c_str(), weave.c_str(), "lsp", "--no-compile-on-save", static_cast<char*>(nullptr));
    ::_exit(127);
  }
  ::close(to[0]);
  ::close(from[1]);
  c.in = to[1];
  c.out = from[0];
  return c;
}

void send(const Child& c, const json& m) {
  const std::string body = m.dump();
  const std::string bytes = "Content-Length: " + std::to_string(body.size()) + "\r\n\r\n" + body;
  for (std::size_t done = 0; done < bytes.size();) {
    const ssize_t n = ::write(c.in, bytes.data() + done, bytes.size() - done);
    if (n <= 0) std::exit(2);
    done += static_cast<std::size_t>(n);
  }
}

json receive(const Child& c) {
  std::string header;
  char ch;
  while (header.size() < 4 || header.compare(header.size() - 4, 4, "\r\n\r\n") != 0) {
    if (::read(c.out, &ch, 1) != 1) std::exit(2);
    header += ch;
  }
  std::size_t n = std::stoul(header.substr(header.find(':') + 1));
  std::string body(n, '\0');
  for (std::size_t done = 0; done < n;) {
    const ssize_t r = ::read(c.out, body.data() + done, n - done);
    if (r <= 0) std::exit(2);
    done += static_cast<std::size_t>(r);
  }
  return json::parse(body);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: weave_bench_lsp WEAVE [EDITS]\n");
    return 2;
  }
  const int edits = argc > 2 ? std::atoi(argv[2]) : 100;
  // The largest example recipe, by size.
  fs::path largest;
  for (const auto& e : fs::recursive_directory_iterator(fs::path(WEAVE_SOURCE_ROOT) / "examples"))
    if (e.path().extension() == ".weave" && (largest.empty() || e.file_size() > fs::file_size(largest))) largest = e.path();
  std::ifstream in(largest);
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const std::string uri = "file://" + largest.string();

  Child c = start(argv[1]);
  send(c, {{"jsonrpc", "2.0"}, {"id", 1}, {"method", "initialize"}, {"params", json::object()}});
  receive(c);
  send(c, {{"jsonrpc", "2.0"}, {"method", "initialized"}, {"params", json::object()}});
  send(c, {{"jsonrpc", "2.0"}, {"method", "textDocument/didOpen"},
           {"params", {{"textDocument", {{"uri", uri}, {"languageId", "weave"}, {"version", 1}, {"text", text}}}}}});
  receive(c);
  // Each edit types one character at the end of the last line, or deletes it again: a user typing.
  int lines = static_cast<int>(std::count(text.begin(), text.end(), '\n'));
  std::vector<double> ms;
  for (int k = 0; k < edits; ++k) {
    const bool insert = k % 2 == 0;
    const json range = {{"start", {{"line", lines}, {"character", 0}}}, {"end", {{"line", lines}, {"character", insert ? 0 : 1}}}};
    const auto t0 = std::chrono::steady_clock::now();
    send(c, {{"jsonrpc", "2.0"}, {"method", "textDocument/didChange"},
             {"params", {{"textDocument", {{"uri", uri}, {"version", k + 2}}},
                         {"contentChanges", json::array({{{"range", range}, {"text", insert ? "#" : ""}}})}}}});
    for (;;) {
      const json m = receive(c);
      if (m.value("method", "") == "textDocument/publishDiagnostics" && m["params"]["version"] == k + 2) break;
    }
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  send(c, {{"jsonrpc", "2.0"}, {"id", 2}, {"method", "shutdown"}});
  receive(c);
  send(c, {{"jsonrpc", "2.0"}, {"method", "exit"}});
  int status = 0;
  ::waitpid(c.pid, &status, 0);
  std::sort(ms.begin(), ms.end());
  auto pct = [&](double p) { return ms[std::min(ms.size() - 1, static_cast<std::size_t>(p * static_cast<double>(ms.size())))]; };
  double load[1] = {0};
  ::getloadavg(load, 1);
  fmt::print("## Language server: diagnostics latency after an edit (issue 24)\n\n");
  fmt::print("`weave lsp` over pipes, {} ({} bytes, the largest example), {} incremental edits (type `#` at the end, delete it), "
             "each from the didChange written to its publishDiagnostics read; load average {:.1f}.\n\n",
             fs::relative(largest, WEAVE_SOURCE_ROOT).string(), text.size(), edits, load[0]);
  fmt::print("| p50 (ms) | p95 (ms) | max (ms) | goal p95 |\n|---|---|---|---|\n| {:.2f} | {:.2f} | {:.2f} | < 50 ms: {} |\n", pct(0.5),
             pct(0.95), ms.back(), pct(0.95) < 50 ? "met" : "NOT met");
  return pct(0.95) < 50 && WIFEXITED(status) && WEXITSTATUS(status) == 0 ? 0 : 1;
}
