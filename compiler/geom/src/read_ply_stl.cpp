// PLY and STL readers: the header or layout checked against the file's size before anything is allocated.
#include "read_ply_stl.hpp"

#include <algorithm>
#include <array>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string_view>
#include <unordered_map>
#include <vector>

#include <fmt/core.h>

#include "read_text_mesh.hpp"

namespace weave::geom::detail {
namespace {

using diag::Diagnostic;
using diag::Severity;
using diag::UserError;

[[noreturn]] void fail(const diag::Location& where, const std::string& path, const std::string& msg) {
  throw UserError(Diagnostic::at(Severity::error, where, fmt::format("cannot read mesh `{}`: {}", path, msg)));
}

bool blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; }

// Whitespace-separated tokens of an ascii body, counting lines.
struct Tokens {
  std::string_view s;
  std::size_t i = 0;
  int line = 1;
  int token_line = 1;  ///< line of the last token returned
  /// Skips to the next token; `line` is then its line.
  void skip() {
    while (i < s.size() && blank(s[i])) {
      if (s[i] == '\n') ++line;
      ++i;
    }
  }
  std::string_view next() {
    skip();
    const std::size_t b = i;
    while (i < s.size() && !blank(s[i])) ++i;
    token_line = line;
    return s.substr(b, i - b);
  }
};

bool to_number(std::string_view t, double& v) {
  if (!t.empty() && t[0] == '+') t.remove_prefix(1);
  auto [p, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  return ec == std::errc() && p == t.data() + t.size();
}

// ---- PLY ----

enum class Type { i8, u8, i16, u16, i32, u32, f32, f64 };

bool type_of(std::string_view n, Type& t) {
  static const std::pair<std::string_view, Type> names[] = {
      {"char", Type::i8},    {"int8", Type::i8},     {"uchar", Type::u8},   {"uint8", Type::u8},
      {"short", Type::i16},  {"int16", Type::i16},   {"ushort", Type::u16}, {"uint16", Type::u16},
      {"int", Type::i32},    {"int32", Type::i32},   {"uint", Type::u32},   {"uint32", Type::u32},
      {"float", Type::f32},  {"float32", Type::f32}, {"double", Type::f64}, {"float64", Type::f64}};
  for (const auto& [name, type] : names)
    if (n == name) {
      t = type;
      return true;
    }
  return false;
}

std::size_t size_of(Type t) {
  switch (t) {
    case Type::i8: case Type::u8: return 1;
    case Type::i16: case Type::u16: return 2;
    case Type::i32: case Type::u32: case Type::f32: return 4;
    case Type::f64: return 8;
  }
  return 1;
}

struct Property {
  std::string name;
  bool list = false;
  Type count = Type::u8;
  Type type = Type::f32;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> props;
  int line = 0;
};

// One binary value, in the file's byte order.
struct Binary {
  std::string_view s;
  std::size_t i = 0;
  bool big = false;
  bool read(Type t, double& v) {
    const std::size_t n = size_of(t);
    if (s.size() - i < n) return false;
    unsigned char b[8];
    std::memcpy(b, s.data() + i, n);
    if (big != (std::endian::native == std::endian::big)) std::reverse(b, b + n);
    i += n;
    switch (t) {
      case Type::i8: { std::int8_t x; std::memcpy(&x, b, 1); v = x; break; }
      case Type::u8: v = b[0]; break;
      case Type::i16: { std::int16_t x; std::memcpy(&x, b, 2); v = x; break; }
      case Type::u16: { std::uint16_t x; std::memcpy(&x, b, 2); v = x; break; }
      case Type::i32: { std::int32_t x; std::memcpy(&x, b, 4); v = x; break; }
      case Type::u32: { std::uint32_t x; std::memcpy(&x, b, 4); v = x; break; }
      case Type::f32: { float x; std::memcpy(&x, b, 4); v = x; break; }
      case Type::f64: { double x; std::memcpy(&x, b, 8); v = x; break; }
    }
    return true;
  }
};

}  // namespace

MeshFile read_ply(const std::string& path, const std::string& bytes, double mm_per_unit, const diag::Location& where) {
  auto bad = [&](const std::string& msg) { fail(where, path, msg); };
  // The header: lines up to `end_header`.
  std::size_t pos = 0;
  int line = 0;
  auto header_line = [&]() -> std::string_view {
    if (pos >= bytes.size()) bad("the PLY header has no `end_header` line");
    std::size_t e = bytes.find('\n', pos);
    if (e == std::string::npos) e = bytes.size();
    std::string_view l(bytes.data() + pos, e - pos);
    pos = e < bytes.size() ? e + 1 : e;
    ++line;
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    return l;
  };
  if (header_line() != "ply") bad("a PLY file starts with the line `ply`");
  enum class Format { none, ascii, little, big } format = Format::none;
  std::vector<Element> elements;
  for (;;) {
    const std::string_view l = header_line();
    Tokens t{l};
    const std::string_view key = t.next();
    if (key == "end_header") break;
    if (key.empty() || key == "comment" || key == "obj_info") continue;
    if (key == "format") {
      const std::string_view f = t.next();
      if (f == "ascii") format = Format::ascii;
      else if (f == "binary_little_endian") format = Format::little;
      else if (f == "binary_big_endian") format = Format::big;
      else bad(fmt::format("header line {}: unknown format `{}` (ascii, binary_little_endian or binary_big_endian)", line, f));
    } else if (key == "element") {
      Element e;
      e.name = std::string(t.next());
      const std::string_view n = t.next();
      auto [p, ec] = std::from_chars(n.data(), n.data() + n.size(), e.count);
      if (e.name.empty() || ec != std::errc() || p != n.data() + n.size() || n.empty())
        bad(fmt::format("header line {}: expected `element NAME COUNT`", line));
      e.line = line;
      elements.push_back(std::move(e));
    } else if (key == "property") {
      if (elements.empty()) bad(fmt::format("header line {}: a property before any element", line));
      Property pr;
      std::string_view ty = t.next();
      if (ty == "list") {
        pr.list = true;
        if (!type_of(t.next(), pr.count)) bad(fmt::format("header line {}: unknown list count type", line));
        ty = t.next();
      }
      if (!type_of(ty, pr.type)) bad(fmt::format("header line {}: unknown property type `{}`", line, ty));
      pr.name = std::string(t.next());
      if (pr.name.empty()) bad(fmt::format("header line {}: the property has no name", line));
      elements.back().props.push_back(std::move(pr));
    } else {
      bad(fmt::format("header line {}: unknown header keyword `{}`", line, key));
    }
  }
  if (format == Format::none) bad("the PLY header has no `format` line");

  // Counts the file cannot hold are refused before anything is allocated: every record takes
  // at least one byte per fixed property (binary) or two characters per value (ascii).
  const std::size_t left = bytes.size() - pos;
  for (const Element& e : elements) {
    std::uint64_t least = 0;
    for (const Property& pr : e.props) least += format == Format::ascii ? 2 : size_of(pr.list ? pr.count : pr.type);
    if (least > 0 && e.count > left / least)
      bad(fmt::format("the header declares {} {} records (header line {}), more than the file's {} bytes after the "
                      "header can hold",
                      e.count, e.name, e.line, left));
  }

  const Element* vertex = nullptr;
  const Element* face = nullptr;
  for (const Element& e : elements) {
    if (e.name == "vertex" && !vertex) vertex = &e;
    if (e.name == "face" && !face) face = &e;
  }
  if (!vertex || vertex->count == 0) bad("no vertex: the PLY file has no `element vertex N` with N > 0");
  if (!face || face->count == 0) bad(fmt::format("the file has {} vertices but no face: a point cloud is not a surface; export the faces too", vertex->count));
  int xyz[3] = {-1, -1, -1};
  for (std::size_t k = 0; k < vertex->props.size(); ++k)
    for (int c = 0; c < 3; ++c)
      if (vertex->props[k].name == std::string(1, static_cast<char>('x' + c)) && !vertex->props[k].list)
        xyz[c] = static_cast<int>(k);
  if (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0) bad("the vertex element needs the properties x, y and z");
  int indices = -1;
  for (std::size_t k = 0; k < face->props.size(); ++k)
    if (face->props[k].list && (face->props[k].name == "vertex_indices" || face->props[k].name == "vertex_index"))
      indices = static_cast<int>(k);
  if (indices < 0) bad("the face element needs a list property `vertex_indices`");

  Soup s;
  std::vector<std::vector<std::int64_t>> polys;
  std::vector<int> poly_line;
  s.xyz.reserve(static_cast<std::size_t>(vertex->count) * 3);
  const bool ascii = format == Format::ascii;
  Tokens text{std::string_view(bytes).substr(pos)};
  text.line = line + 1;
  Binary bin{std::string_view(bytes).substr(pos), 0, format == Format::big};
  // One value of type `t` (element `e`, record `r`), or the error that says where it failed.
  auto value = [&](Type t, const Element& e, std::uint64_t r) {
    double v = 0;
    if (ascii) {
      const std::string_view tok = text.next();
      if (tok.empty()) bad(fmt::format("the file ends in {} record {} of {}", e.name, r + 1, e.count));
      if (!to_number(tok, v)) bad(fmt::format("line {}: `{}` is not a number ({} record {})", text.token_line, tok, e.name, r + 1));
    } else if (!bin.read(t, v)) {
      bad(fmt::format("the file ends in {} record {} of {}", e.name, r + 1, e.count));
    }
    return v;
  };
  for (const Element& e : elements) {
    const bool is_vertex = &e == vertex;
    const bool is_face = &e == face;
    for (std::uint64_t r = 0; r < e.count; ++r) {
      if (ascii) text.skip();
      const int record_line = ascii ? text.line : 0;
      double coord[3] = {0, 0, 0};
      for (std::size_t k = 0; k < e.props.size(); ++k) {
        const Property& pr = e.props[k];
        if (!pr.list) {
          const double v = value(pr.type, e, r);
          if (is_vertex)
            for (int c = 0; c < 3; ++c)
              if (static_cast<int>(k) == xyz[c]) coord[c] = v;
          continue;
        }
        const double n = value(pr.count, e, r);
        if (!(n >= 0) || n != std::floor(n) || n > 1e6)
          bad(fmt::format("{}{} record {}: list length {} is not a count", ascii ? fmt::format("line {}: ", text.token_line) : "",
                          e.name, r + 1, n));
        const bool keep = is_face && static_cast<int>(k) == indices;
        if (keep) {
          if (n < 3)
            bad(fmt::format("{}face {} has {} vertices; a face needs at least 3",
                            ascii ? fmt::format("line {}: ", record_line) : "", r + 1, n));
          polys.emplace_back();
          poly_line.push_back(record_line);
        }
        for (long j = 0; j < static_cast<long>(n); ++j) {
          const double v = value(pr.type, e, r);
          if (keep) {
            if (v != std::floor(v))
              bad(fmt::format("{}face {}: vertex index {} is not a whole number",
                              ascii ? fmt::format("line {}: ", record_line) : "", r + 1, v));
            polys.back().push_back(static_cast<std::int64_t>(std::clamp(v, -1.0, 9e18)));
          }
        }
      }
      if (is_vertex) {
        s.xyz.insert(s.xyz.end(), {coord[0], coord[1], coord[2]});
        s.vertex_line.push_back(record_line);
      }
    }
  }
  const auto nv = static_cast<std::int64_t>(s.vertex_line.size());
  for (std::size_t f = 0; f < polys.size(); ++f) {
    const auto& poly = polys[f];
    for (std::int64_t i : poly)
      if (i < 0 || i >= nv)
        bad(fmt::format("{}face {} refers to vertex {}; vertices are numbered 0 to {}",
                        poly_line[f] ? fmt::format("line {}: ", poly_line[f]) : "", f + 1, i, nv - 1));
    for (std::size_t k = 1; k + 1 < poly.size(); ++k) {
      s.tri.insert(s.tri.end(), {static_cast<int>(poly[0]), static_cast<int>(poly[k]), static_cast<int>(poly[k + 1])});
      s.tri_line.push_back(poly_line[f]);
    }
  }
  return to_mesh_file(path, s, mm_per_unit);
}

// ---- STL ----

namespace {

// STL stores each triangle's corners; bit-identical corners are one vertex.
struct Corners {
  struct Hash {
    std::size_t operator()(const std::array<std::uint64_t, 3>& k) const {
      return std::hash<std::uint64_t>()(k[0] * 0x9E3779B97F4A7C15ull ^ (k[1] + 0x632BE59BD9B4E019ull) * 31 ^ k[2]);
    }
  };
  std::unordered_map<std::array<std::uint64_t, 3>, int, Hash> index;
  Soup& s;
  int add(double x, double y, double z, int line) {
    std::array<std::uint64_t, 3> key{std::bit_cast<std::uint64_t>(x), std::bit_cast<std::uint64_t>(y),
                                     std::bit_cast<std::uint64_t>(z)};
    auto [it, fresh] = index.emplace(key, static_cast<int>(s.vertex_line.size()));
    if (fresh) {
      s.xyz.insert(s.xyz.end(), {x, y, z});
      s.vertex_line.push_back(line);
    }
    return it->second;
  }
};

bool starts_with_solid(const std::string& b) {
  std::size_t i = 0;
  while (i < b.size() && blank(b[i])) ++i;
  return b.compare(i, 5, "solid") == 0 && (i + 5 == b.size() || blank(b[i + 5]));
}

}  // namespace

MeshFile read_stl(const std::string& path, const std::string& bytes, double mm_per_unit, const diag::Location& where) {
  auto bad = [&](const std::string& msg) { fail(where, path, msg); };
  Soup s;
  Corners corners{{}, s};
  std::uint32_t n = 0;
  if (bytes.size() >= 84) std::memcpy(&n, bytes.data() + 80, 4);
  if constexpr (std::endian::native == std::endian::big) n = __builtin_bswap32(n);
  const bool binary = bytes.size() >= 84 && bytes.size() == 84 + 50ull * n;
  if (binary) {
    if (n == 0) bad("the binary STL file has no triangle");
    s.tri.reserve(3ull * n);
    for (std::uint32_t t = 0; t < n; ++t) {
      const char* rec = bytes.data() + 84 + 50ull * t + 12;  // after the normal
      int tri[3];
      for (int c = 0; c < 3; ++c) {
        float xyz[3];
        std::memcpy(xyz, rec + 12 * c, 12);
        if constexpr (std::endian::native == std::endian::big)
          for (float& v : xyz) v = std::bit_cast<float>(__builtin_bswap32(std::bit_cast<std::uint32_t>(v)));
        tri[c] = corners.add(xyz[0], xyz[1], xyz[2], 0);
      }
      s.tri.insert(s.tri.end(), {tri[0], tri[1], tri[2]});
      s.tri_line.push_back(0);
    }
    return to_mesh_file(path, s, mm_per_unit);
  }
  if (!starts_with_solid(bytes)) {
    if (bytes.size() < 84)
      bad(fmt::format("{} bytes: too short for a binary STL (84 bytes and more) and not an ascii one (it starts with "
                      "`solid`)",
                      bytes.size()));
    bad(fmt::format("not an STL file: a binary STL of {} triangles would have {} bytes, this one has {}, and it does "
                    "not start with `solid` (ascii)",
                    n, 84 + 50ull * n, bytes.size()));
  }
  Tokens t{bytes};
  t.next();  // solid
  auto expect = [&](std::string_view word, const char* after) {
    const std::string_view got = t.next();
    if (got != word)
      bad(fmt::format("line {}: expected `{}` {}, found `{}`", t.token_line, word, after,
                      got.empty() ? std::string("the end of the file") : std::string(got.substr(0, 40))));
  };
  auto number = [&](const char* what) {
    const std::string_view tok = t.next();
    double v = 0;
    if (tok.empty()) bad(fmt::format("line {}: the file ends where a {} should be", t.token_line, what));
    if (!to_number(tok, v))
      bad(fmt::format("line {}: {} `{}` is not a number", t.token_line, what, std::string(tok.substr(0, 40))));
    return v;
  };
  std::string_view tok = t.next();
  while (!tok.empty() && tok != "facet" && tok != "endsolid") tok = t.next();  // the solid's name
  while (tok == "facet") {
    const int facet_line = t.token_line;
    expect("normal", "after `facet`");
    for (int c = 0; c < 3; ++c) number("normal coordinate");
    expect("outer", "after the facet normal");
    expect("loop", "after `outer`");
    std::vector<int> poly;
    for (tok = t.next(); tok == "vertex"; tok = t.next()) {
      const int l = t.token_line;
      const double x = number("vertex coordinate"), y = number("vertex coordinate"), z = number("vertex coordinate");
      poly.push_back(corners.add(x, y, z, l));
    }
    if (tok != "endloop")
      bad(fmt::format("line {}: expected `vertex X Y Z` or `endloop`, found `{}`", t.token_line,
                      tok.empty() ? std::string("the end of the file") : std::string(tok.substr(0, 40))));
    if (poly.size() < 3)
      bad(fmt::format("line {}: the facet has {} vertices; a face needs at least 3", facet_line, poly.size()));
    expect("endfacet", "after `endloop`");
    for (std::size_t k = 1; k + 1 < poly.size(); ++k) {
      s.tri.insert(s.tri.end(), {poly[0], poly[k], poly[k + 1]});
      s.tri_line.push_back(facet_line);
    }
    tok = t.next();
  }
  if (tok != "endsolid")
    bad(fmt::format("line {}: expected `facet` or `endsolid`, found `{}`", t.token_line,
                    tok.empty() ? std::string("the end of the file") : std::string(tok.substr(0, 40))));
  if (s.tri.empty()) bad("the ascii STL file has no facet");
  return to_mesh_file(path, s, mm_per_unit);
}

}  // namespace weave::geom::detail
