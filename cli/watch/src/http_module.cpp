// libweave-watch-http.so: the routes of `weave watch --serve` over cpp-httplib (see http_module.hpp).
#include "http_module.hpp"

#include <atomic>
#include <cerrno>
#include <chrono>
#include <condition_variable>
#include <cstring>
#include <memory>
#include <mutex>
#include <thread>

#include <httplib.h>

namespace weave::watch::http {

namespace {

class HttplibListener final : public Listener {
public:
  explicit HttplibListener(Start& start)
      : index_(std::move(start.index)), file_(std::move(start.file)), event_(std::move(start.event)) {
    http_.new_task_queue = [] { return new httplib::ThreadPool(16); };
    http_.set_keep_alive_timeout(1);
    // The routes, in the order they are matched.
    http_.Get("/events", [this](const httplib::Request&, httplib::Response& res) { events(res); });
    http_.Get("/", [this](const httplib::Request&, httplib::Response& res) { answer(index_(), res); });
    http_.Get("/.*", [this](const httplib::Request& req, httplib::Response& res) { answer(file_(req.target), res); });
    errno = 0;
    port_ = start.port == 0 ? http_.bind_to_any_port(start.host) : (http_.bind_to_port(start.host, start.port) ? start.port : -1);
    start.error_number = errno;
  }

  ~HttplibListener() override {
    {
      std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    changed_.notify_all();
    // stop() does nothing to a server that has not started listening yet: wait until it has
    // (or has given up) so that the thread cannot start listening after the stop.
    while (thread_.joinable() && !http_.is_running() && !listened_) std::this_thread::yield();
    http_.stop();
    if (thread_.joinable()) thread_.join();
  }

  void run() {
    thread_ = std::thread([this] {
      http_.listen_after_bind();
      listened_ = true;
    });
  }

  int port() const override { return port_; }

  void publish(std::string event) override {
    {
      std::lock_guard lock(mutex_);
      event_ = std::move(event);
      ++published_;
    }
    changed_.notify_all();
  }

private:
  static void answer(Reply r, httplib::Response& res) {
    res.status = r.status;
    if (r.status == 200) res.set_header("Cache-Control", "no-store");
    res.set_content(std::move(r.body), r.type);
  }

  // GET /events: the current event at once, then each one published. A comment every 2 s keeps
  // proxies from closing an idle stream and finds a stream whose page has gone (its write fails),
  // so that it does not hold one of the server's threads for long. Ends when the server stops.
  void events(httplib::Response& res) {
    res.set_header("Cache-Control", "no-store");
    res.set_chunked_content_provider("text/event-stream", [this, sent = -1](std::size_t, httplib::DataSink& sink) mutable {
      std::unique_lock lock(mutex_);
      const auto fresh = [&] { return stopping_ || published_ != sent; };
      if (!changed_.wait_for(lock, std::chrono::seconds(2), fresh)) {
        lock.unlock();
        return sink.write(": idle\n\n", 8);
      }
      if (stopping_) return false;
      sent = published_;
      const std::string event = event_;
      lock.unlock();
      return sink.write(event.data(), event.size());
    });
  }

  std::function<Reply()> index_;
  std::function<Reply(const std::string&)> file_;
  httplib::Server http_;
  int port_ = -1;
  std::mutex mutex_;
  std::condition_variable changed_;
  std::string event_;
  int published_ = 0;  // publish() calls so far: each stream sends the latest one it has not sent
  bool stopping_ = false;
  std::atomic<bool> listened_{false};  // listen_after_bind() returned
  std::thread thread_;
};

}  // namespace

}  // namespace weave::watch::http

extern "C" __attribute__((visibility("default"))) weave::watch::http::Listener* weave_watch_http_start(
    weave::watch::http::Start& start) {
  auto listener = std::make_unique<weave::watch::http::HttplibListener>(start);
  if (listener->port() <= 0) {
    start.error = start.error_number ? std::strerror(start.error_number) : "the address is in use or not this machine's";
    return nullptr;
  }
  listener->run();
  return listener.release();
}
