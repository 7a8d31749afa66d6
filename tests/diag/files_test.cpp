// Durable files and input text: links followed, devices written through, up-front path checks, all-or-nothing sets under a failing disk, locks removed, plain JSON messages, colour rules.
#include <catch2/catch.hpp>

#include <cstdio>
#include <cstdlib>
#include <fcntl.h>
#include <filesystem>
#include <functional>
#include <optional>
#include <vector>
#include <sys/inotify.h>
#include <sys/stat.h>
#include <thread>
#include <unistd.h>

#include "weave/diag/atomic_file.hpp"
#include "weave/diag/diagnostics.hpp"
#include "weave/diag/file_text.hpp"
#include "weave/diag/input_file.hpp"
#include "weave/diag/read_input.hpp"
#include "weave/diag/source_cache.hpp"
#include "weave/diag/terminal.hpp"
#include "slurp.hpp"

using namespace weave;
namespace fs = std::filesystem;

namespace {

struct Scratch {
  fs::path dir;
  explicit Scratch(const std::string& name)
      : dir(fs::temp_directory_path() / ("weave-diag-" + std::to_string(::getpid()) + "-" + name)) {
    fs::remove_all(dir);
    fs::create_directories(dir);
  }
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  std::string file(const std::string& n) const { return (dir / n).string(); }
};

using weave::test::slurp;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const diag::UserError& e) {
    return e.diagnostics().str();
  }
  return "";
}

std::vector<std::string> names_in(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

TEST_CASE("write_file_atomic: links are followed (dangling ones too), devices written through", "[diag][files]") {
  Scratch s("links");
  fs::create_directories(s.dir / "real");
  fs::create_symlink("real/a.txt", s.dir / "dangling");
  diag::write_file_atomic(s.file("dangling"), "new\n");
  CHECK(fs::is_symlink(s.dir / "dangling"));
  CHECK(slurp(s.file("real/a.txt")) == "new\n");
  // A chain of two links, the last relative to its own folder.
  fs::create_symlink("a.txt", s.dir / "real/b");
  fs::create_symlink("real/b", s.dir / "chain");
  diag::write_file_atomic(s.file("chain"), "again\n");
  CHECK(fs::is_symlink(s.dir / "chain"));
  CHECK(fs::is_symlink(s.dir / "real/b"));
  CHECK(slurp(s.file("real/a.txt")) == "again\n");
  CHECK(diag::resolve_links(s.file("chain")) == fs::canonical(s.dir / "real/a.txt").string());
  CHECK(names_in(s.dir / "real") == std::vector<std::string>{"a.txt", "b"});
  // Devices: written in place, a write error is an error, the device stays.
  diag::write_file_atomic("/dev/null", "gone\n");
  const std::string full = error_of([] { diag::write_file_atomic("/dev/full", "x"); });
  CHECK_THAT(full, Catch::Contains("/dev/full: error: cannot write file: No space left on device"));
  CHECK(fs::is_character_file("/dev/full"));
  CHECK_THAT(error_of([&] { diag::write_file_atomic(s.dir.string(), "x"); }), Catch::Contains("Is a directory"));
}

TEST_CASE("check_output_path: folders, missing folders and devices judged before any work", "[diag][files]") {
  Scratch s("check");
  diag::check_output_path(s.file("new.json"));
  diag::check_output_path("/dev/null");
  CHECK_THAT(error_of([&] { diag::check_output_path(s.dir.string()); }), Catch::Contains("it is a folder, not a file"));
  const std::string missing = error_of([&] { diag::check_output_path(s.file("no/such/r.json")); });
  CHECK_THAT(missing, Catch::Contains("no/such/r.json: error: cannot write file: the folder") &&
                          Catch::Contains("does not exist; create it first"));
  diag::check_output_path(s.file("no/such/r.json"), /*create_folders=*/true);  // created later, at stage()
  CHECK_FALSE(fs::exists(s.dir / "no"));  // judging creates nothing
  diag::write_file_atomic(s.file("plain"), "x");
  CHECK_THAT(error_of([&] { diag::check_output_path(s.file("plain/r.json"), true); }),
             Catch::Contains("is a file, not a folder"));
  CHECK_THAT(error_of([&] { diag::check_output_path(s.file("plain/a/b.json"), true); }),
             Catch::Contains("is a file, not a folder"));
  fs::create_symlink("nowhere/x", s.dir / "dangling");
  CHECK_THAT(error_of([&] { diag::check_output_path(s.file("dangling")); }), Catch::Contains("nowhere does not exist"));
}

TEST_CASE("OutputFiles: a full disk on the last file leaves every old file and no temporary", "[diag][files]") {
  Scratch s("full-disk");
  diag::write_file_atomic(s.file("a.wcode"), "OLD a\n");
  diag::write_file_atomic(s.file("b.knit"), "OLD b\n");
  diag::testing::write_fault = [](const std::string& path) {
    return path.find("c.png") != std::string::npos ? ENOSPC : 0;
  };
  const std::string err = error_of([&] {
    diag::OutputFiles files(true);
    files.stage(s.file("a.wcode"), "NEW a\n");
    files.stage(s.file("b.knit"), "NEW b\n");
    files.stage(s.file("sub/c.png"), "NEW c\n");
    files.commit();
  });
  diag::testing::write_fault = nullptr;
  CHECK_THAT(err, Catch::Contains("sub/c.png: error: cannot write file: No space left on device"));
  CHECK(err.find(".tmp") == std::string::npos);
  CHECK(slurp(s.file("a.wcode")) == "OLD a\n");
  CHECK(slurp(s.file("b.knit")) == "OLD b\n");
  CHECK(names_in(s.dir) == std::vector<std::string>{"a.wcode", "b.knit"});  // no temporaries, the new folder gone
}

namespace {
std::size_t open_descriptors() {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator("/proc/self/fd"), fs::directory_iterator()));
}
}  // namespace

