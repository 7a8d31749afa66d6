// The one reader of input files: a type check first (a regular file or a bounded stream), then at most the kind's size limit.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

namespace weave::diag {

/// What an input file holds: its name in messages and its size limit.
enum class InputKind { recipe, mesh, chart, wcode, report, profile, pin_map, state, journal };

/// "recipe", "mesh", "knitting chart", "W-code", "compile report", "machine profile", "pin map", "state file", "journal".
std::string_view input_name(InputKind kind);

/// The most bytes a file of `kind` may hold: far above any real input (a recipe 16 MiB, a mesh
/// 2 GiB, W-code and charts 1 GiB, a journal 1 GiB, a report, profile, pin map or state file 64 MiB),
/// and a bound on what an endless stream (/dev/zero, `yes |`) can make weave hold.
std::uint64_t input_limit(InputKind kind);

/// Why `path` cannot be read as an input, in plain words, checked without reading it:
/// `missing` when nothing is there; else `why` is "it is a folder, not a file", "it is a
/// device, not a file", "the name is empty", "the name contains a NUL byte", "the name is
/// too long", or the system's reason ("Permission denied"). Both empty when it can be read:
/// a regular file, a pipe or FIFO (read as a bounded stream), or "-" (standard input).
/// Never throws: it judges any text a user may write as a path.
struct InputProblem {
  bool missing = false;
  std::string why;
  explicit operator bool() const { return missing || !why.empty(); }
};
InputProblem input_problem(const std::string& path);

/// The whole file at `path` ("-": standard input, named "<stdin>"), after input_problem()
/// and with a regular file's size checked before a byte is read; a stream is read up to the
/// limit and refused beyond it. Throws UserError located at `path`: "PATH: error: cannot
/// read the <kind>: <why>" (a missing file: "it does not exist"; too big: "it is larger
/// than the N MiB a <kind> may be"), or for a regular file that changed while it was read (its
/// fstat after the last read differs from the one at open in size, mtime or inode, or the bytes
/// read are not its size at open) "PATH: error: the file changed while it was read (N bytes at
/// open, M read); read it again when the program writing it has finished". A stream has no size
/// to compare: it is read to its end. A journal (append-only, read while a run appends to it) is
/// read as its bytes at open, a consistent prefix: only one cut short while read is refused.
std::string read_input(const std::string& path, InputKind kind);

/// read_input(), but false (and `text` untouched) when `path` does not exist.
bool read_input_if_exists(const std::string& path, InputKind kind, std::string& text);

namespace testing {
/// Test hook: when non-zero, the size limit of every kind (so that a test can exceed it cheaply).
extern std::uint64_t input_limit_override;
/// Test hook: when set, called after each chunk read_input() (64 KiB) or InputFile::read_at()
/// has read, so that a test can change the file between two reads of a real descriptor.
extern std::function<void()> after_chunk;
}  // namespace testing

}  // namespace weave::diag
