// weave's own PLY and STL readers and the mesh path checks (issue 15 item 11): good files in every encoding, bad ones located, nothing on stderr.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <atomic>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <unistd.h>
#include <vector>

#include <fmt/core.h>

#include "user_error.hpp"
#include "weave/diag/read_input.hpp"
#include "weave/geom/check_surface.hpp"
#include "weave/geom/read_mesh_file.hpp"

using namespace weave::geom;
using weave::test::user_error;
namespace fs = std::filesystem;

namespace {

const weave::diag::Location recipe{"piece.weave", 4, 11};

struct Scratch {
  fs::path dir = fs::temp_directory_path() / ("weave_mesh_readers_" + std::to_string(::getpid()));
  Scratch() { fs::create_directories(dir); }
  ~Scratch() { fs::remove_all(dir); }
  std::string write(const std::string& name, const std::string& bytes) const {
    const std::string p = (dir / name).string();
    std::ofstream(p, std::ios::binary) << bytes;
    return p;
  }
};

// The unit square as two triangles, corners (0,0,0) (1,0,0) (1,1,0) (0,1,0).
const float kSquare[4][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
const int kFaces[2][3] = {{0, 1, 2}, {0, 2, 3}};

template <class T>
void put(std::string& out, T v, bool big) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (big != (std::endian::native == std::endian::big)) std::reverse(b, b + sizeof(T));
  out.append(reinterpret_cast<const char*>(b), sizeof(T));
}

// A binary PLY with an extra vertex property (a double), an extra element and a uchar/int list.
std::string binary_ply(bool big) {
  std::string s = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                  " 1.0\ncomment test\nelement vertex 4\nproperty float x\nproperty float y\nproperty double "
                  "quality\nproperty float z\nelement face 2\nproperty list uchar int vertex_indices\n"
                  "element edge 1\nproperty int vertex1\nproperty int vertex2\nend_header\n";
  for (const auto& v : kSquare) {
    put(s, v[0], big);
    put(s, v[1], big);
    put(s, 0.5, big);
    put(s, v[2], big);
  }
  for (const auto& f : kFaces) {
    put(s, static_cast<std::uint8_t>(3), big);
    for (int i : f) put(s, static_cast<std::int32_t>(i), big);
  }
  put(s, std::int32_t{0}, big);
  put(s, std::int32_t{1}, big);
  return s;
}

std::string binary_stl() {
  std::string s(80, ' ');
  put(s, std::uint32_t{2}, false);
  for (const auto& f : kFaces) {
    for (float n : {0.f, 0.f, 1.f}) put(s, n, false);
    for (int i : f)
      for (float c : kSquare[i]) put(s, c, false);
    put(s, std::uint16_t{0}, false);
  }
  return s;
}

// Runs `fn` with stderr redirected; returns what was written to it.
template <class Fn>
std::string stderr_of(Fn&& fn) {
  std::fflush(stderr);
  const std::string path = (fs::temp_directory_path() / ("weave_stderr_" + std::to_string(::getpid()))).string();
  const int saved = ::dup(2);
  std::FILE* f = std::fopen(path.c_str(), "w");
  ::dup2(::fileno(f), 2);
  fn();
  std::fflush(stderr);
  ::dup2(saved, 2);
  ::close(saved);
  std::fclose(f);
  std::ifstream in(path);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  fs::remove(path);
  return text;
}

}  // namespace

