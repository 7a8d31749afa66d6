// The crash-safe job journal: append-only, checksummed records, each fsync'ed before the next command starts.
#pragma once

#include <cstddef>
#include <optional>
#include <set>
#include <string>

namespace weave::runtime {

/// What a journal file says about a job. Format (text, one record per line, each line
/// `BODY|crc32=XXXXXXXX` with the CRC-32 of BODY):
///   weave-journal 1 sha256=<hex of the W-code file> steps=<n>     (header, first line)
///   start                                                         (a run or resume began)
///   begin <stmt>                                                  (before the command's first motion)
///   done <stmt>                                                   (after its last motion)
///   ack <stmt>                                                    (an operator pause was confirmed)
///   interruption <us>                                             (machine time of a stop's park / a resume's restoring)
///   machine <boot id>                                             (the controller's boot id in this session, e.g. the MCU's nonce)
///   lost <stmt>                                                   (the in-flight command was lost in a controller reset: begun again)
/// A torn last record (no newline, or a bad checksum on the last line) is a crash while
/// appending and is dropped; a bad record followed by good ones is corruption: refused.
/// create() writes the header atomically, so weave never leaves an empty journal: an empty
/// file, or bytes without a newline that are not a prefix of this W-code's header, are
/// refused by read() (and left untouched). A torn prefix of the right header (from an
/// older weave) was cut before anything moved: it reads as `unstarted`.
struct JournalContents {
  std::string sha256;
  std::size_t steps = 0;
  std::set<std::size_t> done;          ///< statements whose command completed (or pause acknowledged)
  std::optional<std::size_t> in_flight;///< a `begin` without its `done`
  int starts = 0;                      ///< runs that used this journal
  bool torn_tail = false;              ///< a torn last record was dropped
  std::size_t good_bytes = 0;          ///< length of the valid prefix
  bool unstarted = false;              ///< no complete header: the job never started
  double interruption_s = 0;           ///< machine time of earlier interruptions (`interruption <us>` records)
  std::string boot_id;                 ///< the last `machine` record: the controller the job last ran on ("" = none)
};

class Journal {
public:
  /// Creates `path` (must not exist, or exist empty) with its header; fsyncs. Throws
  /// diag::UserError when it exists with content ("use --resume, or delete it").
  static Journal create(const std::string& path, const std::string& sha256, std::size_t steps);
  /// Reads `path` for a resume; throws diag::UserError when missing, corrupt, or written
  /// for another W-code file (header hash != `sha256`).
  static JournalContents read(const std::string& path, const std::string& sha256,
                              std::optional<std::size_t> steps = std::nullopt);
  /// Opens `path` for appending after read(), cutting a torn tail first (and writing the
  /// header with `sha256`/`steps` when the journal was unstarted).
  static Journal reopen(const std::string& path, const JournalContents& contents, const std::string& sha256,
                        std::size_t steps);

  Journal(Journal&&) noexcept;
  Journal& operator=(Journal&&) noexcept;
  Journal(const Journal&) = delete;
  ~Journal();

  void start() { append("start"); }
  void begin(std::size_t stmt) { append("begin " + std::to_string(stmt)); }
  void done(std::size_t stmt) { append("done " + std::to_string(stmt)); }
  void ack(std::size_t stmt) { append("ack " + std::to_string(stmt)); }
  /// Machine time spent on an interruption (the park of a stop, the restoring on resume),
  /// in microseconds: not job time.
  void interruption(double seconds) { append("interruption " + std::to_string(static_cast<long long>(seconds * 1e6 + 0.5))); }
  /// The controller's boot id for this session (Machine::boot_id), when it has one.
  void machine(const std::string& boot_id) { append("machine " + boot_id); }
  /// After a controller reset: the in-flight command `stmt` is void and will begin again.
  void lost(std::size_t stmt) { append("lost " + std::to_string(stmt)); }
  const std::string& path() const { return path_; }

  /// The line `body|crc32=...\n` (exposed for tests that forge journals).
  static std::string record(const std::string& body);

private:
  Journal(std::string path, int fd) : path_(std::move(path)), fd_(fd) {}
  /// Appends one record and fsyncs (fdatasync) before returning.
  void append(const std::string& body);
  std::string path_;
  int fd_ = -1;
};

}  // namespace weave::runtime
