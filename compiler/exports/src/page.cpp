// The piece's page: HTML around the inlined three.js, the page script, the map pictures and the SVG length plot.
#include "weave/exports/page.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <iterator>
#include <map>
#include <type_traits>

#include <fmt/format.h>
#include <nlohmann/json.hpp>
#include <tbb/parallel_invoke.h>

#include "scripts.hpp"
#include "weave/diag/diagnostics.hpp"

namespace weave::exports {
namespace {

using json = nlohmann::ordered_json;

std::string html_escape(const std::string& s) {
  std::string o;
  for (char c : s) switch (c) {
      case '&': o += "&amp;"; break;
      case '<': o += "&lt;"; break;
      case '>': o += "&gt;"; break;
      case '"': o += "&quot;"; break;
      case '\'': o += "&#39;"; break;
      default: o += c;
    }
  return o;
}

std::string base64(const std::string& bytes) {
  static constexpr char k[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string o;
  o.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 | static_cast<unsigned char>(bytes[i + 1]) << 8 |
                       static_cast<unsigned char>(bytes[i + 2]);
    o += {k[v >> 18], k[(v >> 12) & 63], k[(v >> 6) & 63], k[v & 63]};
  }
  if (i + 1 == bytes.size()) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    o += {k[v >> 18], k[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == bytes.size()) {
    const unsigned v = static_cast<unsigned char>(bytes[i]) << 16 | static_cast<unsigned char>(bytes[i + 1]) << 8;
    o += {k[v >> 18], k[(v >> 12) & 63], k[(v >> 6) & 63], '='};
  }
  return o;
}

std::string hex(wcode::Rgb c) { return fmt::format("#{:02x}{:02x}{:02x}", c.r, c.g, c.b); }

// JSON inside <script>: '<' only occurs in strings, where \u003c means the same.
std::string script_json(const json& j) {
  std::string s = j.dump();
  std::string o;
  o.reserve(s.size());
  for (char c : s) o += c == '<' ? std::string("\\u003c") : std::string(1, c);
  return o;
}

// A script body inlined into <script>: it must not close the element early.
std::string_view checked_script(std::string_view js, const char* what) {
  // Case-insensitive search from each '<' (found by memchr), not over a lowered copy of the whole
  // script (three.js is 600 kB, inlined on every page).
  auto at = [&js](std::size_t i, std::string_view lower) {
    if (js.size() - i < lower.size()) return false;
    for (std::size_t k = 0; k < lower.size(); ++k)
      if (std::tolower(static_cast<unsigned char>(js[i + k])) != lower[k]) return false;
    return true;
  };
  bool bad = false;
  for (std::size_t i = js.find('<'); i != std::string_view::npos && !bad; i = js.find('<', i + 1))
    bad = at(i, "</script") || at(i, "<!--");
  WEAVE_ASSERT(!bad, fmt::format("{} cannot be inlined: it contains </script or <!--", what));
  return js;
}

double stitch_height(const Draft& d) { return d.stitch_height_mm.value_or(1.0); }

std::vector<WarpLength> lengths_of(const PageInput& in) {
  if (!in.lengths.empty()) return in.lengths;
  std::vector<WarpLength> out;
  for (int j = 1; j <= in.draft.warps; ++j) out.push_back({j, std::nullopt, in.draft.releases(j) * stitch_height(in.draft)});
  return out;
}

}  // namespace

char* fixed3(char* p, char* end, double x) {
  // Below 1e6 the scaled value s = |x| * 1000 is within 1.2e-7 of the exact product, so when its
  // fraction is not within 1e-6 of one half, rounding s is rounding the exact value; the rest
  // (ties, large values, inf, nan) goes through to_chars. Three times quicker than to_chars.
  const double a = std::fabs(x);
  if (a < 1e6 && end - p >= 16) {
    const double s = a * 1000.0;
    const double f = std::floor(s);
    if (std::fabs(s - f - 0.5) > 1e-6) {
      const auto n = static_cast<std::uint64_t>(f) + (s - f > 0.5 ? 1 : 0);
      if (std::signbit(x)) *p++ = '-';
      p = std::to_chars(p, end, n / 1000).ptr;
      const auto r = static_cast<unsigned>(n % 1000);
      p[0] = '.';
      p[1] = static_cast<char>('0' + r / 100);
      p[2] = static_cast<char>('0' + r / 10 % 10);
      p[3] = static_cast<char>('0' + r % 10);
      return p + 4;
    }
  }
  return std::to_chars(p, end, x, std::chars_format::fixed, 3).ptr;
}

namespace {

// Text appended through a cursor to a string grown ahead of it, so that each of the scene's
// hundreds of thousands of numbers is formatted in place (fixed3 and std::to_chars, the text
// fmt's "{:.3f}" and "{}" give) without a call to append it.
class SceneText {
 public:
  /// About `expected` bytes of text to come.
  SceneText(std::string& s, std::size_t expected) : s_(s), n_(s.size()) {
    s_.reserve(n_ + expected + kRoom);
    s_.resize(n_ + expected + kRoom);
  }
  SceneText(const SceneText&) = delete;
  SceneText& operator=(const SceneText&) = delete;
  ~SceneText() { s_.resize(n_); }
  void text(std::string_view t) { n_ = static_cast<std::size_t>(std::copy(t.begin(), t.end(), room(t.size())) - s_.data()); }
  void text(char c) { *room(1) = c, ++n_; }
  template <typename T>
  void num(T x, bool comma) {
    char* p = room(kRoom);
    char* const end = p + kRoom;
    if (comma) *p++ = ',';
    if constexpr (std::is_floating_point_v<T>) p = fixed3(p, end, x);
    else p = std::to_chars(p, end, x).ptr;
    n_ = static_cast<std::size_t>(p - s_.data());
  }