TEST_CASE("OutputFiles: a large set is written whole, and an abandoned one leaves no temporary or descriptor",
          "[diag][files]") {
  Scratch s("large-set");
  const std::size_t before = open_descriptors();
  {
    // More files than wait open for their flush at commit: the later ones are flushed when staged.
    diag::OutputFiles files(true);
    for (int k = 0; k < 150; ++k) files.stage(s.file("sub/f" + std::to_string(k)), std::string(k * 37, 'a' + k % 26));
    CHECK(open_descriptors() > before);  // the first temporaries wait open for their flush
    files.flush();
    CHECK(open_descriptors() == before);
    CHECK(names_in(s.dir / "sub").size() == 150);  // flushed, not yet renamed: the temporaries
    CHECK(!fs::exists(s.file("sub/f0")));
    files.commit();
  }
  CHECK(open_descriptors() == before);
  std::vector<std::string> names = names_in(s.dir / "sub");
  CHECK(names.size() == 150);
  for (int k = 0; k < 150; ++k) CHECK(slurp(s.file("sub/f" + std::to_string(k))) == std::string(k * 37, 'a' + k % 26));
  {
    diag::OutputFiles files(true);
    for (int k = 0; k < 100; ++k) files.stage(s.file("sub/f" + std::to_string(k)), "NEW");
    files.stage(s.file("new/g"), "NEW");
  }  // destroyed without commit
  CHECK(open_descriptors() == before);
  CHECK(names_in(s.dir / "sub") == names);  // no temporary left
  CHECK(names_in(s.dir) == std::vector<std::string>{"sub"});  // the folder it created removed
  CHECK(slurp(s.file("sub/f3")) == std::string(3 * 37, 'd'));
}

TEST_CASE("OutputFiles: the files a commit replaces are let go: no descriptor held, their blocks freed", "[diag][files]") {
  Scratch s("replaced");
  for (int k = 0; k < 12; ++k) diag::write_file_atomic(s.file("f" + std::to_string(k)), std::string(4096 + k, 'o'));
  // One old file kept open here: after the commit it is unlinked (no name left), still readable.
  const int kept = ::open(s.file("f3").c_str(), O_RDONLY | O_CLOEXEC);
  REQUIRE(kept >= 0);
  const std::size_t before = open_descriptors();
  {
    diag::OutputFiles files(true);
    for (int k = 0; k < 12; ++k) files.stage(s.file("f" + std::to_string(k)), "NEW " + std::to_string(k));
    files.stage(s.file("g"), "NEW g");  // no file there before
    files.commit();
    CHECK(open_descriptors() == before);  // every hold on a replaced file closed by the commit
  }
  struct stat st {};
  REQUIRE(::fstat(kept, &st) == 0);
  CHECK(st.st_nlink == 0);
  CHECK(st.st_size == 4096 + 3);
  ::close(kept);
  for (int k = 0; k < 12; ++k) CHECK(slurp(s.file("f" + std::to_string(k))) == "NEW " + std::to_string(k));
  CHECK(slurp(s.file("g")) == "NEW g");
  CHECK(names_in(s.dir).size() == 13);  // no temporary left
}

