// OBJ and OFF input in one pass over the bytes; errors are worded by re-scanning the bad line.
#include "read_text_mesh.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string_view>
#include <vector>

#include <fmt/core.h>
#include <tbb/parallel_invoke.h>

#include "weave/diag/input_file.hpp"

namespace weave::geom::detail {
namespace {

using diag::Diagnostic;
using diag::Severity;
using diag::UserError;

bool space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

[[noreturn]] void fail_at(const diag::SourceFile& src, int line, const std::string& msg) {
  throw UserError(Diagnostic::at(Severity::error, src, line, 1, msg));
}

std::vector<std::string_view> tokens(std::string_view s) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    std::size_t b = i;
    while (i < s.size() && !std::isspace(static_cast<unsigned char>(s[i]))) ++i;
    if (i > b) out.push_back(s.substr(b, i - b));
  }
  return out;
}

bool to_double(std::string_view t, double& v) {
  auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  return ec == std::errc() && p == t.data() + t.size();
}

bool digit(char c) { return static_cast<unsigned>(c - '0') < 10u; }

// The two number readers below take a token inside one line [q, e) whose end *e is readable and
// is '\n' or the text's terminating '\0': neither is a digit, sign, point or exponent, so their
// loops stop there without comparing against e (the 957k-face row's parse spent about a fifth of
// its instructions on those comparisons).

// std::from_chars for a face's vertex number: up to nine plain digits read inline (the library's
// general parse took about 100 instructions a number on the 957k-face row), else the library's.
std::from_chars_result index_from_chars(const char* q, const char* e, long& v) {
  long x = 0;
  const char* r = q;
  for (const char* last = q + 9; r < last && digit(*r); ++r) x = 10 * x + (*r - '0');
  if (r == q || digit(*r)) return std::from_chars(q, e, v);
  v = x;
  return {r, std::errc()};
}

// std::from_chars for a coordinate: a plain decimal ([-]digits[.digits][e[+-]digits]) of at most 15
// significant digits and a power of ten within 1e+-22 is the quotient or product of two doubles that
// hold them exactly, so one rounded operation gives the correctly rounded value from_chars gives
// (Clinger's fast path); anything else goes to the library.
std::from_chars_result coordinate_from_chars(const char* q, const char* e, double& v) {
  static constexpr double kTen[] = {1e0,  1e1,  1e2,  1e3,  1e4,  1e5,  1e6,  1e7,  1e8,  1e9,  1e10, 1e11,
                                    1e12, 1e13, 1e14, 1e15, 1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22};
  const char* r = q;
  const bool minus = *r == '-';
  if (minus) ++r;
  if (!digit(*r)) return std::from_chars(q, e, v);
  std::uint64_t m = 0;
  while (*r == '0') ++r;  // leading zeros are not significant
  const char* const whole = r;
  for (; digit(*r); ++r) m = 10 * m + static_cast<std::uint64_t>(*r - '0');
  std::ptrdiff_t digits = r - whole, exp10 = 0;
  if (*r == '.') {
    ++r;
    if (!digit(*r)) return std::from_chars(q, e, v);
    if (digits == 0) {
      const char* const zeros = r;
      while (*r == '0') ++r;
      exp10 = zeros - r;
    }
    const char* const fraction = r;
    for (; digit(*r); ++r) m = 10 * m + static_cast<std::uint64_t>(*r - '0');
    digits += r - fraction;
    exp10 -= r - fraction;
  }
  if (*r == 'e' || *r == 'E') {
    const char* x = r + 1;
    const bool neg = *x == '-';
    if (*x == '-' || *x == '+') ++x;
    if (!digit(*x)) return std::from_chars(q, e, v);
    int n = 0;
    for (; digit(*x) && n < 1000; ++x) n = 10 * n + (*x - '0');
    if (digit(*x)) return std::from_chars(q, e, v);
    exp10 += neg ? -n : n;
    r = x;
  }
  if (digits > 15 || exp10 < -22 || exp10 > 22) return std::from_chars(q, e, v);
  const double x = static_cast<double>(m);  // exact: m < 10^15 < 2^53
  const double y = exp10 < 0 ? x / kTen[-exp10] : x * kTen[exp10];
  v = minus ? -y : y;
  return {r, std::errc()};
}