 private:
  static constexpr std::size_t kRoom = 400;  // a comma and any double (1e308 has 309 digits)
  char* room(std::size_t k) {
    if (s_.size() - n_ < k) s_.resize(std::max(2 * s_.size(), n_ + k));
    return s_.data() + n_;
  }
  std::string& s_;
  std::size_t n_;
};

// The colours of the 3D view, written into the page's data for its script and used by its
// legend: one table, so that the legend shows what is drawn.
struct ViewColours {
  const char* full = "#7d8fa8";  // a full row (and its dark neighbour)
  const char* full_dark = "#5f7089";
  const char* short_row = "#f28c28";  // the shortest row (and its dark neighbour)
  const char* short_dark = "#cf6a12";
  const char* inlay = "#e0338a";      // the row before an in-lay
  const char* first_row = "#2ca25f";  // row 1, woven first
  const char* dart_cut = "#ff2d2d";
  const char* dart_sew = "#ffffff";
  const char* direction = "#ffd400";  // the weaving direction's arrow
};
constexpr ViewColours kColours;

json colours_json() {
  return {{"full", kColours.full},         {"full_dark", kColours.full_dark}, {"short", kColours.short_row},
          {"short_dark", kColours.short_dark}, {"inlay", kColours.inlay},     {"first_row", kColours.first_row},
          {"dart_cut", kColours.dart_cut}, {"dart_sew", kColours.dart_sew},   {"direction", kColours.direction}};
}

// Warp numbers as the operator reads them: runs "3-9", every other warp "1, 3, ..., 41" (a plain
// weave's lifts), else single numbers; "none" for none. `bits` per warp, warp j at j - 1.
std::string warp_list(const std::vector<std::uint8_t>& bits) {
  std::vector<int> on;
  for (std::size_t j = 0; j < bits.size(); ++j)
    if (bits[j]) on.push_back(static_cast<int>(j) + 1);
  if (on.empty()) return "none";
  std::string s;
  for (std::size_t i = 0; i < on.size();) {
    std::size_t k = i;
    while (k + 1 < on.size() && on[k + 1] == on[k] + 1) ++k;
    std::size_t e = i;
    while (e + 1 < on.size() && on[e + 1] == on[e] + 2) ++e;
    if (!s.empty()) s += ", ";
    if (k > i) {
      s += fmt::format("{}-{}", on[i], on[k]);
      i = k + 1;
    } else if (e >= i + 3) {
      s += fmt::format("{}, {}, ..., {}", on[i], on[i + 1], on[e]);
      i = e + 1;
    } else {
      s += fmt::format("{}", on[i]);
      ++i;
    }
  }
  return s;
}

// The in-lays: after which row each goes in, and its material.
std::string inlay_table(const PageInput& in) {
  const Draft& d = in.draft;
  std::string rows;
  auto row = [&](const std::string& when, const std::string& material) {
    const Material m = material_of(in.materials, material);
    rows += fmt::format("<tr><td>{}</td><td><span class=\"swatch\" style=\"background:{}\"></span>{}</td></tr>\n", when,
                        hex(m.colour), html_escape(material));
  };
  for (const auto& m : d.inlays_before_first) row("before row 1", m);
  for (int p = 1; p <= d.pick_count(); ++p)
    for (const auto& m : d.pick(p).inlays_after) row(fmt::format("after row {}", p), m);
  if (rows.empty()) return "<p class=\"note\" id=\"inlay-table\">No in-lays in this job.</p>\n";
  return "<table id=\"inlay-table\">\n<tr><th>when</th><th>material laid in</th></tr>\n" + rows + "</table>\n";
}

// The operator's sheet: per row (W-code row = pick) a box to tick, the shuttle's way, the warps
// lifted (B) and released (C; the others are held), the weft paid out and where the machine
// stops before it. Shown in print only.
std::string pick_list(const PageInput& in) {
  const Draft& d = in.draft;
  std::string s =
      "<section id=\"pick-list\">\n<h2>Pick list</h2>\n<p class=\"note\">One line per W-code row, woven top to "
      "bottom; tick each when it is woven. Warps 1-based; a warp not released is held by its beam.</p>\n"
      "<table id=\"pick-table\">\n<thead><tr><th>&#10003;</th><th>row</th><th>shuttle</th><th>lifted warps</th>"
      "<th>released warps</th><th>weft (mm)</th><th>pause before</th></tr></thead>\n<tbody>\n";
  for (int p = 1; p <= d.pick_count(); ++p) {
    const Pick& k = d.pick(p);
    std::string pauses;
    for (const auto& x : k.pauses_before) pauses += (pauses.empty() ? "" : "; ") + html_escape(x);
    s += fmt::format("<tr><td class=\"tick\">&#9744;</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>\n",
                     p, k.shuttle ? "right to left" : "left to right", warp_list(k.lift), warp_list(k.release),
                     k.length_mm ? fmt::format("{:.1f}", *k.length_mm) : std::string("-"), pauses);
  }
  s += "</tbody>\n</table>\n</section>\n";
  return s;
}

// The scene as JSON text, in three parts that are independent (one core each, bench/notes.md)
// and make the scene when appended in order: the positions, the triangles, and the rest. The big
// arrays are written directly (a DOM of millions of numbers is slow).
void scene_positions(const PageInput& in, std::string& out) {
  SceneText o(out, in.mesh.positions.size() * 9 + 64);
  o.text("{\"positions\":[");
  for (std::size_t i = 0; i < in.mesh.positions.size(); ++i) o.num(in.mesh.positions[i], i > 0);
}

void scene_tris(const PageInput& in, std::string& out) {
  SceneText o(out, in.mesh.faces.size() * 30 + 64);
  o.text("],\"tris\":[");
  bool first = true;
  for (const auto& f : in.mesh.faces)
    for (std::size_t k = 1; k + 1 < f.vertices.size(); ++k) {
      o.num(f.vertices[0], !first), o.num(f.vertices[k], true), o.num(f.vertices[k + 1], true);
      first = false;
    }
}

void scene_rest(const PageInput& in, std::string& out) {
  const Draft& d = in.draft;
  std::size_t expected = in.mesh.vertex_warp.size() * 4 + in.mesh.faces.size() * 10 +
                         static_cast<std::size_t>(d.pick_count()) * 8 + d.warp_materials.size() * 16 + 4096;
  for (const auto& l : in.mesh.warp_lines) expected += l.vertices.size() * 8 + 16;
  SceneText o(out, expected);
  auto ints = [&](const std::vector<int>& v) {
    o.text('[');
    for (std::size_t i = 0; i < v.size(); ++i) o.num(v[i], i > 0);
    o.text(']');
  };
  o.text("],\"tri_pick\":[");
  bool first = true;
  for (const auto& f : in.mesh.faces)
    for (std::size_t k = 1; k + 1 < f.vertices.size(); ++k) {
      o.num(f.pick, !first);
      first = false;
    }
  o.text("],\"warp_lines\":[");
  for (std::size_t i = 0; i < in.mesh.warp_lines.size(); ++i) {
    o.text(i ? ",{\"warp\":" : "{\"warp\":");
    o.num(in.mesh.warp_lines[i].warp, false);
    o.text(",\"v\":");
    ints(in.mesh.warp_lines[i].vertices);
    o.text('}');
  }
  o.text("],\"vertex_warp\":");
  ints(in.mesh.vertex_warp);
  o.text(",\"short\":[");
  for (int p = 1; p <= d.pick_count(); ++p) o.num(d.pick(p).shortness(), p > 1);
  o.text("],\"inlay\":[");
  for (int p = 1; p <= d.pick_count(); ++p) o.num(d.pick(p).inlays_after.empty() ? 0 : 1, p > 1);
  o.text("],");
  // The small rest through the JSON library (names are user text: escaped there).
  json materials = json::object();
  for (const auto& m : d.warp_materials)
    if (!materials.contains(m)) {
      const Material mat = material_of(in.materials, m);
      materials[m] = {{"color", m.empty() ? std::string("#c8c8c8") : hex(mat.colour)}, {"stiff", mat.stiff}};
    }
  json darts = json::array();
  for (const DartCut& c : in.darts) darts.push_back({{"from", c.from}, {"to", c.to}, {"automatic", c.automatic}});
  json prediction;  // null without one
  if (in.prediction) {
    auto fabric = [](const LaidFabric& f) {
      auto mm = [](double x) { return std::round(x * 1000) / 1000; };
      json pos = json::array(), strain = json::array();
      for (double x : f.positions) pos.push_back(mm(x));
      for (double x : f.strain_pct) strain.push_back(std::round(x * 100) / 100);
      return json{{"positions", pos}, {"quads", f.quads}, {"strain", strain}, {"step", f.step}};
    };
    const auto& sc = in.prediction->scale;
    prediction = {{"woven", fabric(in.prediction->woven)},
                  {"flat", fabric(in.prediction->flat)},
                  {"scale", {{"top_pct", sc.top_pct}, {"low", sc.low}, {"mid", sc.mid}, {"high", sc.high}}}};
  }
  json rest = {{"piece", d.piece}, {"surface", in.mesh.on_surface}, {"step", in.mesh.step}, {"picks", d.pick_count()},
               {"warp_material", d.warp_materials}, {"materials", materials}, {"darts", darts},
               {"colours", colours_json()}, {"prediction", prediction}};
  // [pick, warp, k] for each warp a pick releases k > 1 stitch heights (its row repeats C), for the
  // hover; absent when no row does, so such pages are as before.
  json releases = json::array();
  for (int p = 1; p <= d.pick_count(); ++p)
    for (int j = 1; j <= d.warps; ++j)
      if (const int k = d.pick(p).release[static_cast<std::size_t>(j - 1)]; k > 1) releases.push_back({p, j, k});
  if (!releases.empty()) rest["releases"] = releases;
  o.text(std::string_view(script_json(rest)).substr(1));  // without its opening brace
}

// `source = auto`'s screened planes over the sphere of directions, as inline SVG: each normal,
// turned to z >= 0 (a plane's two normals cut the same warps), on Lambert's equal-area disk seen
// from +z (the rim is z = 0), coloured by its score's rank among the planes that fit (green best,
// red worst), grey when it does not fit; the chosen plane ringed.
std::string source_plot(const PageInput& in) {
  const double S = 360, C = S / 2, R = S / 2 - 24;
  auto xy = [&](std::array<double, 3> n) {
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    for (double& c : n) c /= len > 0 ? len : 1;
    if (n[2] < 0)
      for (double& c : n) c = -c;
    const double k = std::sqrt(2 / (1 + n[2])) / std::sqrt(2.0);  // the rim at radius 1
    return std::pair{C + R * k * n[0], C - R * k * n[1]};
  };
  std::vector<double> fit_scores;
  for (const auto& p : in.source_planes)
    if (p.fits) fit_scores.push_back(p.total);
  std::sort(fit_scores.begin(), fit_scores.end());
  auto colour = [&](const SourcePlane& p) -> std::string {
    if (!p.fits) return "#bbbbbb";
    const auto rank = std::lower_bound(fit_scores.begin(), fit_scores.end(), p.total) - fit_scores.begin();
    const double t = fit_scores.size() > 1 ? static_cast<double>(rank) / static_cast<double>(fit_scores.size() - 1) : 0;
    // green (26,152,80) -> yellow (254,224,139) -> red (215,48,39)
    auto mix = [](double a, double b, double u) { return static_cast<int>(std::lround(a + (b - a) * u)); };
    const double u = t < 0.5 ? 2 * t : 2 * t - 1;
    return t < 0.5 ? fmt::format("#{:02x}{:02x}{:02x}", mix(26, 254, u), mix(152, 224, u), mix(80, 139, u))
                   : fmt::format("#{:02x}{:02x}{:02x}", mix(254, 215, u), mix(224, 48, u), mix(139, 39, u));
  };
  std::string s = fmt::format(
      "<svg id=\"source-plot\" xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 {0} {0}\" width=\"{0}\" height=\"{0}\" "
      "role=\"img\" aria-label=\"source candidates over the sphere of directions\">\n"
      "<circle cx=\"{1}\" cy=\"{1}\" r=\"{2}\" fill=\"#fff\" stroke=\"#999\"/>\n"
      "<line x1=\"{3}\" x2=\"{4}\" y1=\"{1}\" y2=\"{1}\" stroke=\"#e3e3e3\"/><line y1=\"{3}\" y2=\"{4}\" x1=\"{1}\" "
      "x2=\"{1}\" stroke=\"#e3e3e3\"/>\n"
      "<text x=\"{5}\" y=\"{6}\" font-size=\"12\">+x</text><text x=\"{7}\" y=\"16\" font-size=\"12\">+y</text>"
      "<text x=\"{8}\" y=\"{9}\" font-size=\"11\">+z</text>\n",
      S, C, R, C - R, C + R, C + R + 4, C + 4, C + 4, C + 4, C - 4);
  for (const auto& p : in.source_planes) {
    const auto [x, y] = xy(p.normal);
    s += fmt::format("<circle class=\"plane\" cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"4\" fill=\"{}\"><title>normal [{:.3f}, {:.3f}, {:.3f}]: "
                     "{}</title></circle>\n",
                     x, y, colour(p), p.normal[0], p.normal[1], p.normal[2],
                     p.fits ? fmt::format("score {:.3f}", p.total) : std::string("does not fit"));
  }
  if (in.chosen_normal) {
    const auto [x, y] = xy(*in.chosen_normal);
    s += fmt::format("<circle id=\"chosen-source\" cx=\"{:.1f}\" cy=\"{:.1f}\" r=\"9\" fill=\"none\" stroke=\"#000\" "
                     "stroke-width=\"2\"><title>chosen: {}</title></circle>\n",
                     x, y, html_escape(in.chosen_source));
  }
  s += "</svg>\n";
  return s;
}

// The coverage histogram in the style of the paper's figure: per distance bin, the share of the
// form's area that far from the fabric, the piece's bar beside the flat-woven one's.
std::string coverage_plot(const PredictionView& p) {
  const double W = 900, H = 300, left = 60, right = 20, top = 20, bottom = 50;
  const int n = static_cast<int>(p.coverage.size());
  double hi = 0;
  for (const auto& b : p.coverage) hi = std::max({hi, b.woven_share, b.flat_share});
  hi = std::max(10.0, std::ceil(hi * 100 / 10) * 10);  // %
  const double slot = (W - left - right) / std::max(1, n);
  auto Y = [&](double pct) { return top + (1 - pct / hi) * (H - top - bottom); };
  std::string s = fmt::format(
      "<svg id=\"coverage-plot\" xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 {0} {1}\" width=\"{0}\" height=\"{1}\" "
      "role=\"img\" aria-label=\"coverage: share of the form's area by distance to the fabric\">\n"
      "<rect x=\"{2}\" y=\"{3}\" width=\"{4}\" height=\"{5}\" fill=\"#fff\" stroke=\"#999\"/>\n",
      W, H, left, top, W - left - right, H - top - bottom);
  for (double v = 0; v <= hi + 1e-9; v += hi / 5)
    s += fmt::format("<line x1=\"{0}\" x2=\"{1}\" y1=\"{2:.1f}\" y2=\"{2:.1f}\" stroke=\"#e3e3e3\"/><text x=\"{3}\" y=\"{4:.1f}\" "
                     "text-anchor=\"end\" font-size=\"11\">{5:g}</text>\n",
                     left, W - right, Y(v), left - 6, Y(v) + 4, v);
  for (int k = 0; k < n; ++k) {
    const auto& b = p.coverage[static_cast<std::size_t>(k)];
    const double x = left + k * slot;
    const std::string label = std::isfinite(b.to_mm) ? fmt::format("{:g}-{:g}", b.from_mm, b.to_mm) : fmt::format("&gt; {:g}", b.from_mm);
    s += fmt::format("<rect class=\"woven\" x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"#2f6fb5\"><title>3D-woven: "
                     "{:.1f} % of the form at {} mm</title></rect>\n",
                     x + slot * 0.15, Y(100 * b.woven_share), slot * 0.33, Y(0) - Y(100 * b.woven_share), 100 * b.woven_share, label);
    s += fmt::format("<rect class=\"flat\" x=\"{:.1f}\" y=\"{:.1f}\" width=\"{:.1f}\" height=\"{:.1f}\" fill=\"#bbbbbb\"><title>woven flat: "
                     "{:.1f} % of the form at {} mm</title></rect>\n",
                     x + slot * 0.52, Y(100 * b.flat_share), slot * 0.33, Y(0) - Y(100 * b.flat_share), 100 * b.flat_share, label);
    s += fmt::format("<text x=\"{:.1f}\" y=\"{}\" text-anchor=\"middle\" font-size=\"11\">{}</text>\n", x + slot / 2, H - bottom + 16, label);
  }
  s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\" font-size=\"12\">distance from the form to the fabric (mm)</text>\n",
                   (W + left) / 2, H - 12);
  s += fmt::format("<text x=\"14\" y=\"{0}\" font-size=\"12\" transform=\"rotate(-90 14 {0})\" text-anchor=\"middle\">share of "
                   "the form's area (%)</text>\n",
                   (H - bottom + top) / 2);
  s += "</svg>\n";
  return s;
}

std::string prediction_section(const PredictionView& p) {
  const auto& sc = p.scale;
  std::string s = "<section id=\"prediction\" class=\"screen-only\">\n<h2>Shape prediction</h2>\n";
  s += "<p class=\"note\">The fabric this W-code weaves, laid on the piece's own form (<code>weave predict</code>, "
       "docs/predict.md), and beside it the same piece woven flat (every warp released every row), laid on the same form: "
       "the paper's 3D against 2D weaving. Coloured by strain: how much each thread must stretch or shrink to lie there.</p>\n";
  if (!p.verdict.empty()) s += "<p id=\"prediction-verdict\">" + html_escape(p.verdict) + ".</p>\n";
  auto caption = [](const LaidFabric& f, const char* what) {
    return f.step > 1 ? fmt::format("{} (a large piece: the cells of one row in {} drawn)", what, f.step) : std::string(what);
  };
  s += "<div id=\"prediction-views\">\n<figure><canvas id=\"predicted-view\" width=\"470\" height=\"360\"></canvas><figcaption>" +
       caption(p.woven, "3D-woven: this W-code's fabric on the form") +
       "</figcaption></figure>\n<figure><canvas id=\"flat-view\" width=\"470\" height=\"360\"></canvas><figcaption>" +
       caption(p.flat, "woven flat, on the same form") + "</figcaption></figure>\n</div>\n";
  s += fmt::format("<p id=\"strain-legend\">strain <span class=\"bar\" style=\"background:linear-gradient(90deg,{},{},{})\"></span> 0 % "
                   "&ndash; {:g} % &ndash; {:g} % and more</p>\n",
                   sc.low, sc.mid, sc.high, sc.top_pct / 2, sc.top_pct);
  s += "<h3>Coverage</h3>\n<p class=\"note\"><span style=\"color:#2f6fb5\">&#9632;</span> 3D-woven "
       "<span style=\"color:#bbbbbb\">&#9632;</span> woven flat: the share of the form's area by its distance to the "
       "fabric.</p>\n";
  s += coverage_plot(p);
  s += "<table id=\"prediction-table\">\n<tr><th></th><th>3D-woven</th><th>woven flat</th></tr>\n";
  for (const auto& f : p.figures)
    s += fmt::format("<tr><th>{}</th><td>{}</td><td>{}</td></tr>\n", html_escape(f[0]), html_escape(f[1]), html_escape(f[2]));
  s += "</table>\n</section>\n";
  return s;
}

// The plot of every warp's surface length and woven length against its index, as inline SVG.
std::string length_plot(const std::vector<WarpLength>& ls) {
  const double W = 900, H = 320, left = 60, right = 20, top = 20, bottom = 45;
  double hi = 1;
  for (const auto& l : ls) hi = std::max({hi, l.woven_mm, l.surface_mm.value_or(0)});
  const double step = std::pow(10, std::floor(std::log10(hi / 4)));
  const double tick = hi / step > 20 ? step * 5 : hi / step > 8 ? step * 2 : step;
  hi = std::ceil(hi / tick) * tick;
  const int n = std::max<int>(1, static_cast<int>(ls.size()));
  auto X = [&](int warp) { return left + (n == 1 ? 0.5 : (warp - 1) / double(n - 1)) * (W - left - right); };
  auto Y = [&](double mm) { return top + (1 - mm / hi) * (H - top - bottom); };
  std::string s = fmt::format(
      "<svg id=\"lengths-plot\" xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"0 0 {0} {1}\" width=\"{0}\" height=\"{1}\" "
      "role=\"img\" aria-label=\"warp lengths\">\n",
      W, H);
  s += fmt::format("<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"#fff\" stroke=\"#999\"/>\n", left, top,
                   W - left - right, H - top - bottom);
  for (double v = 0; v <= hi + 1e-9; v += tick)
    s += fmt::format(
        "<line x1=\"{0}\" x2=\"{1}\" y1=\"{2:.1f}\" y2=\"{2:.1f}\" stroke=\"#e3e3e3\"/><text x=\"{3}\" y=\"{4:.1f}\" "
        "text-anchor=\"end\" font-size=\"11\">{5:g}</text>\n",
        left, W - right, Y(v), left - 6, Y(v) + 4, v);
  const int every = std::max(1, n / 10);
  for (int j = 1; j <= n; j += every)
    s += fmt::format("<text x=\"{:.1f}\" y=\"{}\" text-anchor=\"middle\" font-size=\"11\">{}</text>\n", X(j),
                     H - bottom + 16, j);
  s += fmt::format("<text x=\"{}\" y=\"{}\" text-anchor=\"middle\" font-size=\"12\">warp</text>\n", (W + left) / 2, H - 6);
  s += fmt::format("<text x=\"14\" y=\"{}\" font-size=\"12\" transform=\"rotate(-90 14 {})\" text-anchor=\"middle\">length "
                   "(mm)</text>\n",
                   (H - bottom + top) / 2, (H - bottom + top) / 2);
  auto polyline = [&](auto value, const char* colour, const char* id) {
    std::string pts;
    for (const auto& l : ls)
      if (auto v = value(l)) pts += fmt::format("{:.1f},{:.1f} ", X(l.warp), Y(*v));
    if (pts.empty()) return std::string();
    return fmt::format("<polyline id=\"{}\" fill=\"none\" stroke=\"{}\" stroke-width=\"2\" points=\"{}\"/>\n", id, colour, pts);
  };
  s += polyline([](const WarpLength& l) { return l.surface_mm; }, "#2f6fb5", "surface-length");
  s += polyline([](const WarpLength& l) { return std::optional<double>(l.woven_mm); }, "#e0662a", "woven-length");
  s += "</svg>\n";
  return s;
}

std::string picture(const std::string& png, const std::string& caption, const std::string& id) {
  if (png.empty())
    return fmt::format("<figure id=\"{}\"><p class=\"missing\">{}: not known for this job</p></figure>\n", id,
                       html_escape(caption));
  return fmt::format("<figure id=\"{}\"><img alt=\"{}\" src=\"data:image/png;base64,{}\"><figcaption>{}</figcaption></figure>\n",
                     id, html_escape(caption), base64(png), html_escape(caption));
}

std::string summary(const PageInput& in) {
  const Draft& d = in.draft;
  int short_rows = 0, inlays = static_cast<int>(d.inlays_before_first.size());
  for (const Pick& p : d.picks) {
    short_rows += p.short_row();
    inlays += static_cast<int>(p.inlays_after.size());
  }
  std::string s = "<table id=\"summary-table\">\n";
  auto row = [&s](const std::string& k, const std::string& v) {
    s += fmt::format("<tr><th>{}</th><td>{}</td></tr>\n", html_escape(k), v);
  };
  row("warp threads", fmt::format("{}", d.warps));
  row("picks (weft rows)", fmt::format("{}", d.pick_count()));
  row("short rows (some warp held)", fmt::format("{}", short_rows));
  row("in-lays", fmt::format("{}", inlays));
  if (d.stitch_width_mm && d.stitch_height_mm)
    row("stitch", fmt::format("{:g} mm by {:g} mm", *d.stitch_width_mm, *d.stitch_height_mm));
  row("weaving time", in.minutes ? fmt::format("{:.1f} min ({})", *in.minutes, html_escape(in.minutes_source))
                                 : std::string("unknown (no machine timings in the W-code)"));
  s += "</table>\n";

  // Thread consumption per material: warps pay out one stitch height per C bit, wefts their @row length.
  struct Use {
    int threads = 0;
    double warp_mm = 0, weft_mm = 0;
    int inlays = 0;
    int picks = 0;
    bool weft_unknown = false;
  };
  std::map<std::string, Use> by;
  const double sh = stitch_height(d);
  for (int j = 1; j <= d.warps; ++j) {
    Use& u = by[d.warp_materials[static_cast<std::size_t>(j - 1)]];
    ++u.threads;
    u.warp_mm += d.releases(j) * sh;
  }
  for (const Pick& p : d.picks) {
    Use& u = by[p.weft];
    ++u.picks;
    if (p.length_mm)
      u.weft_mm += *p.length_mm;
    else
      u.weft_unknown = true;
    for (const auto& m : p.inlays_after) ++by[m].inlays;
  }
  for (const auto& m : d.inlays_before_first) ++by[m].inlays;
  s += "<table id=\"consumption-table\">\n<tr><th>material</th><th>warps</th><th>warp paid out (m)</th><th>weft (m)</th><th>in-lays</th></tr>\n";
  for (const auto& [name, u] : by) {
    const Material m = material_of(in.materials, name);
    s += fmt::format(
        "<tr><td><span class=\"swatch\" style=\"background:{}\"></span>{}{}</td><td>{}</td><td>{:.2f}</td><td>{}</td><td>{}</td></tr>\n",
        name.empty() ? "#c8c8c8" : hex(m.colour), name.empty() ? "(no material named)" : html_escape(name),
        m.stiff ? " <em>(stiff)</em>" : "", u.threads, u.warp_mm / 1000.0,
        u.picks == 0 ? std::string("-") : u.weft_unknown ? std::string("unknown") : fmt::format("{:.2f}", u.weft_mm / 1000.0),
        u.inlays);
  }
  s += "</table>\n";
  if (!d.stitch_height_mm) s += "<p class=\"missing\">The W-code has no @stitch height: warp lengths assume 1 mm per release.</p>\n";
  return s;
}

constexpr const char* kStyle = R"(
body { font-family: sans-serif; margin: 16px; color: #222; background: #fafafa; max-width: 1000px; }
h1 { margin: 0 0 4px 0; } h2 { margin-top: 28px; border-bottom: 1px solid #ccc; }
#viewport { display: block; width: 960px; height: 540px; background: #20242b; }
#legend span.swatch, td span.swatch { display: inline-block; width: 14px; height: 14px; margin: 0 4px 0 12px; vertical-align: middle; border: 1px solid #555; }
td span.swatch { margin-left: 0; }
#status { font-size: 12px; color: #555; }
#status[data-status="error"] { color: #b00; font-weight: bold; }
table { border-collapse: collapse; margin: 8px 0; } th, td { border: 1px solid #ccc; padding: 3px 8px; text-align: left; }
#maps { display: flex; gap: 16px; align-items: flex-start; }
figure { flex: 1 1 0; margin: 8px 0; min-width: 0; }
figure img { image-rendering: pixelated; max-width: 100%; max-height: 600px; border: 1px solid #999; }
.missing { color: #777; font-style: italic; }
.note { font-size: 13px; color: #555; }
#view { position: relative; width: 960px; }
#hover { position: absolute; margin: 0; padding: 2px 6px; background: #fffbe0; border: 1px solid #886; font-size: 12px; pointer-events: none; white-space: nowrap; }
#legend span.mark { margin: 0 4px 0 12px; font-weight: bold; text-shadow: 0 0 1px #000; }
#pick-list { display: none; }
#prediction-views { display: flex; gap: 16px; }
#prediction-views canvas { display: block; width: 470px; height: 360px; background: #20242b; }
#strain-legend span.bar { display: inline-block; width: 160px; height: 12px; vertical-align: middle; border: 1px solid #555; margin: 0 6px; }
@media print {
  body { margin: 0; max-width: none; background: #fff; }
  #view, #legend, #status, .screen-only { display: none; }
  #pick-list { display: block; }
  #pick-table { font-size: 9pt; width: 100%; }
  #pick-table tr { break-inside: avoid; }
  #pick-table thead { display: table-header-group; }
  #pick-table td.tick { font-size: 12pt; text-align: center; }
}
)";

}  // namespace

Mesh3d woven_layout(const Draft& d, const wcode::KnitMap* knit, int max_cells) {
  const double sw = d.stitch_width_mm.value_or(d.pitch_mm.value_or(wcode::kPrototypePitchMm));
  const double sh = stitch_height(d);
  Mesh3d m;
  const int W = d.warps, R = d.pick_count();
  // Every `step`-th warp and pick (and the last ones), so that at most about max_cells cells are drawn.
  int step = 1;
  while (static_cast<long long>((W + step - 1) / step) * ((R + step - 1) / step) > std::max(1, max_cells)) ++step;
  m.step = step;
  auto samples = [step](int n, int first) {
    std::vector<int> v;
    for (int i = first; i < n; i += step) v.push_back(i);
    v.push_back(n);
    return v;
  };
  const std::vector<int> warps = samples(W, 1), picks = samples(R, 0);  // picks: 0 = before the first
  const int nw = static_cast<int>(warps.size());
  std::vector<int> released(static_cast<std::size_t>(W), 0);
  int done = 0;
  for (int p : picks) {
    for (; done < p; ++done)
      for (int j = 0; j < W; ++j) released[static_cast<std::size_t>(j)] += d.pick(done + 1).release[static_cast<std::size_t>(j)];
    for (int j : warps) {
      m.vertex_warp.push_back(j);
      m.positions.push_back((j - 1) * sw);
      m.positions.push_back(released[static_cast<std::size_t>(j - 1)] * sh);
      m.positions.push_back(0.0);
    }
  }
  auto id = [nw](int pi, int wi) { return pi * nw + wi; };
  auto y = [&m](int v) { return m.positions[static_cast<std::size_t>(3 * v + 1)]; };
  for (int pi = 1; pi < static_cast<int>(picks.size()); ++pi) {
    const int p = picks[static_cast<std::size_t>(pi)];
    for (int wi = 0; wi + 1 < nw; ++wi) {
      const int a0 = id(pi - 1, wi), b0 = id(pi - 1, wi + 1), a1 = id(pi, wi), b1 = id(pi, wi + 1);
      const bool a = y(a1) > y(a0), b = y(b1) > y(b0);
      if (!a && !b) continue;  // both warps held: no cloth between them
      if (knit) {
        // Only the chart's stitches: pick p weaves knitting row p - 1 (pick 1 repeats row 1).
        const int row = std::clamp(p - 1, 1, knit->rows());
        const int col = std::min(warps[static_cast<std::size_t>(wi)], knit->cols());
        const wcode::Cell c = knit->at(row, col);
        if (c != wcode::Cell::ltr && c != wcode::Cell::rtl) continue;
      }
      if (a && b)
        m.faces.push_back({{a0, b0, b1, a1}, p});
      else if (a)
        m.faces.push_back({{a0, b0, a1}, p});
      else
        m.faces.push_back({{a0, b0, b1}, p});
    }
  }
  for (int wi = 0; wi < nw; ++wi) {
    Mesh3d::WarpLine l{warps[static_cast<std::size_t>(wi)], {}};
    for (int pi = 0; pi < static_cast<int>(picks.size()); ++pi) l.vertices.push_back(id(pi, wi));
    m.warp_lines.push_back(std::move(l));
  }
  m.on_surface = false;
  return m;
}

Mesh3d thin_for_page(Mesh3d m, int max_faces) {
  const auto faces = static_cast<long long>(m.faces.size());
  if (faces <= std::max(1, max_faces)) return m;
  // The kept share is about 1 / step of the picks' faces, and 1 / step of the warp lines.
  const int step = static_cast<int>((faces + max_faces - 1) / max_faces);
  Mesh3d out;
  out.on_surface = m.on_surface;
  out.step = step;
  std::vector<int> number(static_cast<std::size_t>(m.vertex_count()), -1);
  const auto keep = [&](int v) {
    int& n = number[static_cast<std::size_t>(v)];
    if (n < 0) {
      n = out.vertex_count();
      out.positions.insert(out.positions.end(), m.positions.begin() + 3 * v, m.positions.begin() + 3 * v + 3);
      if (!m.vertex_warp.empty()) out.vertex_warp.push_back(m.vertex_warp[static_cast<std::size_t>(v)]);
    }
    return n;
  };
  for (Mesh3d::Face& f : m.faces) {
    if (f.pick % step != 0) continue;
    for (int& v : f.vertices) v = keep(v);
    out.faces.push_back(std::move(f));
  }
  for (const Mesh3d::WarpLine& l : m.warp_lines) {
    if (l.warp % step != 0 || l.vertices.empty()) continue;
    Mesh3d::WarpLine t{l.warp, {}};
    for (std::size_t i = 0; i < l.vertices.size(); i += static_cast<std::size_t>(step)) t.vertices.push_back(keep(l.vertices[i]));
    if ((l.vertices.size() - 1) % static_cast<std::size_t>(step) != 0) t.vertices.push_back(keep(l.vertices.back()));
    out.warp_lines.push_back(std::move(t));
  }
  return out;
}

namespace {

// The page up to its scene's data: everything but the 3D view's numbers and the scripts.
std::string page_text(const PageInput& in) {
  const Draft& d = in.draft;
  std::string legend_materials;
  {
    std::vector<std::string> seen;
    for (const auto& m : d.warp_materials) {
      if (std::find(seen.begin(), seen.end(), m) != seen.end()) continue;
      seen.push_back(m);
      const Material mat = material_of(in.materials, m);
      legend_materials += fmt::format("<span class=\"swatch\" style=\"background:{}\"></span>{} warp{}",
                                      m.empty() ? "#c8c8c8" : hex(mat.colour), m.empty() ? "unnamed" : html_escape(m),
                                      mat.stiff ? " (stiff: fibre or wire, drawn thick)" : "");
    }
  }
  const std::string title = html_escape(d.piece);
  std::string h;
  h += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  h += "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none'; script-src 'unsafe-inline'; "
       "style-src 'unsafe-inline'; img-src data:\">\n";
  h += fmt::format("<title>{} - weave</title>\n<style>{}</style>\n", title, kStyle);
  // First of all, so that nothing the page meets before its script runs (a refused resource,
  // an early error) goes unnoticed: page.js reports what this collected.
  h += "<script>window.weaveErrors = [];\n"
       "addEventListener('error', function (e) { weaveErrors.push(e.message || 'could not load ' + (e.target.src || e.target.href)); }, true);\n"
       "document.addEventListener('securitypolicyviolation', function (e) { weaveErrors.push('refused ' + e.blockedURI); });\n"
       "</script>\n</head>\n<body>\n";
  h += fmt::format("<h1>{}</h1>\n<p class=\"note\">{}{}</p>\n", title,
                   d.source.empty() ? std::string() : "from " + html_escape(d.source) + ". ", html_escape(in.provenance));
  h += "<h2>The piece in 3D</h2>\n";
  h += fmt::format("<p class=\"note\">{}</p>\n",
                   in.mesh.on_surface
                       ? "The stitch mesh on the surface, one face per stitch. Drag to turn, scroll to zoom, right-drag to pan." +
                             (in.mesh.step > 1 ? fmt::format(" A large piece: the stitches of one pick in {} and one warp "
                                                             "in {} drawn.",
                                                             in.mesh.step, in.mesh.step)
                                               : std::string())
                       : "No surface is known for this W-code: the cloth as the machine weaves it, laid flat (each warp "
                         "advanced by its releases, so short rows show as wedges). Drag to turn, scroll to zoom." +
                             (in.mesh.step > 1 ? fmt::format(" A large job: one warp and one pick in {} drawn.", in.mesh.step)
                                               : std::string()));
  h += "<div id=\"view\"><canvas id=\"viewport\" width=\"960\" height=\"540\"></canvas><p id=\"hover\" hidden></p></div>\n";
  int first_row = d.pick_count();
  for (const auto& f : in.mesh.faces) first_row = std::min(first_row, f.pick);
  auto swatch = [](const std::string& background) {
    return fmt::format("<span class=\"swatch\" style=\"background:{}\"></span>", background);
  };
  h += "<p id=\"legend\">" + swatch(kColours.full) + "full row" +
       swatch(fmt::format("linear-gradient(90deg,{},{})", kColours.full, kColours.short_row)) +
       "shorter rows: warmer (the share of live warps held)" + swatch(kColours.inlay) + "row before an in-lay" +
       swatch(kColours.first_row) + fmt::format("row {} (the first woven)", first_row) +
       fmt::format("<span class=\"mark\" style=\"color:{}\">&#8593;</span>the weaving direction (the rows follow each other "
                   "along the warps)",
                   kColours.direction) +
       (in.darts.empty() ? std::string()
                         : fmt::format("<span class=\"mark\" style=\"color:{}\">&#9473;</span>dart: cut<span "
                                       "class=\"mark\" style=\"color:#888\">&#9547;</span>the warps across it (sewn where its "
                                       "lips meet, floated where the form puts them apart)",
                                       kColours.dart_cut)) +
       "<br>" + legend_materials + "</p>\n";
  h += "<p id=\"status\" data-status=\"loading\">loading the 3D view...</p>\n";
  h += "<p class=\"note screen-only\">Point at a stitch for its row and warp. Print the page for the pick list.</p>\n";
  h += "<h2>Summary</h2>\n" + summary(in);
  h += "<h2>In-lays</h2>\n" + inlay_table(in);
  h += pick_list(in);
  h += "<div class=\"screen-only\">\n";
  if (!in.source_planes.empty()) {
    h += fmt::format(
        "<h2>Source candidates</h2>\n<p class=\"note\"><code>source = auto</code> screened {} planes: each dot a plane's "
        "normal, seen from +z on an equal-area disk (a plane's two normals cut the same warps, so each is drawn with z "
        "&ge; 0); green the best screening score, red the worst, grey does not fit the machine or the recipe; ringed, "
        "the source chosen after the best were finished exactly: <code>{}</code>.</p>\n",
        in.source_planes.size(), html_escape(in.chosen_source));
    h += source_plot(in);
  }
  if (in.prediction)
    h += prediction_section(*in.prediction);
  else if (!in.no_prediction.empty())
    h += "<section id=\"prediction\" class=\"screen-only\">\n<h2>Shape prediction</h2>\n<p class=\"note\" id=\"prediction-none\">" +
         html_escape(in.no_prediction) + "</p>\n</section>\n";
  h += "<h2>Knitting map and weaving map</h2>\n<div id=\"maps\">\n";
  h += picture(in.knit_map_png, "knitting map (white/gray/yellow/cyan), row 1 at the bottom", "knit-map");
  h += picture(in.weaving_map_png, "weaving map (green/magenta/blue), pick 1 at the bottom", "weaving-map");
  h += "</div>\n";
  h += "<h2>Warp lengths</h2>\n<p class=\"note\"><span style=\"color:#2f6fb5\">&#9632;</span> length on the surface "
       "<span style=\"color:#e0662a\">&#9632;</span> woven length</p>\n";
  const auto lengths = lengths_of(in);
  bool any_surface = false;
  for (const auto& l : lengths) any_surface = any_surface || l.surface_mm.has_value();
  if (!any_surface)
    h += "<p class=\"missing\">The surface lengths are not known for this W-code: only the woven (released) lengths are plotted.</p>\n";
  h += length_plot(lengths);
  h += "</div>\n";
  return h;
}

}  // namespace

std::string write_page(const PageInput& in) {
  const Draft& d = in.draft;
  WEAVE_ASSERT(d.warps >= 1 && !d.picks.empty(), "a page needs a draft with warps and picks");
  for (const auto& f : in.mesh.faces) {
    WEAVE_ASSERT(f.pick >= 1 && f.pick <= d.pick_count() && f.vertices.size() >= 3, "a mesh face has a pick and 3+ vertices");
    for (int v : f.vertices) WEAVE_ASSERT(v >= 0 && v < in.mesh.vertex_count(), "a mesh face's vertex exists");
  }
  for (const auto& l : in.mesh.warp_lines)
    for (int v : l.vertices) WEAVE_ASSERT(v >= 0 && v < in.mesh.vertex_count(), "a warp line's vertex exists");
  WEAVE_ASSERT(in.mesh.vertex_warp.empty() || static_cast<int>(in.mesh.vertex_warp.size()) == in.mesh.vertex_count(),
               "a mesh's vertex warps are one per vertex");

  // The scene's numbers (most of the page's work, in three parts) and the rest of the page are
  // independent: on both cores, joined in the page's order.
  std::string h;
  std::array<std::string, 3> scene;
  tbb::parallel_invoke([&] { h = page_text(in); }, [&] { scene_positions(in, scene[0]); },
                       [&] { scene_tris(in, scene[1]); }, [&] { scene_rest(in, scene[2]); });
  const std::string_view scripts[] = {checked_script(three_js(), "three.min.js"),
                                      checked_script(orbit_controls_js(), "OrbitControls.js"),
                                      checked_script(page_js(), "page.js")};
  h.reserve(h.size() + scene[0].size() + scene[1].size() + scene[2].size() + scripts[0].size() + scripts[1].size() +
            scripts[2].size() + 256);
  h += "<script type=\"application/json\" id=\"weave-data\">";
  for (const std::string& part : scene) h += part;
  h += "</script>\n";
  h += "<script>\n";
  h += scripts[0];
  h += "\n</script>\n<script>\n";
  h += scripts[1];
  h += "\n</script>\n<script>\n";
  h += scripts[2];
  h += "\n</script>\n</body>\n</html>\n";
  return h;
}

}  // namespace weave::exports