TEST_CASE("OutputFiles: a rename that fails inside a commit lets go of every replaced file it held, and leaves no temporary",
          "[diag][files]") {
  Scratch s("failed-rename");
  for (int k = 0; k < 5; ++k) diag::write_file_atomic(s.file("f" + std::to_string(k)), "OLD " + std::to_string(k));
  const std::size_t before = open_descriptors();
  {
    diag::OutputFiles files(true);
    for (int k = 0; k < 5; ++k) files.stage(s.file("f" + std::to_string(k)), "NEW " + std::to_string(k));
    // After the stage, f2 becomes a folder that is not empty: its rename fails, after f0's and f1's.
    fs::remove(s.file("f2"));
    fs::create_directory(s.file("f2"));
    diag::write_file_atomic(s.file("f2/inside"), "x");
    CHECK_THROWS_AS(files.commit(), diag::UserError);
    CHECK(open_descriptors() == before);  // f0's, f1's and f2's holds closed on the error path
  }
  CHECK(open_descriptors() == before);
  CHECK(slurp(s.file("f0")) == "NEW 0");
  CHECK(slurp(s.file("f3")) == "OLD 3");
  CHECK(names_in(s.dir).size() == 5);  // no temporary left
}

TEST_CASE("FileLock: the lock file is removed when let go, kept while held, and taken over after a kill",
          "[diag][files]") {
  Scratch s("lock");
  const std::string path = s.file("state.json");
  {
    diag::FileLock lock(path, "machine state file");
    CHECK(fs::exists(path + ".lock"));
    CHECK(slurp(path + ".lock") == std::to_string(::getpid()) + "\n");
  }
  CHECK_FALSE(fs::exists(path + ".lock"));
  // A stale lock file (its holder was killed) is simply taken over, then removed.
  diag::write_file_atomic(path + ".lock", "12345\n");
  { diag::FileLock lock(path, "machine state file"); }
  CHECK_FALSE(fs::exists(path + ".lock"));
  // Through a link, the lock sits beside the target; a device is not locked.
  fs::create_symlink("state.json", s.dir / "link");
  {
    diag::FileLock lock(s.file("link"), "machine state file");
    CHECK(fs::exists(path + ".lock"));
    CHECK_FALSE(fs::exists(s.file("link.lock")));
  }
  { diag::FileLock lock("/dev/null", "journal"); }
  CHECK_FALSE(fs::exists("/dev/null.lock"));
}

TEST_CASE("json_syntax_problem: plain words and escaped excerpts", "[diag][files]") {
  CHECK(diag::json_syntax_problem("", 1) == "the file is empty");
  CHECK(diag::json_syntax_problem("{\"a\": tru}", 10) == "not valid JSON at line 1, column 10, near \"}\"");
  CHECK(diag::json_syntax_problem("{\n  \"a\": 1,\n  ]", 15) == "not valid JSON at line 3, column 3, near \"]\"");
  CHECK(diag::json_syntax_problem("{\"a\": ", 7) == "not valid JSON: it ends too early (at line 1)");
  const std::string binary = diag::json_syntax_problem(std::string("\x7f" "ELF\0\0\0\0\x01\x02", 10), 1);
  CHECK(binary == "it holds binary data, not JSON text (it begins \"\\x7fELF\\x00\\x00\\x00\\x00\\x01\\x02\")");
  CHECK(diag::escaped_excerpt("ab\ncd\"\\", 0) == "\"ab\\ncd\\\"\\\\\"");
  CHECK(diag::escaped_excerpt(std::string(100, 'x'), 0, 4) == "\"xxxx\"...");
}