bool to_int(std::string_view t, long& v) {
  auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  return ec == std::errc() && p == t.data() + t.size();
}

// A vertex coordinate: empty when it is a finite number, else why not (for the message).
std::string bad_coordinate(std::string_view t) {
  double v;
  auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  if (ec == std::errc::result_out_of_range)
    return fmt::format("coordinate `{}` is out of range (beyond +-1.8e308, it would be infinite)", t);
  if (ec != std::errc() || p != t.data() + t.size()) return fmt::format("coordinate `{}` is not a number", t);
  if (!std::isfinite(v)) return fmt::format("coordinate `{}` is not finite", t);
  return "";
}

// Three finite coordinates in tk[first..first+2], else a located error naming the first bad one.
void check_coordinates(const diag::SourceFile& src, int l, const std::vector<std::string_view>& tk, std::size_t first) {
  for (std::size_t i = first; i < first + 3; ++i) {
    std::string why = bad_coordinate(tk[i]);
    if (why.empty()) continue;
    if (why.find("not a number") != std::string::npos) return;  // the caller's "needs three numbers" message
    fail_at(src, l, fmt::format("vertex {}: every coordinate must be a finite number (a vertex at infinity or NaN "
                                "has no place on a surface); fix or delete this vertex", why));
  }
}

// Three finite coordinates from tk[first], or the located error.
Eigen::Vector3d vertex_of(const diag::SourceFile& src, int l, const std::vector<std::string_view>& tk, std::size_t first,
                          const char* syntax) {
  if (tk.size() >= first + 3) check_coordinates(src, l, tk, first);
  Eigen::Vector3d p;
  if (tk.size() < first + 3 || !to_double(tk[first], p.x()) || !to_double(tk[first + 1], p.y()) ||
      !to_double(tk[first + 2], p.z()))
    fail_at(src, l, syntax);
  return p;
}

// The OBJ line `l` of `src` was refused by the fast path: word why (nv = vertices defined before it).
[[noreturn]] void obj_line_error(const diag::SourceFile& src, int l, long nv) {
  auto tk = tokens(src.line(l));
  // A file read again in parts to word its error may have changed since the fast path read it.
  if (tk.empty() || (tk[0] != "v" && tk[0] != "f"))
    fail_at(src, l, "this line changed while the file was read; read the mesh again once it is written");
  if (tk[0] == "v") {
    vertex_of(src, l, tk, 1, "vertex needs three numbers: `v X Y Z`");
  } else {
    if (tk.size() < 4) fail_at(src, l, fmt::format("face has {} vertices; a face needs at least 3", tk.size() - 1));
    for (std::size_t i = 1; i < tk.size(); ++i) {
      auto ref = tk[i].substr(0, tk[i].find('/'));
      long idx;
      if (!to_int(ref, idx) || idx == 0) fail_at(src, l, fmt::format("face vertex `{}` is not a vertex number", tk[i]));
      long abs = idx < 0 ? nv + idx + 1 : idx;
      if (abs < 1 || abs > nv)
        fail_at(src, l, fmt::format("face refers to vertex {} but only {} vertices are defined before this line", idx, nv));
    }
  }
  fail_at(src, l, "this record could not be read; check the line's syntax");
}

// The records of OBJ bytes [p, end): what scan_obj collects, lines numbered from 1 at p. `end` is
// the text's end (a std::string's: its '\0' is readable) or just after a '\n'. `known`:
// the vertices before p are none (the start of the file), so each face's vertex numbers are checked
// here; else (the second half of a file) only positive numbers are taken and `excess` keeps the
// largest amount by which one exceeds the vertices defined before it in this part, for the caller to
// check against the first part's vertex count. Returns 0, or the first line refused (the soup then
// holds what came before it and maybe part of that line: the caller reads nothing of it).
// An OBJ of this many bytes or more is read in two halves, one core each.
constexpr std::uint64_t kSplitAbove = std::uint64_t{4} << 20;

