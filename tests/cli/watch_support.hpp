// Test helper for `weave watch`: a two-piece chart recipe, waiting on a condition (bounded only to catch hangs), raw HTTP.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <functional>
#include <string>
#include <thread>

#include "data_path.hpp"
#include "eventually.hpp"
#include "weave/diag/atomic_file.hpp"

namespace weave::test {

/// A recipe of two chart pieces, `chart` and `second`, both on chart.knit (no geometry: fast).
inline const std::string kTwoPieces = R"(import "materials"

piece chart {
  knitmap = "chart.knit"
  stitch  = 2 mm by 1 mm
  warp    = cotton
  weft    = conductive_copper
}

piece second {
  knitmap = "chart.knit"
  stitch  = 2 mm by 1 mm
  warp    = cotton
  weft    = cotton
}
)";

/// Writes the recipe and its chart (examples/chart.knit) into `dir`.
inline void write_two_pieces(const std::string& dir) {
  diag::write_file_atomic(dir + "/two.weave", kTwoPieces);
  std::string chart;
  diag::read_file_if_exists(source_path("examples/chart.knit"), chart);
  diag::write_file_atomic(dir + "/chart.knit", chart);
}

/// A TCP connection to 127.0.0.1:port whose reads give up after 60 s of silence; -1 when refused.
inline int connect_local(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return -1;
  timeval tv{60, 0};
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

/// One raw HTTP/1.1 request with `target` exactly as given (no client normalises it); the
/// whole answer, "" when the connection failed.
inline std::string http_get(int port, const std::string& target) {
  const int fd = connect_local(port);
  if (fd < 0) return "";
  std::string answer;
  {
    const std::string req = "GET " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n";
    if (::send(fd, req.data(), req.size(), MSG_NOSIGNAL) == static_cast<ssize_t>(req.size())) {
      char buf[8192];
      for (ssize_t n; (n = ::recv(fd, buf, sizeof buf, 0)) > 0;) answer.append(buf, static_cast<std::size_t>(n));
    }
  }
  ::close(fd);
  return answer;
}

/// The status code of an HTTP answer (0 when there is none).
inline int http_status(const std::string& answer) {
  if (answer.rfind("HTTP/1.1 ", 0) != 0 || answer.size() < 12) return 0;
  return std::stoi(answer.substr(9, 3));
}

}  // namespace weave::test

namespace weave::test {

/// An open GET of a server-sent events stream: read_until() waits for a text to arrive.
class EventStream {
public:
  EventStream(int port, const std::string& target) : fd_(connect_local(port)) {
    if (fd_ >= 0) {
      const std::string req = "GET " + target + " HTTP/1.1\r\nHost: 127.0.0.1\r\n\r\n";
      ::send(fd_, req.data(), req.size(), MSG_NOSIGNAL);
    }
  }
  ~EventStream() {
    if (fd_ >= 0) ::close(fd_);
  }
  EventStream(const EventStream&) = delete;
  EventStream& operator=(const EventStream&) = delete;
  /// Reads until `text` has arrived (true) or the stream ends or stays silent for 60 s (false).
  bool read_until(const std::string& text) {
    char buf[4096];
    while (seen_.find(text) == std::string::npos) {
      const ssize_t n = fd_ < 0 ? -1 : ::recv(fd_, buf, sizeof buf, 0);
      if (n <= 0) return false;
      seen_.append(buf, static_cast<std::size_t>(n));
    }
    return true;
  }
  const std::string& seen() const { return seen_; }

private:
  int fd_;
  std::string seen_;
};

}  // namespace weave::test