TEST_CASE("mesh readers: PLY ascii, binary little and big endian, STL ascii and binary give the same square", "[geom][input][ply][stl]") {
  Scratch s;
  const std::string ascii_ply =
      "ply\r\nformat ascii 1.0\r\nelement vertex 4\r\nproperty float x\r\nproperty float y\r\nproperty float z\r\n"
      "element face 1\r\nproperty list uchar int vertex_indices\r\nend_header\r\n0 0 0\r\n1 0 0\r\n1 1 0\r\n0 1 0\r\n"
      "4 0 1 2 3\r\n";
  const std::string ascii_stl =
      "solid sq\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n   vertex 1 1 0\n  endloop\n"
      " endfacet\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 1 0\n   vertex 0 1 0\n  endloop\n"
      " endfacet\nendsolid sq\n";
  // A binary STL whose 80-byte header starts with "solid" is still binary (its size says so).
  std::string solid_header = binary_stl();
  solid_header.replace(0, 5, "solid");
  const std::vector<std::pair<std::string, std::string>> files = {
      {"le.ply", binary_ply(false)}, {"be.PLY", binary_ply(true)}, {"ascii.ply", ascii_ply},
      {"bin.stl", binary_stl()},     {"ascii.stl", ascii_stl},     {"solid_header.stl", solid_header}};
  for (const auto& [name, bytes] : files) {
    INFO(name);
    const std::string path = s.write(name, bytes);
    MeshFile f;
    const std::string err = stderr_of([&] { f = read_mesh_file(path, 6.5, recipe); });
    CHECK(err.empty());
    CHECK(f.mesh.vertices() == 4);
    CHECK(f.mesh.faces() == 2);
    CHECK(f.mesh.V.colwise().maxCoeff().isApprox(Eigen::RowVector3d(6.5, 6.5, 0)));
    const SurfaceStats st = check_surface(f.mesh, recipe, &f);
    CHECK(st.euler == 1);
    CHECK(st.boundary_loops == 1);
  }
  // Ascii records keep their lines (diagnostics point at them).
  MeshFile a = read_mesh_file(s.write("lines.ply", ascii_ply), 1, recipe);
  CHECK(a.face_line == std::vector<int>{14, 14});
  MeshFile b = read_mesh_file(s.write("lines.stl", ascii_stl), 1, recipe);
  CHECK(b.face_line == std::vector<int>{2, 9});
}

TEST_CASE("mesh readers: a bad PLY or STL is a located error naming the file, with nothing on stderr", "[geom][input][ply][stl]") {
  Scratch s;
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
  const std::string faces = "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  std::string truncated = binary_ply(false);
  truncated.resize(truncated.size() - 20);
  const std::vector<std::tuple<std::string, std::string, std::string>> cases = {
      {"garbage.ply", "garbage\n", "a PLY file starts with the line `ply`"},
      {"noend.ply", head, "the PLY header has no `end_header` line"},
      {"format.ply", "ply\nformat binary_middle_endian 1.0\nend_header\n", "unknown format `binary_middle_endian`"},
      {"type.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n", "unknown property type `quad`"},
      {"huge.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\nproperty float "
                   "y\nproperty float z\nend_header\n" + std::string(12, '\0'),
       "declares 4000000000 vertex records"},
      {"cloud.ply", head + "end_header\n0 0 0\n1 0 0\n0 1 0\n", "but no face: a point cloud is not a surface"},
      {"nan.ply", head + faces + "0 0 0\n1 zz 0\n0 1 0\n3 0 1 2\n", "line 11: `zz` is not a number"},
      {"index.ply", head + faces + "0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n", "line 13: face 1 refers to vertex 7; vertices are numbered 0 to 2"},
      {"two.ply", head + faces + "0 0 0\n1 0 0\n0 1 0\n2 0 1\n", "line 13: face 1 has 2 vertices"},
      {"short.ply", truncated, "the file ends in face record"},
      {"garbage.stl", std::string(300, '\x07'), "not an STL file: a binary STL of"},
      {"tiny.stl", "abc", "3 bytes: too short for a binary STL"},
      {"cut.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0\n", "line 6: the file ends where a vertex coordinate should be"},
      {"word.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\nendloop\nend\n",
       "line 8: expected `endfacet` after `endloop`, found `end`"},
      {"empty_solid.stl", "solid x\nendsolid x\n", "the ascii STL file has no facet"},
      {"zero.stl", std::string(80, ' ') + std::string(4, '\0'), "the binary STL file has no triangle"},
  };
  for (const auto& [name, bytes, expect] : cases) {
    INFO(name);
    const std::string path = s.write(name, bytes);
    std::string err;
    const std::string printed = stderr_of([&] { err = user_error([&] { read_mesh_file(path, 1, recipe); }); });
    CHECK(printed.empty());
    CHECK_THAT(err, Catch::StartsWith("piece.weave:4:11: error: cannot read mesh `" + path + "`: ") && Catch::Contains(expect));
  }
}