struct ObjPart {
  Soup s;
  int lines = 0;
  long excess = 0;
};
int scan_obj_part(const char* p, const char* const end, bool known, ObjPart& out) {
  Soup& s = out.s;
  int l = out.lines;
  while (p < end) {
    ++l;
    // The line [p, e): *e is its '\n' or, on the text's last line, the string's '\0' (what the
    // number readers and the loops below stop at; neither is a space).
    const char* e = static_cast<const char*>(std::memchr(p, '\n', static_cast<std::size_t>(end - p)));
    if (!e) e = end;
    const char* q = p;
    const char* next = e < end ? e + 1 : end;
    while (space(*q)) ++q;
    if ((*q == 'v' || *q == 'f') && (q + 1 == e || space(q[1]))) {
      const bool vert = *q == 'v';
      ++q;
      const long nv = static_cast<long>(s.vertex_line.size());
      if (vert) {
        for (int k = 0; k < 3; ++k) {
          while (space(*q)) ++q;
          double x;
          auto [r, ec] = coordinate_from_chars(q, e, x);
          if (ec != std::errc() || (r < e && !space(*r)) || !std::isfinite(x)) return l;
          s.xyz.push_back(x);
          q = r;
        }
        s.vertex_line.push_back(l);
      } else {
        // Fan triangles (first, previous, this) as each vertex number after the second is read.
        int n = 0, first = 0, previous = 0;
        for (;;) {
          while (space(*q)) ++q;
          if (q == e) break;
          long idx;
          auto [r, ec] = index_from_chars(q, e, idx);
          if (ec != std::errc() || (r < e && !space(*r) && *r != '/') || idx == 0) return l;
          if (!known && idx < 0) return l;  // relative to a vertex count this part does not know
          const long abs = idx < 0 ? nv + idx + 1 : idx;
          if (abs < 1 || (known && abs > nv)) return l;
          if (!known) out.excess = std::max(out.excess, abs - nv);
          const int v = static_cast<int>(abs - 1);
          if (n == 0) first = v;
          if (n >= 2) {
            s.tri.push_back(first);
            s.tri.push_back(previous);
            s.tri.push_back(v);
            s.tri_line.push_back(l);
          }
          previous = v;
          ++n;
          q = r;
          if (*q == '/')
            while (q < e && !space(*q)) ++q;
        }
        if (n < 3) return l;
      }
    }
    p = next;
  }
  out.lines = l;
  return 0;
}

// Room for the records of `bytes` bytes of OBJ (about what the benchmark's mesh needs; more grows).
void reserve_for(Soup& s, std::uint64_t bytes) {
  s.xyz.reserve(static_cast<std::size_t>(bytes / 12));
  s.tri.reserve(static_cast<std::size_t>(bytes / 6));
}

// The OBJ bytes [b, e) of a file (b a line's start, e the file's end or just after a '\n')
// through scan_obj_part 64 KiB at a time: one buffer read again and again stays in the caches,
// where the whole file read into memory first cost its pages' faults, its copy and its unmapping
// (~75 ms for the benchmark's 35.7 MB at load 5, against ~6 ms in chunks; the 957k-face row's
// largest serial part). Not 1 MiB: a buffer that large is mapped for itself, and the row's peak
// RSS came out 8-10 MiB higher (5 runs each). A line that does not fit grows the buffer; a file cut
// short while it is read is refused by read_at (and one that grew by the caller's
// InputFile::check_unchanged). Returns what scan_obj_part returns.
int scan_obj_file_part(const diag::InputFile& in, std::uint64_t b, std::uint64_t e, bool known, ObjPart& out) {
  reserve_for(out.s, e - b);
  std::vector<char> buf((std::size_t{1} << 16) + 1);  // and the '\0' after the last line
  std::size_t kept = 0;                              // a line the last chunk began, moved to the front
  for (std::uint64_t at = b;;) {
    if (kept == buf.size() - 1) buf.resize(2 * buf.size() - 1);
    const auto want = static_cast<std::size_t>(std::min<std::uint64_t>(buf.size() - 1 - kept, e - at));
    const std::size_t got = want ? in.read_at(at, buf.data() + kept, want) : 0;
    at += got;
    const std::size_t n = kept + got;
    const bool last = got < want || at == e;
    buf[n] = '\0';
    const char* stop = buf.data() + n;
    if (!last) {
      const void* nl = ::memrchr(buf.data(), '\n', n);
      stop = nl ? static_cast<const char*>(nl) + 1 : buf.data();
    }
    if (const int bad = scan_obj_part(buf.data(), stop, known, out)) return bad;
    if (last) return 0;
    kept = n - static_cast<std::size_t>(stop - buf.data());
    std::memmove(buf.data(), stop, kept);
  }
}

