// The standalone fuzz driver of the normal build: replays a corpus through LLVMFuzzerTestOneInput, then mutates it for a few seconds.
//
// Under clang with -fsanitize=fuzzer the same targets link with libFuzzer instead (make fuzz);
// this driver keeps every target alive in `make test` (gcc, no coverage feedback). Usage:
//   fuzz_X [--seconds S] [--seed N] [--max-len BYTES] PATH...
// PATHs are corpus files or folders (read recursively, in name order), a folder optionally as
// FOLDER:EXT to take only its files ending in EXT. Every file is run once;
// then, for S seconds (default 2), inputs made from the corpus by byte flips, interesting bytes,
// insertions, deletions, duplications and splices are run. A crash (signal, sanitizer report or
// an exception escaping the target) saves the input to ./crash-<target>-<n> and says so.
#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include <fcntl.h>
#include <unistd.h>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size);
extern "C" void __sanitizer_set_death_callback(void (*callback)()) __attribute__((weak));

namespace {

using Bytes = std::vector<std::uint8_t>;

const char* g_target = "target";
const Bytes* g_current = nullptr;   // the input being run, saved on a crash
const char* g_current_name = nullptr;

// Async-signal-safe: open/write/close only.
void save_current() {
  static bool saved = false;
  if (saved || !g_current) return;
  saved = true;
  char path[256];
  std::snprintf(path, sizeof path, "crash-%s-%d", g_target, static_cast<int>(getpid()));
  const int fd = ::open(path, O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd >= 0) {
    std::size_t off = 0;
    while (off < g_current->size()) {
      const ssize_t w = ::write(fd, g_current->data() + off, g_current->size() - off);
      if (w <= 0) break;
      off += static_cast<std::size_t>(w);
    }
    ::close(fd);
  }
  const char* what = g_current_name ? g_current_name : "a mutated input";
  std::fprintf(stderr, "fuzz driver: %s crashed on %s (%zu bytes); the input is saved as %s\n", g_target, what,
               g_current->size(), path);
}

void on_signal(int sig) {
  save_current();
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

void on_terminate() {
  std::fprintf(stderr, "fuzz driver: an exception escaped the target\n");
  if (auto e = std::current_exception()) {
    try {
      std::rethrow_exception(e);
    } catch (const std::exception& x) {
      std::fprintf(stderr, "  what(): %s\n", x.what());
    } catch (...) {
    }
  }
  save_current();
  std::_Exit(70);
}

Bytes read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return Bytes(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// `arg` is a file, a folder, or FOLDER:EXT (only the folder's files ending in EXT).
void collect(const std::string& arg, std::vector<std::filesystem::path>& out) {
  namespace fs = std::filesystem;
  fs::path p = arg;
  std::string ext;
  const auto colon = arg.rfind(':');
  if (colon != std::string::npos && colon + 1 < arg.size() && arg[colon + 1] == '.' && !fs::exists(p)) {
    p = arg.substr(0, colon);
    ext = arg.substr(colon + 1);
  }
  auto wanted = [&](const fs::path& f) {
    const std::string s = f.filename().string();
    return ext.empty() || (s.size() >= ext.size() && s.compare(s.size() - ext.size(), ext.size(), ext) == 0);
  };
  if (fs::is_directory(p)) {
    std::vector<fs::path> here;
    for (const auto& e : fs::recursive_directory_iterator(p))
      if (e.is_regular_file() && wanted(e.path())) here.push_back(e.path());
    std::sort(here.begin(), here.end());
    out.insert(out.end(), here.begin(), here.end());
  } else if (fs::is_regular_file(p)) {
    out.push_back(p);
  } else {
    std::fprintf(stderr, "fuzz driver: no corpus at %s\n", p.c_str());
    std::exit(2);
  }
}

// One random edit of `b`, drawing on `corpus` for splices.
void mutate(Bytes& b, const std::vector<Bytes>& corpus, std::mt19937_64& rng, std::size_t max_len) {
  static const std::uint8_t interesting[] = {0, 1, 0x7f, 0x80, 0xff, '\n', '\r', ' ', '0', '9', '-', '.', 'e',
                                             '"', '{', '}', '[', ']', ',', ':', '=', ';', '#', '@', '|'};
  auto pick = [&](std::size_t n) { return n ? static_cast<std::size_t>(rng() % n) : 0; };
  switch (rng() % 7) {
    case 0:  // flip a bit
      if (!b.empty()) b[pick(b.size())] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
      break;
    case 1:  // an interesting byte
      if (!b.empty()) b[pick(b.size())] = interesting[pick(sizeof interesting)];
      break;
    case 2:  // insert a byte
      b.insert(b.begin() + static_cast<std::ptrdiff_t>(pick(b.size() + 1)),
               rng() % 2 ? interesting[pick(sizeof interesting)] : static_cast<std::uint8_t>(rng()));
      break;
    case 3: {  // delete a range
      if (b.empty()) break;
      const std::size_t at = pick(b.size());
      const std::size_t n = 1 + pick(std::min<std::size_t>(16, b.size() - at));
      b.erase(b.begin() + static_cast<std::ptrdiff_t>(at), b.begin() + static_cast<std::ptrdiff_t>(at + n));
      break;
    }
    case 4: {  // duplicate a range
      if (b.empty()) break;
      const std::size_t at = pick(b.size());
      const std::size_t n = 1 + pick(std::min<std::size_t>(64, b.size() - at));
      const Bytes piece(b.begin() + static_cast<std::ptrdiff_t>(at), b.begin() + static_cast<std::ptrdiff_t>(at + n));
      b.insert(b.begin() + static_cast<std::ptrdiff_t>(pick(b.size() + 1)), piece.begin(), piece.end());
      break;
    }
    case 5: {  // splice a piece of another corpus entry
      const Bytes& o = corpus[pick(corpus.size())];
      if (o.empty()) break;
      const std::size_t at = pick(o.size());
      const std::size_t n = 1 + pick(std::min<std::size_t>(128, o.size() - at));
      b.insert(b.begin() + static_cast<std::ptrdiff_t>(pick(b.size() + 1)), o.begin() + static_cast<std::ptrdiff_t>(at),
               o.begin() + static_cast<std::ptrdiff_t>(at + n));
      break;
    }
    default:  // truncate
      if (!b.empty()) b.resize(pick(b.size()));
      break;
  }
  if (b.size() > max_len) b.resize(max_len);
}

[[noreturn]] void usage() {
  std::fprintf(stderr, "usage: %s [--seconds S] [--seed N] [--max-len BYTES] CORPUS...\n", g_target);
  std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
  std::string self = std::filesystem::path(argv[0]).filename().string();
  if (self.rfind("fuzz_", 0) == 0) self = self.substr(5);
  static std::string target_name = self;
  g_target = target_name.c_str();
  double seconds = 2;
  std::uint64_t seed = 1;
  std::size_t max_len = 64 * 1024;
  std::vector<std::filesystem::path> files;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) usage();
      return argv[++i];
    };
    if (a == "--seconds") seconds = std::atof(value().c_str());
    else if (a == "--seed") seed = std::strtoull(value().c_str(), nullptr, 10);
    else if (a == "--max-len") max_len = std::strtoull(value().c_str(), nullptr, 10);
    else if (!a.empty() && a[0] == '-') usage();
    else collect(a, files);
  }
  if (files.empty()) usage();