TEST_CASE("mesh readers: folders, devices, empty files and missing or unknown extensions are refused by name", "[geom][input]") {
  Scratch s;
  fs::create_directories(s.dir / "folder.obj");
  const std::vector<std::pair<std::string, std::string>> cases = {
      {(s.dir / "folder.obj").string(), "it is a folder, not a file"},
      {"/dev/null", "it is a device, not a file"},
      {"/dev/zero", "it is a device, not a file"},
      {(s.dir / (std::string(300, 'm') + ".obj")).string(), "the name is too long"},
      {s.write("empty.stl", ""), "the file is empty (0 bytes)"},
      {s.write("hostname", "box\n"), "the file name has no extension; name it .obj, .off, .ply or .stl"},
      {s.write("mesh.", "x"), "the file name has no extension"},
      {s.write("mesh.3ds", "x"), "unknown mesh format `.3ds`"},
      {(s.dir / "missing.obj").string(), "the file does not exist"},
  };
  for (const auto& [path, expect] : cases) {
    INFO(path);
    const std::string err = user_error([&] { read_mesh_file(path, 1, recipe); });
    CHECK_THAT(err, Catch::StartsWith("piece.weave:4:11: error: cannot read mesh `" + path + "`: " + expect));
  }
  // A text mesh's own error stays at FILE:LINE, with a note at the recipe's mesh.
  const std::string bad = s.write("bad.obj", "v 0 0 0\nv 1 0\n");
  const std::string err = user_error([&] { read_mesh_file(bad, 1, recipe); });
  CHECK_THAT(err, Catch::Contains(bad + ":2:1: error: vertex needs three numbers") &&
                      Catch::Contains("piece.weave:4:11: note: while reading the mesh `" + bad + "` named here"));
}

TEST_CASE("read_mesh_file: OBJ coordinates and vertex numbers are what std::from_chars reads, in every spelling", "[geom][input]") {
  // Random doubles printed in the ways exporters print them (%.7g as the benchmark's refined mesh,
  // %.17g, fixed, exponents, leading zeros, signs), and spellings at the edges of the reader's
  // inline path (16+ significant digits, powers of ten beyond 1e22, -0, 1e+5): each read bit for
  // bit as std::from_chars reads the same token.
  std::vector<std::string> tokens = {"0",      "-0",     "0.0",        "00012.5000", "1e+5",   "1E-3",       "-1.5e0",
                                     "123456789012345", "1234567890123456", "0.000000000000000000000001", "1e22", "1e23",
                                     "9007199254740993", "4.9406564584124654e-324", "1.7976931348623157e308", "0.1", "-.5e1x"};
  tokens.pop_back();  // a spelling std::from_chars stops inside is an error either way (tested elsewhere)
  std::mt19937_64 rng(23);
  std::uniform_real_distribution<double> mag(-12, 12);
  for (int k = 0; k < 3000; ++k) {
    const double x = (rng() % 2 ? -1 : 1) * std::pow(10.0, mag(rng)) * std::uniform_real_distribution<double>(1, 10)(rng);
    const char* formats[] = {"%.7g", "%.17g", "%.3f", "%.6e", "%.15g", "%.10f"};
    char buf[64];
    std::snprintf(buf, sizeof buf, formats[k % 6], x);
    tokens.emplace_back(buf);
  }
  while (tokens.size() % 3) tokens.emplace_back("1");
  std::string obj;
  for (std::size_t i = 0; i < tokens.size(); i += 3) obj += "v " + tokens[i] + " " + tokens[i + 1] + "\t" + tokens[i + 2] + "\n";
  obj += "f 1 2 3\nf 0000000001 3 0000000000004\n";  // vertex numbers past nine digits go to the library
  Scratch s;
  const MeshFile f = read_mesh_file(s.write("spellings.obj", obj), 1.0, recipe);
  REQUIRE(f.mesh.vertices() == static_cast<int>(tokens.size() / 3));
  for (std::size_t i = 0; i < tokens.size(); ++i) {
    double want = 0;
    const auto [p, ec] = std::from_chars(tokens[i].data(), tokens[i].data() + tokens[i].size(), want);
    REQUIRE(ec == std::errc());
    const double got = f.mesh.V(static_cast<Eigen::Index>(i / 3), static_cast<Eigen::Index>(i % 3));
    INFO(tokens[i]);
    CHECK(std::bit_cast<std::uint64_t>(got) == std::bit_cast<std::uint64_t>(want));
  }
  REQUIRE(f.mesh.faces() == 2);
  CHECK(f.mesh.F(1, 0) == 0);
  CHECK(f.mesh.F(1, 2) == 3);
}