// The whole file as its parts in order; a large one in two halves (split after a line end), one
// core each, kept when
// both read cleanly and the second half's vertex numbers stay within the vertices before them;
// anything else (a bad line, a relative vertex number in the second half) is read again in one
// pass, which finds and words the first bad line as it always did.
//
// `size` bytes; `split` just after the first '\n' at or after the middle (0: none); `scan(b, e,
// known, part)` reads bytes [b, e) into `part` as scan_obj_part does; `source()` the text the
// errors are worded from (what was read: a pipe's bytes cannot be read again).
template <class Scan, class Source>
std::vector<Soup> scan_obj(std::uint64_t size, std::uint64_t split, Scan&& scan, Source&& source) {
  if (size >= kSplitAbove && split > 0 && split < size) {
    ObjPart first, second;
    int bad_first = 0, bad_second = 0;
    tbb::parallel_invoke([&] { bad_first = scan(0, split, true, first); },
                         [&] { bad_second = scan(split, size, false, second); });
    const auto nv_first = static_cast<long>(first.s.vertex_line.size());
    if (bad_first) obj_line_error(*source(), bad_first, nv_first);
    if (!bad_second && second.excess <= nv_first && !first.s.vertex_line.empty() &&
        !(first.s.tri.empty() && second.s.tri.empty())) {
      for (int& l : second.s.vertex_line) l += first.lines;
      for (int& l : second.s.tri_line) l += first.lines;
      std::vector<Soup> parts;
      parts.push_back(std::move(first.s));
      parts.push_back(std::move(second.s));
      return parts;
    }
  }
  ObjPart whole;
  if (const int bad = scan(0, size, true, whole)) obj_line_error(*source(), bad, static_cast<long>(whole.s.vertex_line.size()));
  Soup& s = whole.s;
  if (s.vertex_line.empty() || s.tri.empty()) {
    const auto src = source();
    if (s.vertex_line.empty())
      fail_at(*src, 1, "no vertex line (`v X Y Z`) in this file: it is not a text OBJ mesh (empty, binary or another format?)");
    fail_at(*src, std::max(1, src->line_count()), fmt::format("the file has {} vertices but no face line (`f I J K`): a "
                                                              "point cloud is not a surface; export the faces too",
                                                              s.vertex_line.size()));
  }
  std::vector<Soup> parts;
  parts.push_back(std::move(s));
  return parts;
}

// The OBJ text in memory, its halves (when large) straight from the bytes.
std::vector<Soup> scan_obj(const std::string& path, const std::string& text) {
  const char* const begin = text.data();
  std::uint64_t split = 0;
  if (text.size() >= kSplitAbove)
    if (const void* nl = std::memchr(begin + text.size() / 2, '\n', text.size() - text.size() / 2))
      split = static_cast<std::uint64_t>(static_cast<const char*>(nl) - begin) + 1;
  return scan_obj(
      text.size(), split,
      [&](std::uint64_t b, std::uint64_t e, bool known, ObjPart& part) {
        reserve_for(part.s, e - b);
        return scan_obj_part(begin + b, begin + e, known, part);
      },
      [&] { return std::make_shared<const diag::SourceFile>(path == "-" ? "<stdin>" : path, text); });
}

