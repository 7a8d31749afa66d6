// Test helper: a page kept open in headless Chromium and asked questions over the DevTools protocol on a pipe.
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "chromium.hpp"

namespace weave::test {

/// `url` open in `chromium --headless=new` (chromium_flags) with --remote-debugging-pipe:
/// commands go to its fd 3, answers come from its fd 4, each one JSON text ending in a NUL.
/// The page runs on its own (scripts, reloads) between questions. Bounded to 300 s by
/// `timeout`; every read gives up after 60 s of silence (only a hang gets there).
class LiveChromium {
public:
  LiveChromium(const std::string& url, const std::filesystem::path& dir) {
    std::filesystem::create_directories(dir);
    int to[2], from[2];
    if (::pipe2(to, O_CLOEXEC) != 0 || ::pipe2(from, O_CLOEXEC) != 0) return;
    std::vector<std::string> args{"timeout", "-k", "5", "300", "chromium"};
    for (auto& f : chromium_flags(dir, 900)) args.push_back(f);
    args.push_back("--remote-debugging-pipe");
    args.push_back("about:blank");
    const std::string log = (dir / "chromium.err").string();
    pid_ = ::fork();
    if (pid_ == 0) {
      ::setsid();
      // Out of the way first (a pipe may itself be fd 3 or 4), then onto 3 and 4; dup2
      // clears O_CLOEXEC on the copies.
      const int in = ::fcntl(to[0], F_DUPFD_CLOEXEC, 10), out = ::fcntl(from[1], F_DUPFD_CLOEXEC, 10);
      ::dup2(in, 3);
      ::dup2(out, 4);
      const int err = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      ::dup2(err, 2);
      ::dup2(err, 1);
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      ::execvp(argv[0], argv.data());
      ::_exit(127);
    }
    ::close(to[0]);
    ::close(from[1]);
    to_ = to[1];
    from_ = from[0];
    const nlohmann::json target = call("Target.createTarget", {{"url", url}});
    if (!target.contains("targetId")) return;
    const nlohmann::json session =
        call("Target.attachToTarget", {{"targetId", target["targetId"]}, {"flatten", true}});
    session_ = session.value("sessionId", "");
  }

  ~LiveChromium() {
    if (to_ >= 0) ::close(to_);  // Chromium quits when its pipe closes
    if (from_ >= 0) ::close(from_);
    if (pid_ > 0) {
      ::kill(-pid_, SIGKILL);  // the group this test started: Chromium and its helpers
      int status = 0;
      ::waitpid(pid_, &status, 0);
    }
  }
  LiveChromium(const LiveChromium&) = delete;
  LiveChromium& operator=(const LiveChromium&) = delete;

  /// Whether the page is open and attached.
  bool attached() const { return !session_.empty(); }

  /// The value of `expression` in the page (returnByValue), null when it threw or the page
  /// is between two documents (a reload in flight).
  nlohmann::json evaluate(const std::string& expression) {
    const nlohmann::json r =
        call("Runtime.evaluate", {{"expression", expression}, {"returnByValue", true}}, session_);
    if (!r.contains("result") || r.contains("exceptionDetails")) return nullptr;
    return r["result"].value("value", nlohmann::json());
  }

private:
  // Sends one command and returns its `result` (null on an error answer or a silent pipe).
  nlohmann::json call(const std::string& method, const nlohmann::json& params, const std::string& session = "") {
    if (to_ < 0) return nullptr;
    nlohmann::json msg{{"id", ++id_}, {"method", method}, {"params", params}};
    if (!session.empty()) msg["sessionId"] = session;
    std::string text = msg.dump();
    text.push_back('\0');
    for (std::size_t at = 0; at < text.size();) {
      const ssize_t n = ::write(to_, text.data() + at, text.size() - at);
      if (n <= 0) return nullptr;
      at += static_cast<std::size_t>(n);
    }
    for (;;) {
      std::size_t end;
      while ((end = buffered_.find('\0')) == std::string::npos) {
        pollfd p{from_, POLLIN, 0};
        char buf[65536];
        if (::poll(&p, 1, 60'000) <= 0) return nullptr;
        const ssize_t n = ::read(from_, buf, sizeof buf);
        if (n <= 0) return nullptr;
        buffered_.append(buf, static_cast<std::size_t>(n));
      }
      const nlohmann::json answer = nlohmann::json::parse(buffered_.substr(0, end), nullptr, false);
      buffered_.erase(0, end + 1);
      if (answer.is_object() && answer.value("id", -1) == id_) return answer.value("result", nlohmann::json());
    }
  }

  pid_t pid_ = -1;
  int to_ = -1, from_ = -1;
  int id_ = 0;
  std::string session_;
  std::string buffered_;
};

}  // namespace weave::test
