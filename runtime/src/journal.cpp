// Journal records: writing with fdatasync, reading with torn-tail tolerance and corruption detection.
#include "weave/runtime/journal.hpp"

#include <cerrno>
#include <charconv>
#include <cstring>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <vector>

#include <fmt/core.h>

#include "weave/diag/atomic_file.hpp"
#include "weave/diag/diagnostics.hpp"
#include "weave/runtime/digest.hpp"

namespace weave::runtime {

namespace {

constexpr std::size_t kMaxInterruptionUs = 86400ull * 1000000;  ///< a day of machine time

[[noreturn]] void os_fail(const std::string& what, const std::string& path) {
  throw diag::UserError(fmt::format("cannot {} journal {}: {}", what, path, std::strerror(errno)));
}

void write_all(int fd, const std::string& s, const std::string& path) {
  std::size_t off = 0;
  while (off < s.size()) {
    const ssize_t n = ::write(fd, s.data() + off, s.size() - off);
    if (n < 0) {
      if (errno == EINTR) continue;
      os_fail("append to", path);
    }
    off += static_cast<std::size_t>(n);
  }
}

std::optional<std::size_t> parse_index(std::string_view v) {
  std::size_t n = 0;
  auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), n);
  if (ec != std::errc() || p != v.data() + v.size() || v.empty()) return std::nullopt;
  return n;
}

/// BODY of a record line, or nullopt when its checksum does not match.
std::optional<std::string> checked_body(std::string_view line) {
  const auto bar = line.rfind("|crc32=");
  if (bar == std::string_view::npos) return std::nullopt;
  const std::string_view body = line.substr(0, bar);
  const std::string_view hex = line.substr(bar + 7);
  if (hex.size() != 8) return std::nullopt;
  std::uint32_t want = 0;
  auto [p, ec] = std::from_chars(hex.data(), hex.data() + hex.size(), want, 16);
  if (ec != std::errc() || p != hex.data() + hex.size() || want != crc32(body)) return std::nullopt;
  return std::string(body);
}

}  // namespace

std::string Journal::record(const std::string& body) { return fmt::format("{}|crc32={:08x}\n", body, crc32(body)); }

Journal Journal::create(const std::string& path, const std::string& sha256, std::size_t steps) {
  struct stat st {};
  const bool exists = ::stat(path.c_str(), &st) == 0;
  if (exists && S_ISDIR(st.st_mode))
    throw diag::UserError(fmt::format("journal {} is a folder, not a file: give the journal a file name (e.g. {}/job.journal)",
                                      path, path));
  if (exists && !S_ISREG(st.st_mode))
    throw diag::UserError(fmt::format("journal {} is not a regular file (a device or pipe): the journal is flushed to disk "
                                      "and read back by --resume, so give it a file name",
                                      path));
  if (exists && st.st_size > 0)
    throw diag::UserError(fmt::format(
        "journal {} already exists: pass --resume to continue that job, or delete the file to start over", path));
  // The header appears atomically (temporary file, fsync, rename, fsync of the directory):
  // weave never leaves an empty or half-written journal behind, so one found on --resume
  // is not ours.
  diag::write_file_atomic(path, record(fmt::format("weave-journal 1 sha256={} steps={}", sha256, steps)));
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd < 0) os_fail("open", path);
  Journal j(path, fd);
  return j;
}