// The OBJ file `in` (kSplitAbove bytes or more), each half a chunk at a time.
std::vector<Soup> scan_obj(const std::string& path, const diag::InputFile& in) {
  const std::uint64_t size = in.size();
  std::uint64_t split = 0;
  char window[4096];
  for (std::uint64_t at = size / 2; at < size && !split;) {
    const std::size_t got = in.read_at(at, window, sizeof window);
    if (got == 0) break;
    if (const void* nl = std::memchr(window, '\n', got)) split = at + static_cast<std::uint64_t>(static_cast<const char*>(nl) - window) + 1;
    at += got;
  }
  return scan_obj(
      size, split, [&](std::uint64_t b, std::uint64_t e, bool known, ObjPart& part) { return scan_obj_file_part(in, b, e, known, part); },
      [&] {
        in.check_unchanged();  // a line cut by a writer is not worded as a bad line
        return diag::SourceFile::load(path, diag::InputKind::mesh);
      });
}

// OFF: header, counts, vertices, faces (comments and blank lines skipped). Small files in practice:
// this one goes through the line table.
Soup scan_off(const std::string& path, std::string text) {
  const diag::SourceFile file(path, std::move(text));
  const diag::SourceFile& src = file;
  Soup s;
  std::vector<int> recs;  // lines of non-empty records
  for (int l = 1; l <= src.line_count(); ++l) {
    auto tk = tokens(src.line(l));
    if (!tk.empty() && tk[0][0] != '#') recs.push_back(l);
  }
  if (recs.empty()) fail_at(src, 1, "empty OFF file");
  auto head = tokens(src.line(recs[0]));
  std::size_t r = 0;
  std::vector<std::string_view> counts;
  if (head[0].size() >= 3 && head[0].substr(head[0].size() - 3) == "OFF") {
    if (head.size() > 1) counts.assign(head.begin() + 1, head.end());
    else if (recs.size() > 1) counts = tokens(src.line(recs[++r]));
  } else {
    fail_at(src, recs[0], "an OFF file starts with `OFF`");
  }
  long nv, nf;
  if (counts.size() < 2 || !to_int(counts[0], nv) || !to_int(counts[1], nf) || nv < 0 || nf < 0)
    fail_at(src, recs[r], "expected the counts `VERTICES FACES EDGES`");
  for (long i = 0; i < nv; ++i) {
    if (++r >= recs.size()) fail_at(src, src.line_count(), fmt::format("file ends after {} of {} vertices", i, nv));
    const Eigen::Vector3d p = vertex_of(src, recs[r], tokens(src.line(recs[r])), 0, "vertex needs three numbers");
    s.xyz.insert(s.xyz.end(), {p.x(), p.y(), p.z()});
    s.vertex_line.push_back(recs[r]);
  }
  if (nv == 0 || nf == 0)
    fail_at(src, recs[std::min(r, recs.size() - 1)], fmt::format("the file declares {} vertices and {} faces: a surface needs both", nv, nf));
  std::vector<int> poly;
  for (long i = 0; i < nf; ++i) {
    if (++r >= recs.size()) fail_at(src, src.line_count(), fmt::format("file ends after {} of {} faces", i, nf));
    auto tk = tokens(src.line(recs[r]));
    long n;
    if (tk.empty() || !to_int(tk[0], n) || n < 3 || tk.size() < static_cast<std::size_t>(n) + 1)
      fail_at(src, recs[r], "face needs `N I1 ... IN` with N >= 3");
    poly.clear();
    for (long j = 1; j <= n; ++j) {
      long idx;
      if (!to_int(tk[static_cast<std::size_t>(j)], idx) || idx < 0 || idx >= nv)
        fail_at(src, recs[r], fmt::format("face refers to vertex `{}`; vertices are numbered 0 to {}", tk[static_cast<std::size_t>(j)], nv - 1));
      poly.push_back(static_cast<int>(idx));
    }
    for (std::size_t k = 1; k + 1 < poly.size(); ++k) {
      s.tri.insert(s.tri.end(), {poly[0], poly[k], poly[k + 1]});
      s.tri_line.push_back(recs[r]);
    }
  }
  return s;
}

}  // namespace

MeshFile to_mesh_file(const std::string& path, const Soup& s, double mm_per_unit) {
  return to_mesh_file(path, std::span<const Soup>(&s, 1), mm_per_unit);
}