TEST_CASE("read_input: folders, devices, bad names and oversize files refused before reading", "[diag][files]") {
  Scratch s("read");
  using diag::InputKind;
  CHECK_THAT(error_of([&] { diag::read_input(s.dir.string(), InputKind::profile); }),
             Catch::Contains(s.dir.string() + ": error: cannot read machine profile: it is a folder, not a file"));
  CHECK_THAT(error_of([&] { diag::read_input(s.file("none"), InputKind::pin_map); }),
             Catch::Contains("none: error: cannot read pin map: it does not exist"));
  std::string text = "kept";
  CHECK_FALSE(diag::read_input_if_exists(s.file("none"), InputKind::state, text));
  CHECK(text == "kept");
  // An endless device is refused by its type, before a byte is read (else this would not end).
  for (const InputKind kind : {InputKind::recipe, InputKind::mesh, InputKind::chart, InputKind::wcode, InputKind::report,
                               InputKind::profile, InputKind::pin_map, InputKind::state, InputKind::journal})
    CHECK_THAT(error_of([&] { diag::read_input("/dev/zero", kind); }),
               Catch::Contains("/dev/zero: error: cannot read " + std::string(diag::input_name(kind)) +
                               ": it is a device, not a file"));
  CHECK_THAT(error_of([&] { diag::SourceFile::load("/dev/zero"); }), Catch::Contains("it is a device, not a file"));
  // Names no system call can take: each a located error, never an exception of another type.
  CHECK_THAT(error_of([&] { diag::read_input(s.file(std::string(400, 'a')), InputKind::recipe); }),
             Catch::Contains("cannot read recipe: the name is too long"));
  CHECK_THAT(error_of([&] { diag::read_input(std::string("a\0b", 3), InputKind::recipe); }),
             Catch::Contains("the name contains a NUL byte"));
  CHECK_THAT(error_of([&] { diag::read_input("", InputKind::recipe); }), Catch::Contains("the name is empty"));
  CHECK(diag::input_problem(s.file("none")).missing);
  CHECK(diag::input_problem(s.dir.string()).why == "it is a folder, not a file");
  CHECK(diag::input_problem(s.file("none/x")).missing);
  diag::write_file_atomic(s.file("plain"), "0123456789");
  CHECK(diag::input_problem(s.file("plain/x")).why == "a part of the path is a file, not a folder");
  CHECK_FALSE(diag::input_problem(s.file("plain")));
  // The size limit: a regular file by its size, a stream (a FIFO) by what it delivers.
  diag::testing::input_limit_override = 8;
  CHECK_THAT(error_of([&] { diag::read_input(s.file("plain"), InputKind::recipe); }),
             Catch::Contains("cannot read recipe: it is 10 bytes, more than the 8 bytes a recipe may be"));
  REQUIRE(::mkfifo(s.file("fifo").c_str(), 0600) == 0);
  std::thread writer([&] {
    const int fd = ::open(s.file("fifo").c_str(), O_WRONLY);
    if (fd < 0) return;
    (void)::write(fd, "0123456789", 10);
    ::close(fd);
  });
  const std::string stream = error_of([&] { diag::read_input(s.file("fifo"), InputKind::state); });
  writer.join();
  diag::testing::input_limit_override = 0;
  CHECK_THAT(stream, Catch::Contains("cannot read state file: it goes on past the 8 bytes a state file may be"));
  CHECK(diag::read_input(s.file("plain"), InputKind::recipe) == "0123456789");
  CHECK(diag::input_limit(InputKind::recipe) == 16u << 20);
}