TEST_CASE("read_mesh_file: OBJ lines in every layout read as their words say, up to the file's last byte", "[geom][input]") {
  // The reader's number loops stop at a line's '\n' or the text's end without comparing against
  // it: a last line with no newline (ending in a digit), CR line ends, tabs, slashes, a polygon, a
  // fourth coordinate, relative vertex numbers, records that only start with `v` or `f`.
  Scratch s;
  const std::string text = std::string("# a comment\r\nvt 0 0\nv 0 0 0 1\r\nv\t1 0 0\n  v 1 1 0\nv 0 1.5e0 0\nv1 5 5 5\n") +
                           "fo 1 2 3\nf 1/1/1 2//2 3/4\nf -4 -2 -1 \r\nf\t1 2 3 4\nv 2 2 2.25";
  const MeshFile m = read_mesh_file(s.write("layout.obj", text), 2.0, recipe);
  REQUIRE(m.mesh.vertices() == 5);
  Eigen::MatrixXd V(5, 3);
  V << 0, 0, 0, 2, 0, 0, 2, 2, 0, 0, 3, 0, 4, 4, 4.5;
  CHECK(m.mesh.V == V);
  REQUIRE(m.mesh.faces() == 4);
  Eigen::MatrixXi F(4, 3);
  F << 0, 1, 2, 0, 2, 3, 0, 1, 2, 0, 2, 3;
  CHECK(m.mesh.F == F);
  CHECK(m.face_line == std::vector<int>{9, 10, 11, 11});
  // A face on the last line, no newline after its last digit; a vertex number there too long to read
  // inline; vertex numbers of 7, 8 and 9 digits (the reader takes digits 8 bytes at a time).
  const MeshFile last = read_mesh_file(s.write("last.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0000003 00000001 000000002\nf 3 1 0000000002"), 1.0, recipe);
  REQUIRE(last.mesh.faces() == 2);
  CHECK(last.mesh.F.row(0) == Eigen::RowVector3i(2, 0, 1));
  CHECK(last.mesh.F.row(1) == Eigen::RowVector3i(2, 0, 1));
  // A NUL byte inside a number ends neither the line nor the file: the line is refused where it is.
  const std::string nul_vertex = std::string("v 0 0 0\nv 1 0 0\nv 0 1") + '\0' + "5 0\nf 1 2 3\n";
  CHECK_THAT(user_error([&] { read_mesh_file(s.write("nul_vertex.obj", nul_vertex), 1.0, recipe); }),
             Catch::Contains("nul_vertex.obj:3:1: error: vertex needs three numbers"));
  const std::string nul_face = std::string("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3") + '\0';
  CHECK_THAT(user_error([&] { read_mesh_file(s.write("nul_face.obj", nul_face), 1.0, recipe); }),
             Catch::Contains("nul_face.obj:4:1: error: face vertex `3"));
  CHECK_THAT(user_error([&] { read_mesh_file(s.write("short_face.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2"), 1.0, recipe); }),
             Catch::Contains("short_face.obj:4:1: error: face has 2 vertices; a face needs at least 3"));
  CHECK_THAT(user_error([&] { read_mesh_file(s.write("short_vertex.obj", "v 0 0 0\nv 1 0 0\nv 0 1"), 1.0, recipe); }),
             Catch::Contains("short_vertex.obj:3:1: error: vertex needs three numbers"));
}