MeshFile to_mesh_file(const std::string& path, std::span<const Soup> parts, double mm_per_unit) {
  MeshFile out;
  out.path = path;
  Eigen::Index nv = 0, nt = 0;
  for (const Soup& s : parts) nv += static_cast<Eigen::Index>(s.vertex_line.size()), nt += static_cast<Eigen::Index>(s.tri_line.size());
  out.mesh.V.resize(nv, 3);
  out.mesh.F.resize(nt, 3);
  out.face_line.resize(static_cast<std::size_t>(nt));
  // Each part into its own rows, two parts on two cores; the first vertex that is not finite, in
  // file order, is the one reported (a part's first, the earlier part's first).
  std::vector<Eigen::Index> bad(parts.size(), -1);
  auto fill = [&](std::size_t k, Eigen::Index v0, Eigen::Index t0) {
    const Soup& s = parts[k];
    const auto n = static_cast<Eigen::Index>(s.vertex_line.size());
    for (Eigen::Index i = 0; i < n; ++i)
      for (int c = 0; c < 3; ++c) {
        const double x = s.xyz[static_cast<std::size_t>(3 * i + c)];
        out.mesh.V(v0 + i, c) = x * mm_per_unit;
        if (!std::isfinite(x * mm_per_unit)) {
          bad[k] = i;
          return;
        }
      }
    const auto m = static_cast<Eigen::Index>(s.tri_line.size());
    for (Eigen::Index t = 0; t < m; ++t)
      for (int c = 0; c < 3; ++c) out.mesh.F(t0 + t, c) = s.tri[static_cast<std::size_t>(3 * t + c)];
    std::copy(s.tri_line.begin(), s.tri_line.end(), out.face_line.begin() + t0);
  };
  std::vector<Eigen::Index> v0(parts.size() + 1, 0), t0(parts.size() + 1, 0);
  for (std::size_t k = 0; k < parts.size(); ++k) {
    v0[k + 1] = v0[k] + static_cast<Eigen::Index>(parts[k].vertex_line.size());
    t0[k + 1] = t0[k] + static_cast<Eigen::Index>(parts[k].tri_line.size());
  }
  if (parts.size() == 2) tbb::parallel_invoke([&] { fill(0, v0[0], t0[0]); }, [&] { fill(1, v0[1], t0[1]); });
  else
    for (std::size_t k = 0; k < parts.size(); ++k) fill(k, v0[k], t0[k]);
  for (std::size_t k = 0; k < parts.size(); ++k)
    if (bad[k] >= 0) {
      const Soup& s = parts[k];
      const Eigen::Index i = bad[k];
      const double* p = &s.xyz[static_cast<std::size_t>(3 * i)];
      throw UserError(Diagnostic::at(Severity::error, diag::Location{path, s.vertex_line[static_cast<std::size_t>(i)], 0},
          fmt::format("vertex {} has a coordinate that is not a finite number ([{}, {}, {}] x {} mm per unit); fix or "
                      "delete this vertex", v0[k] + i + 1, p[0], p[1], p[2], mm_per_unit)));
    }
  return out;
}

MeshFile read_text_mesh(const std::string& path, bool obj, double mm_per_unit) {
  if (obj)
    if (const auto in = diag::InputFile::open_regular(path, diag::InputKind::mesh); in && in->size() >= kSplitAbove) {
      const std::vector<Soup> parts = scan_obj(path, *in);
      in->check_unchanged();
      return to_mesh_file(path, parts, mm_per_unit);
    }
  std::string text = diag::read_input(path, diag::InputKind::mesh);
  return read_text_mesh(path, std::move(text), obj, mm_per_unit);
}

MeshFile read_text_mesh(const std::string& path, std::string text, bool obj, double mm_per_unit) {
  if (!obj) return to_mesh_file(path, scan_off(path, std::move(text)), mm_per_unit);
  const std::vector<Soup> parts = scan_obj(path, text);
  std::string().swap(text);  // the bytes go before the mesh is made from the parts
  return to_mesh_file(path, parts, mm_per_unit);
}

}  // namespace weave::geom::detail