TEST_CASE("InputFile: a regular file judged as read_input judges it, read in parts, short only at its end", "[diag][files]") {
  Scratch s("parts");
  using diag::InputKind;
  CHECK_THAT(error_of([&] { diag::InputFile::open_regular(s.file("none"), InputKind::mesh); }),
             Catch::Contains("none: error: cannot read mesh: it does not exist"));
  CHECK_THAT(error_of([&] { diag::InputFile::open_regular(s.dir.string(), InputKind::mesh); }),
             Catch::Contains("cannot read mesh: it is a folder, not a file"));
  CHECK_THAT(error_of([&] { diag::InputFile::open_regular("/dev/zero", InputKind::mesh); }),
             Catch::Contains("/dev/zero: error: cannot read mesh: it is a device, not a file"));
  diag::write_file_atomic(s.file("plain"), "0123456789");
  diag::testing::input_limit_override = 8;
  const std::string big = error_of([&] { diag::InputFile::open_regular(s.file("plain"), InputKind::mesh); });
  diag::testing::input_limit_override = 0;
  CHECK_THAT(big, Catch::Contains("cannot read mesh: it is 10 bytes, more than the 8 bytes a mesh may be"));
  // A stream is not a regular file: nothing, at once, with no writer there (read_input reads it).
  REQUIRE(::mkfifo(s.file("fifo").c_str(), 0600) == 0);
  CHECK_FALSE(diag::InputFile::open_regular(s.file("fifo"), InputKind::mesh).has_value());
  CHECK_FALSE(diag::InputFile::open_regular("-", InputKind::mesh).has_value());
  std::optional<diag::InputFile> in = diag::InputFile::open_regular(s.file("plain"), InputKind::mesh);
  REQUIRE(in);
  CHECK(in->size() == 10);
  char buf[8] = {};
  CHECK(in->read_at(3, buf, 4) == 4);
  CHECK(std::string(buf, 4) == "3456");
  CHECK(in->read_at(6, buf, 8) == 4);  // the end
  CHECK(std::string(buf, 4) == "6789");
  CHECK(in->read_at(10, buf, 8) == 0);
  const diag::InputFile moved = std::move(*in);
  CHECK(moved.read_at(0, buf, 2) == 2);
  CHECK(std::string(buf, 2) == "01");
}

// diag::testing::after_chunk for the scope: run after each chunk a reader reads.
struct AfterChunk {
  explicit AfterChunk(std::function<void()> f) { diag::testing::after_chunk = std::move(f); }
  ~AfterChunk() { diag::testing::after_chunk = nullptr; }
};

// `path`'s bytes from `at` replaced by `bytes` (same size), its mtime set to 1970: a file written
// in place meanwhile, whatever the clock's tick.
void rewrite_in_place(const std::string& path, off_t at, const std::string& bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CLOEXEC);
  REQUIRE(fd >= 0);
  REQUIRE(::pwrite(fd, bytes.data(), bytes.size(), at) == static_cast<ssize_t>(bytes.size()));
  const struct timespec times[2] = {{1, 0}, {1, 0}};
  REQUIRE(::futimens(fd, times) == 0);
  ::close(fd);
}

void append_to(const std::string& path, const std::string& bytes) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
  REQUIRE(fd >= 0);
  REQUIRE(::write(fd, bytes.data(), bytes.size()) == static_cast<ssize_t>(bytes.size()));
  ::close(fd);
}

TEST_CASE("read_input: a file that grows, shrinks or is written between two chunks is refused, not taken as it ends", "[diag][files]") {
  Scratch s("changed");
  const std::string path = s.file("part.obj");
  const std::string bytes(200000, 'x');  // four chunks of 64 KiB
  using diag::InputKind;
  int chunks = 0;
  auto first_chunk_then = [&](std::function<void()> change) {
    diag::write_file_atomic(path, bytes);
    chunks = 0;
    return AfterChunk([&chunks, change] {
      if (++chunks == 1) change();
    });
  };
  {
    const AfterChunk hook = first_chunk_then([] {});
    CHECK(diag::read_input(path, InputKind::mesh) == bytes);  // the control: unchanged, read whole
    CHECK(chunks == 4);
  }
  const std::string changed = "part.obj: error: the file changed while it was read (200000 bytes at open, ";
  const std::string again = "; read it again when the program writing it has finished";
  {
    const AfterChunk hook = first_chunk_then([&] { append_to(path, "v 1 2 3\nf 1 2 3\n"); });
    CHECK_THAT(error_of([&] { diag::read_input(path, InputKind::mesh); }), Catch::Contains(changed + "200016 read)" + again));
  }
  {
    const AfterChunk hook = first_chunk_then([&] { REQUIRE(::truncate(path.c_str(), 100000) == 0); });
    CHECK_THAT(error_of([&] { diag::read_input(path, InputKind::recipe); }), Catch::Contains(changed + "100000 read)" + again));
  }
  {
    const AfterChunk hook = first_chunk_then([&] { rewrite_in_place(path, 150000, "yy"); });
    CHECK_THAT(error_of([&] { diag::read_input(path, InputKind::wcode); }), Catch::Contains(changed + "200000 read)" + again));
  }
  {
    // Within the limit at open, past it while read: changed, not "goes on past the limit".
    diag::testing::input_limit_override = 250000;
    const AfterChunk hook = first_chunk_then([&] { append_to(path, std::string(100000, 'x')); });
    const std::string got = error_of([&] { diag::read_input(path, InputKind::mesh); });
    diag::testing::input_limit_override = 0;
    CHECK_THAT(got, Catch::Contains(changed + "262144 read, 300000 now)" + again));
  }
  // Through SourceFile::load, as the recipe, W-code and chart readers read.
  {
    const AfterChunk hook = first_chunk_then([&] { REQUIRE(::truncate(path.c_str(), 70000) == 0); });
    CHECK_THAT(error_of([&] { diag::SourceFile::load(path, InputKind::chart); }), Catch::Contains(changed + "70000 read)"));
  }
}