TEST_CASE("read_mesh_file: an OBJ from a pipe is refused at its bad line from the bytes read, not read again", "[geom][input]") {
  // A mesh path that is a link to the test's pipe: its bytes can be read once. The bad line's
  // message, and the message of a file with no face, are worded from what was read (a second
  // read of the pipe got nothing: no line to word, a SIGSEGV before).
  Scratch s;
  // `text` in a pipe, `name` a link to its read end; `use(path)` then the read end closed.
  auto through_pipe = [&](const std::string& name, const std::string& text, auto&& use) {
    int fds[2];
    REQUIRE(::pipe(fds) == 0);
    REQUIRE(::write(fds[1], text.data(), text.size()) == static_cast<ssize_t>(text.size()));
    ::close(fds[1]);
    const fs::path link = s.dir / name;
    fs::create_symlink(fmt::format("/proc/{}/fd/{}", ::getpid(), fds[0]), link);
    use(link.string());
    ::close(fds[0]);
  };
  auto piped = [&](const std::string& name, const std::string& text) {
    std::string err;
    through_pipe(name, text, [&](const std::string& path) { err = user_error([&] { read_mesh_file(path, 1, recipe); }); });
    return err;
  };
  // A good mesh through a pipe reads as from a file.
  through_pipe("good.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n", [&](const std::string& path) {
    const MeshFile m = read_mesh_file(path, 2.0, recipe);
    REQUIRE(m.mesh.faces() == 1);
    CHECK(m.mesh.V(2, 1) == 2.0);
  });
  CHECK_THAT(piped("bad_line.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n"),
             Catch::Contains("bad_line.obj:4:1: error: face refers to vertex 4 but only 3 vertices are defined before this line"));
  CHECK_THAT(piped("no_face.obj", "# points\nv 0 0 0\nv 1 0 0\n"),
             Catch::Contains("no_face.obj:3:1: error: the file has 2 vertices but no face line"));
}