  std::set_terminate(on_terminate);
  if (__sanitizer_set_death_callback) {
    // Sanitized: the sanitizer reports the crash (its own signal handlers) and then calls us.
    __sanitizer_set_death_callback(save_current);
    std::signal(SIGABRT, on_signal);
  } else {
    for (int sig : {SIGSEGV, SIGABRT, SIGFPE, SIGBUS, SIGILL}) std::signal(sig, on_signal);
  }

  std::vector<Bytes> corpus;
  for (const auto& f : files) {
    corpus.push_back(read_file(f));
    const std::string name = f.string();
    g_current = &corpus.back();
    g_current_name = name.c_str();
    LLVMFuzzerTestOneInput(corpus.back().data(), corpus.back().size());
  }
  g_current_name = nullptr;

  std::mt19937_64 rng(seed);
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  std::uint64_t runs = 0;
  Bytes input;
  g_current = &input;
  while (std::chrono::steady_clock::now() < until) {
    input = corpus[static_cast<std::size_t>(rng() % corpus.size())];
    const int edits = 1 + static_cast<int>(rng() % 4);
    for (int e = 0; e < edits; ++e) mutate(input, corpus, rng, max_len);
    LLVMFuzzerTestOneInput(input.data(), input.size());
    ++runs;
  }
  std::printf("fuzz driver: %s: %zu corpus inputs replayed, %llu mutated inputs in %.1f s (seed %llu): ok\n", g_target,
              corpus.size(), static_cast<unsigned long long>(runs), seconds, static_cast<unsigned long long>(seed));
  return 0;
}