TEST_CASE("read_input: a journal that a run appends to while it is read is its bytes at open, one cut short is refused",
          "[diag][files]") {
  Scratch s("journal-live");
  const std::string path = s.file("job.journal");
  const std::string bytes(200000, 'j');  // four chunks of 64 KiB
  using diag::InputKind;
  diag::write_file_atomic(path, bytes);
  {
    int chunks = 0;
    const AfterChunk hook([&] {
      if (++chunks == 1) append_to(path, "done 99\n");
    });
    CHECK(diag::read_input(path, InputKind::journal) == bytes);  // the appended record is left for the next read
    std::string text;
    CHECK(diag::read_file_if_exists(path, text));  // the default kind, as the journal's watchers read it
    std::string grown = bytes;
    grown += "done 99\n";
    CHECK(text == grown);
  }
  diag::write_file_atomic(path, bytes);
  {
    int chunks = 0;
    const AfterChunk hook([&] {
      if (++chunks == 1) REQUIRE(::truncate(path.c_str(), 100000) == 0);
    });
    CHECK_THAT(error_of([&] { diag::read_input(path, InputKind::journal); }),
               Catch::Contains("job.journal: error: the file changed while it was read (200000 bytes at open, 100000 read)"));
  }
}

TEST_CASE("InputFile: a file cut short is refused at the read, one that grew or was written by check_unchanged", "[diag][files]") {
  Scratch s("changed_parts");
  const std::string path = s.file("big.obj");
  const std::string bytes(200000, 'x');
  using diag::InputKind;
  std::vector<char> buf(65536);
  auto read_all = [&](const diag::InputFile& in) {
    std::uint64_t at = 0;
    while (const std::size_t got = in.read_at(at, buf.data(), buf.size())) at += got;
    return at;
  };
  const std::string changed = "big.obj: error: the file changed while it was read (200000 bytes at open, ";
  {
    diag::write_file_atomic(path, bytes);
    const auto in = diag::InputFile::open_regular(path, InputKind::mesh);
    REQUIRE(in);
    CHECK(in->read_at(0, buf.data(), buf.size()) == buf.size());
    in->check_unchanged();  // the control: a reader may stop early
    CHECK(read_all(*in) == bytes.size());
    CHECK(error_of([&] { in->check_unchanged(); }).empty());
  }
  {
    diag::write_file_atomic(path, bytes);
    const auto in = diag::InputFile::open_regular(path, InputKind::mesh);
    REQUIRE(in);
    CHECK(in->read_at(0, buf.data(), buf.size()) == buf.size());
    REQUIRE(::truncate(path.c_str(), 100000) == 0);
    CHECK_THAT(error_of([&] { in->read_at(65536, buf.data(), buf.size()); }),
               Catch::Contains(changed + "100000 read); read it again when the program writing it has finished"));
  }
  {
    diag::write_file_atomic(path, bytes);
    const auto in = diag::InputFile::open_regular(path, InputKind::mesh);
    REQUIRE(in);
    CHECK(in->read_at(0, buf.data(), buf.size()) == buf.size());
    append_to(path, "0123456789");
    CHECK(read_all(*in) == bytes.size());  // only the bytes it had at open
    CHECK_THAT(error_of([&] { in->check_unchanged(); }), Catch::Contains(changed + "200000 read, 200010 now)"));
  }
  {
    diag::write_file_atomic(path, bytes);
    const auto in = diag::InputFile::open_regular(path, InputKind::mesh);
    REQUIRE(in);
    CHECK(in->read_at(0, buf.data(), buf.size()) == buf.size());
    rewrite_in_place(path, 10, "yy");
    CHECK_THAT(error_of([&] { in->check_unchanged(); }), Catch::Contains(changed + "65536 read)"));
  }
}