TEST_CASE("read_mesh_file: a large OBJ read in two halves is the file read in order, errors at their lines", "[geom][input]") {
  // A 12 MB grid (two cores above 4 MB): vertices and faces in two blocks, so that the second half
  // of the bytes holds vertices and faces referring to the first half's. The mesh, the faces'
  // lines and each error against what the file says line by line.
  const int k = 400;
  std::string head, tail;
  std::vector<std::array<double, 3>> V;
  std::vector<std::array<int, 3>> F;
  std::vector<int> face_line;
  int line = 0;
  auto add_rows = [&](std::string& out, int r0, int r1) {
    for (int r = r0; r < r1; ++r)
      for (int c = 0; c < k; ++c) {
        char buf[96];
        std::snprintf(buf, sizeof buf, "v %.6f %.6f %.7g\n", c * 0.37, r * 0.41, std::sin(r * 0.1) * std::cos(c * 0.07));
        out += buf, ++line;
        double x = 0;
        std::array<double, 3> p{};
        const char* q = buf + 2;
        for (double& d : p) {
          while (*q == ' ') ++q;
          q = std::from_chars(q, q + std::strlen(q), x).ptr;
          d = x;
        }
        V.push_back(p);
      }
    for (int r = std::max(r0, 1); r < r1; ++r)
      for (int c = 1; c < k; ++c) {
        const int a = (r - 1) * k + c, b = a + 1, d = a + k, e = d + 1;  // 1-based
        out += fmt::format("f {} {} {}\nf {} {} {}\n", a, b, e, a, e, d);
        F.push_back({a - 1, b - 1, e - 1}), face_line.push_back(++line);
        F.push_back({a - 1, e - 1, d - 1}), face_line.push_back(++line);
      }
  };
  add_rows(head, 0, k / 3);
  add_rows(tail, k / 3, k);
  const std::string text = head + tail;
  REQUIRE(text.size() > (8u << 20));
  REQUIRE(head.size() < text.size() / 2);
  Scratch s;
  const MeshFile m = read_mesh_file(s.write("grid.obj", text), 1.0, recipe);
  REQUIRE(m.mesh.vertices() == static_cast<int>(V.size()));
  REQUIRE(m.mesh.faces() == static_cast<int>(F.size()));
  int wrong = 0;
  for (std::size_t v = 0; v < V.size(); ++v)
    for (int c = 0; c < 3; ++c) wrong += m.mesh.V(static_cast<Eigen::Index>(v), c) != V[v][static_cast<std::size_t>(c)];
  for (std::size_t f = 0; f < F.size(); ++f)
    for (int c = 0; c < 3; ++c) wrong += m.mesh.F(static_cast<Eigen::Index>(f), c) != F[f][static_cast<std::size_t>(c)];
  CHECK(wrong == 0);
  CHECK(m.face_line == face_line);

  // A comment line of 300 kB across the middle (longer than the reader's buffer, the middle's line
  // end far after the middle): the same mesh, the lines after it one later.
  const std::size_t at = text.find('\n', text.size() / 2) + 1;
  const int lines_before = static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
  const std::string wide = text.substr(0, at) + "# " + std::string(300000, 'x') + "\n" + text.substr(at);
  const MeshFile w = read_mesh_file(s.write("wide.obj", wide), 1.0, recipe);
  CHECK(w.mesh.V == m.mesh.V);
  CHECK(w.mesh.F == m.mesh.F);
  std::vector<int> wide_lines = m.face_line;
  for (int& l : wide_lines) l += l > lines_before;
  CHECK(w.face_line == wide_lines);

  // Relative vertex numbers in the second half: the same mesh.
  const std::string rel = text + "f -1 -2 -401\n";
  const MeshFile r = read_mesh_file(s.write("relative.obj", rel), 1.0, recipe);
  REQUIRE(r.mesh.faces() == m.mesh.faces() + 1);
  CHECK(r.mesh.F.row(r.mesh.faces() - 1) == Eigen::RowVector3i(k * k - 1, k * k - 2, k * k - 401));
  CHECK(r.face_line.back() == line + 1);
  // The second half's last line with no newline after its last digit.
  const MeshFile open_end = read_mesh_file(s.write("open_end.obj", text + "f 1 2 401"), 1.0, recipe);
  REQUIRE(open_end.mesh.faces() == m.mesh.faces() + 1);
  CHECK(open_end.mesh.F.row(open_end.mesh.faces() - 1) == Eigen::RowVector3i(0, 1, 400));

  // A face naming a vertex defined only after it, near the end: the error the file's order gives.
  const std::string forward = text + fmt::format("f 1 2 {}\nv 0 0 0\n", k * k + 1);
  CHECK_THAT(user_error([&] { read_mesh_file(s.write("forward.obj", forward), 1.0, recipe); }),
             Catch::Contains(fmt::format("forward.obj:{}:1: error: face refers to vertex {} but only {} vertices are defined before this line",
                                         line + 1, k * k + 1, k * k)));
  // A bad vertex in the second half, and one in the first: each at its line.
  const std::string bad_tail = text + "v 1 2 x\n";
  CHECK_THAT(user_error([&] { read_mesh_file(s.write("bad_tail.obj", bad_tail), 1.0, recipe); }),
             Catch::Contains(fmt::format("bad_tail.obj:{}:1: error: vertex needs three numbers", line + 1)));
  const std::string bad_head = "v 1 2 x\n" + text;
  CHECK_THAT(user_error([&] { read_mesh_file(s.write("bad_head.obj", bad_head), 1.0, recipe); }),
             Catch::Contains("bad_head.obj:1:1: error: vertex needs three numbers"));
  // A vertex that the scale takes past the doubles, in the second half, then in both: the first in the file is named.
  const std::string far_tail = text + "v 1e300 0 0\n";
  CHECK_THAT(user_error([&] { read_mesh_file(s.write("far_tail.obj", far_tail), 1e10, recipe); }),
             Catch::Contains(fmt::format("far_tail.obj:{}: error: vertex {} has a coordinate that is not a finite number",
                                         line + 1, k * k + 1)));
  const std::string far_both = "v 0 1e300 0\n" + far_tail;
  CHECK_THAT(user_error([&] { read_mesh_file(s.write("far_both.obj", far_both), 1e10, recipe); }),
             Catch::Contains("far_both.obj:1: error: vertex 1 has a coordinate that is not a finite number"));
}