JournalContents Journal::read(const std::string& path, const std::string& sha256, std::optional<std::size_t> steps) {
  std::string text;
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
    throw diag::UserError(fmt::format("journal {} is a folder, not a journal file: pass the journal file itself", path));
  if (!diag::read_input_if_exists(path, diag::InputKind::journal, text))
    throw diag::UserError(fmt::format("nothing to resume: journal {} does not exist (run without --resume to start)", path));
  JournalContents c;
  std::vector<std::pair<std::size_t, std::string_view>> lines;  // (end offset incl. newline, line)
  std::size_t pos = 0;
  while (pos < text.size()) {
    const auto nl = text.find('\n', pos);
    if (nl == std::string::npos) {
      c.torn_tail = true;  // a record cut short by a crash while appending
      break;
    }
    lines.emplace_back(nl + 1, std::string_view(text).substr(pos, nl - pos));
    pos = nl + 1;
  }
  auto corrupt = [&](std::size_t i, const std::string& why) {
    return diag::UserError(fmt::format("journal {} is corrupt at record {}: {} (it cannot be resumed safely; "
                                       "inspect the machine, delete the journal and start the job again)",
                                       path, i + 1, why));
  };
  if (text.empty())
    throw diag::UserError(fmt::format("journal {} is empty: no job was recorded in it, so there is nothing to "
                                      "resume; run without --resume to start the job (it reuses the empty file)",
                                      path));
  if (lines.empty()) {
    // Cut while its header was being written: nothing can have moved yet. Only a prefix
    // of this W-code's own header qualifies; anything else is not our journal.
    const std::string header = steps ? record(fmt::format("weave-journal 1 sha256={} steps={}", sha256, *steps))
                                     : fmt::format("weave-journal 1 sha256={} steps=", sha256);
    const bool prefix = text.size() <= header.size() ? header.compare(0, text.size(), text) == 0
                                                     : !steps && text.compare(0, header.size(), header) == 0;
    if (!prefix)
      throw diag::UserError(fmt::format(
          "journal {} is not a weave journal of this W-code file ({} bytes without a complete record that do not "
          "begin its header): it is left untouched; pass the right --journal, or delete the file to start over",
          path, text.size()));
    c.unstarted = true;
    c.torn_tail = true;
    return c;
  }
  std::optional<std::size_t> last_done;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    auto body = checked_body(lines[i].second);
    if (!body) {
      if (i + 1 == lines.size() && i > 0) {
        c.torn_tail = true;
        break;
      }
      throw corrupt(i, "checksum mismatch");
    }
    c.good_bytes = lines[i].first;
    const std::string_view b = *body;
    if (i == 0) {
      const std::string prefix = "weave-journal 1 sha256=";
      if (b.substr(0, prefix.size()) != prefix) throw corrupt(i, "not a weave journal header");
      const auto sp = b.find(" steps=", prefix.size());
      if (sp == std::string_view::npos) throw corrupt(i, "header without steps");
      c.sha256 = std::string(b.substr(prefix.size(), sp - prefix.size()));
      auto n_steps = parse_index(b.substr(sp + 7));
      if (!n_steps) throw corrupt(i, "header with a bad step count");
      c.steps = *n_steps;
      if (c.sha256 != sha256)
        throw diag::UserError(fmt::format("journal {} belongs to another W-code file (sha256 {}, this file is {}): "
                                          "resume with the file the job was started with",
                                          path, c.sha256, sha256));
      continue;
    }
    const auto sp = b.find(' ');
    const std::string_view kind = b.substr(0, sp);
    if (kind == "start" && sp == std::string_view::npos) {
      ++c.starts;
      continue;
    }
    if (kind == "machine") {
      const std::string_view id = sp == std::string_view::npos ? std::string_view() : b.substr(sp + 1);
      if (id.empty() || id.size() > 64 || id.find_first_not_of("0123456789abcdef") != std::string_view::npos)
        throw corrupt(i, "a `machine` record without a boot id in hex");
      c.boot_id = std::string(id);
      continue;
    }
    auto idx = sp == std::string_view::npos ? std::nullopt : parse_index(b.substr(sp + 1));
    if (!idx) throw corrupt(i, "unknown record");
    if (kind == "interruption") {
      if (c.in_flight) throw corrupt(i, fmt::format("interruption while {} is in flight", *c.in_flight));
      // One park, restoring or re-homing: seconds to minutes of machine time, never days.
      if (*idx > kMaxInterruptionUs)
        throw corrupt(i, fmt::format("interruption of {} s (one park or restoring takes at most {} s)",
                                     static_cast<double>(*idx) / 1e6, kMaxInterruptionUs / 1000000));
      c.interruption_s += static_cast<double>(*idx) / 1e6;
      continue;
    }
    // The job's commands run in order: every statement begun or acknowledged is past the last
    // one done (resume() checks that they are steps of this job).
    if (last_done && *idx <= *last_done && kind != "done" && kind != "lost" && !c.done.count(*idx))
      throw corrupt(i, fmt::format("{} {} after statement {} was done: the job runs in order", kind, *idx, *last_done));
    if (kind == "begin") {
      if (c.in_flight) throw corrupt(i, fmt::format("begin {} while {} is in flight", *idx, *c.in_flight));
      if (c.done.count(*idx)) throw corrupt(i, fmt::format("begin {} after it was done", *idx));
      c.in_flight = *idx;
    } else if (kind == "done") {
      if (c.in_flight != idx) throw corrupt(i, fmt::format("done {} without its begin", *idx));
      c.in_flight.reset();
      c.done.insert(*idx);
      last_done = *idx;
    } else if (kind == "lost") {
      if (c.in_flight != idx) throw corrupt(i, fmt::format("lost {} without its begin", *idx));
      c.in_flight.reset();
    } else if (kind == "ack") {
      if (c.in_flight) throw corrupt(i, fmt::format("ack {} while {} is in flight", *idx, *c.in_flight));
      c.done.insert(*idx);
      last_done = *idx;
    } else {
      throw corrupt(i, "unknown record");
    }
  }
  if (c.good_bytes == 0) throw diag::UserError(fmt::format("journal {} has no valid header", path));
  return c;
}

Journal Journal::reopen(const std::string& path, const JournalContents& contents, const std::string& sha256,
                        std::size_t steps) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  if (fd < 0) os_fail("open", path);
  if (::ftruncate(fd, static_cast<off_t>(contents.good_bytes)) != 0) {
    ::close(fd);
    os_fail("truncate the torn tail of", path);
  }
  Journal j(path, fd);
  if (contents.unstarted) j.append(fmt::format("weave-journal 1 sha256={} steps={}", sha256, steps));
  return j;
}

Journal::Journal(Journal&& o) noexcept : path_(std::move(o.path_)), fd_(o.fd_) { o.fd_ = -1; }
Journal& Journal::operator=(Journal&& o) noexcept {
  if (this != &o) {
    if (fd_ >= 0) ::close(fd_);
    path_ = std::move(o.path_);
    fd_ = o.fd_;
    o.fd_ = -1;
  }
  return *this;
}
Journal::~Journal() {
  if (fd_ >= 0) ::close(fd_);
}

void Journal::append(const std::string& body) {
  write_all(fd_, record(body), path_);
  if (::fdatasync(fd_) != 0) os_fail("sync", path_);
}

}  // namespace weave::runtime