TEST_CASE("InputFile: a FIFO is not opened, so a writer waiting at it is not let go before read_input reads it", "[diag][files]") {
  // An open of the FIFO (even non-blocking) would let a writer blocked in its open go; one that
  // wrote before read_input opened the FIFO again would die of SIGPIPE and leave read_input
  // waiting. inotify records every open of the FIFO, in order, before open() returns.
  Scratch s("fifo_open");
  REQUIRE(::mkfifo(s.file("fifo").c_str(), 0600) == 0);
  const int in = ::inotify_init1(IN_NONBLOCK | IN_CLOEXEC);
  REQUIRE(in >= 0);
  REQUIRE(::inotify_add_watch(in, s.file("fifo").c_str(), IN_OPEN) >= 0);
  alignas(inotify_event) char events[4096];
  auto opens = [&] {
    const ssize_t n = ::read(in, events, sizeof events);
    return n > 0 ? static_cast<int>(static_cast<std::size_t>(n) / sizeof(inotify_event)) : 0;
  };
  // The watch sees an open (so the check below can fail).
  const int probe = ::open(s.file("fifo").c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC);
  REQUIRE(probe >= 0);
  ::close(probe);
  CHECK(opens() == 1);
  CHECK_FALSE(diag::InputFile::open_regular(s.file("fifo"), diag::InputKind::mesh).has_value());
  CHECK(opens() == 0);
  ::close(in);
}

TEST_CASE("colour_allowed: never under TERM=dumb, with NO_COLOR set or off a terminal", "[diag][terminal]") {
  // A real terminal: the slave side of a pseudo-terminal.
  const int master = ::posix_openpt(O_RDWR | O_NOCTTY);
  REQUIRE(master >= 0);
  REQUIRE(::grantpt(master) == 0);
  REQUIRE(::unlockpt(master) == 0);
  const int tty = ::open(::ptsname(master), O_RDWR | O_NOCTTY);
  REQUIRE(tty >= 0);
  const int devnull = ::open("/dev/null", O_WRONLY);
  REQUIRE(devnull >= 0);
  ::unsetenv("NO_COLOR");
  ::setenv("TERM", "xterm-256color", 1);
  CHECK(diag::colour_allowed(tty));
  CHECK(diag::ansi_terminal(tty));
  CHECK_FALSE(diag::colour_allowed(devnull));
  ::setenv("NO_COLOR", "", 1);  // empty: no effect (no-color.org)
  CHECK(diag::colour_allowed(tty));
  ::setenv("NO_COLOR", "1", 1);
  CHECK_FALSE(diag::colour_allowed(tty));
  CHECK(diag::ansi_terminal(tty));  // redrawing a line is still fine
  ::unsetenv("NO_COLOR");
  ::setenv("TERM", "dumb", 1);
  CHECK_FALSE(diag::colour_allowed(tty));
  CHECK_FALSE(diag::ansi_terminal(tty));
  ::unsetenv("TERM");
  CHECK_FALSE(diag::ansi_terminal(tty));
  ::close(devnull);
  ::close(tty);
  ::close(master);
}

TEST_CASE("Diagnostics::without_notes keeps errors, warnings and their notes", "[diag]") {
  diag::Diagnostics d;
  d.note(diag::Location{"r.weave", 1, 1}, "dropped an open piece");
  d.warning(diag::Location{"r.weave", 2, 1}, "a warning");
  d.note(diag::Location{"r.weave", 2, 1}, "about the warning");
  d.error(diag::Location{"r.weave", 3, 1}, "an error");
  const diag::Diagnostics q = d.without_notes();
  REQUIRE(q.items().size() == 3);
  CHECK(q.items()[0].message == "a warning");
  CHECK(q.items()[1].message == "about the warning");
  CHECK(q.items()[2].message == "an error");
}