namespace {

// A k x k grid as OBJ text: its vertices, then its faces.
std::string grid_obj(int k) {
  std::string out;
  for (int r = 0; r < k; ++r)
    for (int c = 0; c < k; ++c) out += fmt::format("v {:.3f} {:.3f} {:.3f}\n", c * 0.5, r * 0.5, std::sin(r * 0.1));
  for (int r = 1; r < k; ++r)
    for (int c = 1; c < k; ++c) {
      const int a = (r - 1) * k + c, b = a + 1, d = a + k, e = d + 1;
      out += fmt::format("f {} {} {}\nf {} {} {}\n", a, b, e, a, e, d);
    }
  return out;
}

// `change` once, after the first chunk a reader of the file reads (from any thread).
struct ChangeAfterFirstChunk {
  std::atomic<bool> done{false};
  explicit ChangeAfterFirstChunk(std::function<void()> change) {
    weave::diag::testing::after_chunk = [this, change] {
      if (!done.exchange(true)) change();
    };
  }
  ~ChangeAfterFirstChunk() { weave::diag::testing::after_chunk = nullptr; }
};

}  // namespace

TEST_CASE("read_mesh_file: an OBJ cut short or grown while it is read is refused, not taken as it ends", "[geom][input]") {
  Scratch s;
  // Small (read whole, 64 KiB a chunk) and large (4 MB or more: in halves, one core each).
  for (const int k : {70, 300}) {
    const std::string text = grid_obj(k);
    INFO("grid " << k << ", " << text.size() << " bytes");
    REQUIRE(text.size() > 3 * 65536);
    REQUIRE((k < 100) == (text.size() < (4u << 20)));
    const std::string path = s.write("grid.obj", text);
    const MeshFile whole = read_mesh_file(path, 1.0, recipe);  // the control
    CHECK(whole.mesh.faces() == 2 * (k - 1) * (k - 1));
    // Cut at a line's end in the faces: before, the faces before the cut made a smaller mesh, silently.
    const std::size_t cut = text.find('\n', text.size() / 3) + 1;
    {
      ChangeAfterFirstChunk truncate([&] { REQUIRE(::truncate(path.c_str(), static_cast<off_t>(cut)) == 0); });
      CHECK_THAT(user_error([&] { read_mesh_file(path, 1.0, recipe); }),
                 Catch::Contains(fmt::format("grid.obj: error: the file changed while it was read ({} bytes at open, ", text.size())) &&
                     Catch::Contains("read it again when the program writing it has finished"));
      CHECK(truncate.done);
    }
    s.write("grid.obj", text);
    {
      ChangeAfterFirstChunk grow([&] { std::ofstream(path, std::ios::app) << "f 1 2 3\n"; });
      CHECK_THAT(user_error([&] { read_mesh_file(path, 1.0, recipe); }),
                 Catch::Contains(fmt::format("grid.obj: error: the file changed while it was read ({} bytes at open, ", text.size())));
      CHECK(grow.done);
    }
    s.write("grid.obj", text);
  }
}