TEST_CASE("OutputFiles: a dangling link into a missing folder is refused, the folder not made", "[diag][files]") {
  Scratch s("link-folders");
  fs::create_directories(s.dir / "out");
  fs::create_symlink(s.file("nonexist/x"), s.dir / "out/dome.knit");
  const std::string judged = error_of([&] { diag::check_output_path(s.file("out/dome.knit"), /*create_folders=*/true); });
  CHECK_THAT(judged, Catch::Contains("it is a symbolic link to " + s.file("nonexist/x")) &&
                         Catch::Contains("weave creates no folder where a link points"));
  {
    diag::OutputFiles out(/*create_folders=*/true);
    CHECK_THAT(error_of([&] { out.stage(s.file("out/dome.knit"), "x"); }),
               Catch::Contains("weave creates no folder where a link points"));
    out.stage(s.file("out/new/dome.wcode"), "y");  // along the path as given, folders are still made
    out.commit();
  }
  CHECK_FALSE(fs::exists(s.dir / "nonexist"));
  CHECK(slurp(s.file("out/new/dome.wcode")) == "y");
}

TEST_CASE("OutputStream: append mode grows the file a link names in place, and refuses what replace refuses",
          "[diag][files]") {
  Scratch s("append");
  fs::create_directories(s.dir / "real");
  diag::write_file_atomic(s.file("real/log"), "old line\n");
  fs::create_symlink("real/log", s.dir / "link");
  {
    diag::OutputStream out(s.file("link"), diag::OutputStream::Mode::append);
    CHECK(out.temporary().empty());  // in place: no temporary beside it
    std::fputs("new line\n", out.file());
    out.flush();
    CHECK(slurp(s.file("real/log")) == "old line\nnew line\n");  // visible before commit
    out.commit();
  }
  CHECK(fs::is_symlink(s.dir / "link"));
  CHECK(names_in(s.dir / "real") == std::vector<std::string>{"log"});
  {
    // Destroyed without commit: what was flushed stays (a log of a killed run keeps its lines).
    diag::OutputStream out(s.file("real/log"), diag::OutputStream::Mode::append);
    std::fputs("third\n", out.file());
    out.flush();
  }
  CHECK(slurp(s.file("real/log")) == "old line\nnew line\nthird\n");
  // A new file in an existing folder is created; a missing folder, a folder and a dangling link
  // into a missing folder are refused before anything is written.
  { diag::OutputStream(s.file("fresh"), diag::OutputStream::Mode::append).commit(); }
  CHECK(fs::is_regular_file(s.dir / "fresh"));
  const auto append_error = [](const std::string& path) {
    return error_of([&] { diag::OutputStream out(path, diag::OutputStream::Mode::append); });
  };
  CHECK_THAT(append_error(s.file("nodir/log")), Catch::Contains("the folder") && Catch::Contains("does not exist"));
  CHECK_THAT(append_error(s.dir.string()), Catch::Contains("it is a folder, not a file"));
  fs::create_symlink(s.file("nonexist/x"), s.dir / "dangling");
  CHECK_THAT(append_error(s.file("dangling")), Catch::Contains("weave creates no folder where a link points"));
  CHECK_FALSE(fs::exists(s.dir / "nonexist"));
  // A device is written in place and stays a device; its write error comes at the flush.
  diag::OutputStream full("/dev/full", diag::OutputStream::Mode::append);
  std::fputs("x\n", full.file());
  CHECK_THAT(error_of([&] { full.flush(); }), Catch::Contains("/dev/full: error: cannot write file: No space left"));
  CHECK(fs::is_character_file("/dev/full"));
}

TEST_CASE("load_source_cached: one read while the file is unchanged, a new read when it changes",
          "[diag][files]") {
  Scratch s("cached");
  diag::write_file_atomic(s.file("a.weave"), "piece a {}\n");
  const auto first = diag::load_source_cached(s.file("a.weave"));
  const auto again = diag::load_source_cached(s.file("a.weave"));
  CHECK(first == again);  // the same object: not read again
  CHECK(first->text() == "piece a {}\n");
  // Replaced (a new inode, another size): read again.
  diag::write_file_atomic(s.file("a.weave"), "piece b {}\n// more\n");
  const auto changed = diag::load_source_cached(s.file("a.weave"));
  CHECK(changed != first);
  CHECK(changed->text() == "piece b {}\n// more\n");
  CHECK(changed->line_count() == 2);
  // Errors are load()'s: a missing file, a device.
  CHECK_THAT(error_of([&] { diag::load_source_cached(s.file("missing.weave")); }),
             Catch::Contains("it does not exist"));
  CHECK_THAT(error_of([] { diag::load_source_cached("/dev/zero"); }), Catch::Contains("it is a device, not a file"));
}
