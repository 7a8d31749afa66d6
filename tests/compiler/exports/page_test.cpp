// The piece's page as the author and the operator use it, in headless Chromium: colours, framing, camera, hover, darts, print.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <set>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "chromium.hpp"
#include "eventually.hpp"
#include "live_chromium.hpp"
#include "data_path.hpp"
#include "expect.hpp"
#include "run_weave.hpp"
#include "test_files.hpp"
#include "weave/wcode/wcode_reader.hpp"

namespace fs = std::filesystem;
using weave::test::open_with_script;
using weave::test::run_weave;
using weave::test::Scratch;
using weave::test::shell_quote;
using weave::test::slurp;

namespace {

// Compiles examples/NAME.weave into s/out and returns the page of `piece`.
fs::path compiled_page(const Scratch& s, const std::string& recipe, const std::string& piece) {
  const auto r = run_weave(s, "compile -q --no-predict " + shell_quote(weave::test::source_path("examples/" + recipe)) + " -o out");
  INFO(r.err);
  REQUIRE(r.code == 0);
  return s / ("out/" + piece + ".html");
}

nlohmann::json out_json(const weave::test::PageRun& r) {
  INFO("status " << r.status << ": " << r.status_text << "; test output: " << r.test_out);
  REQUIRE(r.status == "ok");
  return nlohmann::json::parse(r.test_out);
}

// "1-3, 7, 9, 11, ..., 21" or "none" -> the warps it names.
std::vector<int> parse_warps(const std::string& text) {
  std::vector<int> out;
  if (text == "none") return out;
  std::vector<std::string> parts;
  for (std::size_t a = 0; a <= text.size();) {
    const auto b = std::min(text.find(", ", a), text.size());
    parts.push_back(text.substr(a, b - a));
    a = b + 2;
  }
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (parts[i] == "...") {
      REQUIRE(out.size() >= 2);
      REQUIRE(i + 1 < parts.size());
      const int step = out[out.size() - 1] - out[out.size() - 2], last = std::stoi(parts[i + 1]);
      for (int w = out.back() + step; w < last; w += step) out.push_back(w);
    } else if (const auto dash = parts[i].find('-'); dash != std::string::npos) {
      for (int w = std::stoi(parts[i].substr(0, dash)); w <= std::stoi(parts[i].substr(dash + 1)); ++w) out.push_back(w);
    } else {
      out.push_back(std::stoi(parts[i]));
    }
  }
  return out;
}

}  // namespace

TEST_CASE("page: the colours drawn are the legend's (a steel warp #5d6d7e is drawn #5d6d7e)", "[exports][page][chromium]") {
  Scratch s;
  const fs::path html = compiled_page(s, "chart.weave", "chart");  // edge_steel warps, color = "#5d6d7e"
  const auto r = open_with_script(html, R"(
    var v = window.weaveView, pixels = [], legend = null;
    v.scene.traverse(function (o) {
      if (o.name !== 'stiff-warp') return;
      [0.3, 0.4, 0.5, 0.6, 0.7].forEach(function (u) {
        var p = o.geometry.parameters.path.getPointAt(u), c = v.project([p.x, p.y, p.z]);
        pixels.push(v.pixel(c[0], c[1]));
      });
    });
    document.querySelectorAll('#legend span.swatch').forEach(function (sw) {
      if (sw.nextSibling && /^edge_steel warp/.test(sw.nextSibling.textContent)) legend = getComputedStyle(sw).backgroundColor;
    });
    document.getElementById('test-out').textContent = JSON.stringify({ pixels: pixels, legend: legend });)",
                                  s);
  const auto j = out_json(r);
  CHECK(j.at("legend") == "rgb(93, 109, 126)");
  const auto& pixels = j.at("pixels");
  REQUIRE(pixels.size() == 15);  // three steel warps, five points each
  int close = 0;
  for (const auto& p : pixels) {
    INFO("drawn " << p.dump());
    close += std::abs(p[0].get<int>() - 0x5d) <= 10 && std::abs(p[1].get<int>() - 0x6d) <= 10 &&
             std::abs(p[2].get<int>() - 0x7e) <= 10;
  }
  CHECK(close >= 13);
}

TEST_CASE("page: the model is framed to fill the view", "[exports][page][chromium]") {
  Scratch s;
  const auto r = weave::test::open_in_chromium(compiled_page(s, "hemisphere.weave", "dome"), s);
  REQUIRE(r.status == "ok");
  REQUIRE(r.vw > 0);
  int x0 = r.vx + r.vw, x1 = -1, y0 = r.vy + r.vh, y1 = -1;
  const auto& d = r.screenshot;
  for (int y = r.vy; y < std::min(d.height, r.vy + r.vh); ++y)
    for (int x = r.vx; x < std::min(d.width, r.vx + r.vw); ++x)
      if (std::abs(d.at(x, y, 0) - 0x20) > 24 || std::abs(d.at(x, y, 1) - 0x24) > 24 || std::abs(d.at(x, y, 2) - 0x2b) > 24) {
        x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
      }
  INFO("drawn box x " << x0 << ".." << x1 << ", y " << y0 << ".." << y1 << " in the viewport " << r.vx << "," << r.vy << " "
                      << r.vw << "x" << r.vh);
  REQUIRE(x1 > x0);
  const double fill = std::max(double(x1 - x0 + 1) / r.vw, double(y1 - y0 + 1) / r.vh);
  CHECK(fill >= 0.88);  // the farthest point is 4 % inside the border (measured 0.97)
  // Nothing cut off at the border.
  CHECK(x0 > r.vx);
  CHECK(y0 > r.vy);
  CHECK(x1 < r.vx + r.vw - 1);
  CHECK(y1 < r.vy + r.vh - 1);
}

TEST_CASE("page: the camera is kept across a reload of the piece's page", "[exports][page][chromium]") {
  Scratch s;
  // The page stays open (DevTools pipe): the camera is moved as a drag moves it (the controls'
  // change), the page reloads itself, and the new document is asked where its camera is.
  const fs::path html = compiled_page(s, "hemisphere.weave", "dome");
  weave::test::LiveChromium page("file://" + fs::absolute(html).string(), s / "chromium");
  INFO(weave::test::slurp(s / "chromium" / "chromium.err"));
  REQUIRE(page.attached());
  const auto holds = [&](const std::string& expression) {
    return weave::test::eventually([&] { return page.evaluate(expression) == true; });
  };
  const std::string ready = "document.readyState === 'complete' && !!window.weaveView && "
                            "!!document.getElementById('status').dataset.camera";
  REQUIRE(holds(ready));
  CHECK(page.evaluate("document.getElementById('status').dataset.camera") == "framed");
  REQUIRE(page.evaluate("window.weaveTestMark = 1; var v = window.weaveView; v.camera.position.set(12, 34, 250); "
                        "v.controls.update(); 1") == 1);
  page.evaluate("setTimeout(function () { location.reload(); }, 0); 1");
  // Only the new document lacks the mark.
  REQUIRE(holds("window.weaveTestMark === undefined && " + ready));
  CHECK(page.evaluate("document.getElementById('status').dataset.camera") == "restored");
  const auto p = page.evaluate("window.weaveView.camera.position.toArray()");
  REQUIRE(p.is_array());
  REQUIRE(p.size() == 3);
  CHECK(p[0].get<double>() == Approx(12).margin(1e-6));
  CHECK(p[1].get<double>() == Approx(34).margin(1e-6));
  CHECK(p[2].get<double>() == Approx(250).margin(1e-6));
}

TEST_CASE("page: the hover text names a known stitch's row and warp, 1-based as in the W-code", "[exports][page][chromium]") {
  Scratch s;
  fs::copy_file(weave::test::data_path("acceptance/knit/sample3.wcode"), s / "job.wcode");
  REQUIRE(run_weave(s, "export job.wcode --html job.html -q").code == 0);
  // The flat layout from the W-code itself: warp j at x = (j - 1) s_w, the weft of row p crossing
  // it at y = its releases in rows 1..p times s_h. A point a quarter of the way from warp j to
  // warp j + 1, half way up row p, lies in that stitch, nearest to warp j.
  const auto program = weave::wcode::load_wcode((s / "job.wcode").string());
  const auto rows = weave::test::rows_from(program);
  double sw = 2.0, sh = 1.0;
  for (const auto& st : program.statements)
    if (const auto* d = std::get_if<weave::wcode::Directive>(&st); d && d->name == "stitch")
      for (const auto& [k, v] : d->args) {
        if (k == "width_mm") sw = std::stod(v);
        if (k == "height_mm") sh = std::stod(v);
      }
  const int p = rows.picks() / 2;
  int j = 0;
  for (int w = rows.warps() / 2; w >= 1 && !j; --w)
    if (rows.release[p - 1][w - 1] && rows.release[p - 1][w]) j = w;
  REQUIRE(j > 0);
  auto released = [&](int warp, int upto) {
    int n = 0;
    for (int q = 1; q <= upto; ++q) n += rows.release[q - 1][warp - 1];
    return n;
  };
  const double mid_j = (released(j, p - 1) + released(j, p)) / 2.0 * sh;
  const double mid_k = (released(j + 1, p - 1) + released(j + 1, p)) / 2.0 * sh;
  const double x = (j - 1 + 0.25) * sw, y = 0.75 * mid_j + 0.25 * mid_k;
  const auto r = open_with_script(s / "job.html", fmt::format(R"(
    var v = window.weaveView, c = v.project([{}, {}, 0]), h = document.getElementById('hover');
    v.canvas.dispatchEvent(new MouseEvent('mousemove', {{ clientX: c[0], clientY: c[1], bubbles: true }}));
    document.getElementById('test-out').textContent = JSON.stringify({{ text: h.textContent, shown: !h.hidden }});)",
                                                              x, y),
                                  s);
  const auto out = out_json(r);
  CHECK(out.at("shown") == true);
  CHECK(out.at("text") == fmt::format("row {}, warp {}", p, j));
}

TEST_CASE("page: a piece with darts shows each dart's cut and its sewing on the 3D view", "[exports][page][chromium]") {
  Scratch s;
  const fs::path html = compiled_page(s, "triple_peak.weave", "triple_peak");  // darts = auto: two darts
  const auto report = nlohmann::json::parse(slurp(s / "out/triple_peak.report.json"));
  const int darts = report.at("darts").at("count").get<int>();
  REQUIRE(darts >= 1);
  const auto r = open_with_script(html, R"(
    var cuts = 0, sewn = 0;
    window.weaveView.scene.traverse(function (o) {
      if (o.name === 'dart-cut' && o.geometry.attributes.position.count >= 2) ++cuts;
      if (o.name === 'dart-sew' && o.geometry.attributes.position.count >= 2) ++sewn;
    });
    document.getElementById('test-out').textContent = JSON.stringify({ cuts: cuts, sewn: sewn });)",
                                  s);
  const auto j = out_json(r);
  CHECK(j.at("cuts") == darts);
  CHECK(j.at("sewn") == darts);
  CHECK(weave::test::status_attribute(r, "data-darts") == std::to_string(darts));
  // The cut's red is on the screen.
  int red = 0;
  const auto& d = r.screenshot;
  for (int y = r.vy; y < std::min(d.height, r.vy + r.vh); ++y)
    for (int x = r.vx; x < std::min(d.width, r.vx + r.vw); ++x)
      red += std::abs(d.at(x, y, 0) - 0xff) <= 40 && std::abs(d.at(x, y, 1) - 0x2d) <= 40 && std::abs(d.at(x, y, 2) - 0x2d) <= 40;
  CHECK(red >= 10);
  CHECK_THAT(slurp(html), Catch::Contains("dart: cut"));
}

TEST_CASE("page: printed, the page is the operator's pick list, equal to the W-code's rows", "[exports][page][chromium]") {
  Scratch s;
  const fs::path html = compiled_page(s, "hemisphere.weave", "dome");  // in-lays after two rows
  // Print media emulated through the DOM: the page's @media print rules made to apply to the screen.
  const auto r = open_with_script(html, R"(
    function shown(id) { return document.getElementById(id).getClientRects().length > 0; }
    var before = { list: shown('pick-list'), view: shown('view') };
    Array.prototype.forEach.call(document.styleSheets, function (sheet) {
      Array.prototype.forEach.call(sheet.cssRules, function (rule) {
        if (rule.media && rule.media.mediaText === 'print') rule.media.mediaText = 'all';
      });
    });
    var rows = Array.prototype.map.call(document.querySelectorAll('#pick-table tbody tr'), function (tr) {
      return Array.prototype.map.call(tr.cells, function (td) { return td.textContent; });
    });
    var inlays = Array.prototype.map.call(document.querySelectorAll('#inlay-table tr'), function (tr) {
      return Array.prototype.map.call(tr.cells, function (td) { return td.textContent; });
    });
    document.getElementById('test-out').textContent = JSON.stringify({ before: before,
      after: { list: shown('pick-list'), view: shown('view'), maps: shown('maps') }, rows: rows, inlays: inlays });)",
                                  s);
  const auto j = out_json(r);
  CHECK(j.at("before").at("list") == false);  // on the screen, the 3D view and no list
  CHECK(j.at("before").at("view") == true);
  CHECK(j.at("after").at("list") == true);  // printed, the list and no 3D view or maps
  CHECK(j.at("after").at("view") == false);
  CHECK(j.at("after").at("maps") == false);

  const auto program = weave::wcode::load_wcode((s / "out/dome.wcode").string());
  const auto& list = j.at("rows");
  std::vector<std::pair<std::string, std::string>> inlays;  // from the W-code: (after row, material)
  int p = 0;
  for (const auto& row : weave::wcode::rows_of(program)) {
    ++p;
    INFO("row " << p);
    REQUIRE(static_cast<int>(list.size()) >= p);
    const auto& cells = list[static_cast<std::size_t>(p - 1)];
    REQUIRE(cells.size() == 7);
    CHECK(cells[1] == std::to_string(p));
    CHECK(cells[2] == (row.shuttle->direction ? "right to left" : "left to right"));
    CHECK(parse_warps(cells[3]) == weave::test::ones(row.lift->bits, true));
    CHECK(parse_warps(cells[4]) == weave::test::ones(row.releases.front()->bits, true));
    std::string weft = "-", pauses;
    for (const auto* d : row.directives)
      for (const auto& [k, v] : d->args) {
        if (d->name == "row" && k == "length_mm") weft = fmt::format("{:.1f}", std::stod(v));
        if (d->name == "inlay" && k == "material") {
          pauses += (pauses.empty() ? "" : "; ") + ("lay in " + v);
          inlays.emplace_back(p == 1 ? "before row 1" : fmt::format("after row {}", p - 1), v);
        }
      }
    CHECK(cells[5] == weft);
    CHECK(cells[6] == pauses);
  }
  CHECK(static_cast<int>(list.size()) == p);
  // The in-lay table lists the same in-lays, with their materials.
  REQUIRE(inlays.size() == 2);
  const auto& table = j.at("inlays");
  REQUIRE(table.size() == inlays.size() + 1);  // and its header
  for (std::size_t k = 0; k < inlays.size(); ++k) {
    CHECK(table[k + 1][0] == inlays[k].first);
    CHECK(table[k + 1][1] == inlays[k].second);
  }
}

TEST_CASE("page: with the prediction, the fabric on the form by strain beside the piece woven flat, and the coverage histogram",
          "[exports][page][chromium][predict]") {
  Scratch s;
  const auto c = run_weave(s, "compile -q --predict " + shell_quote(weave::test::source_path("examples/hemisphere.weave")) + " -o out");
  INFO(c.err);
  REQUIRE(c.code == 0);
  // <piece>.strain.png beside the other outputs: a PNG at least as wide and tall as the grid.
  const std::string png = slurp(s / "out/dome.strain.png");
  const auto decoded = weave::test::decode_png(png, true);
  const auto report = nlohmann::json::parse(slurp(s / "out/dome.report.json"));
  CHECK(decoded.width >= report.at("warp_threads").get<int>());
  CHECK(decoded.height >= report.at("weft_rows").get<int>());

  const fs::path html = s / "out/dome.html";
  const std::string page = slurp(html);
  // The histogram: each series' shares add up to the whole form.
  for (const char* series : {"3D-woven", "woven flat"}) {
    INFO(series);
    const std::regex bar(std::string("<title>") + series + ": ([0-9.]+) % of the form at");
    double sum = 0;
    int bins = 0;
    for (auto it = std::sregex_iterator(page.begin(), page.end(), bar); it != std::sregex_iterator(); ++it, ++bins)
      sum += std::stod((*it)[1]);
    CHECK(bins == 6);
    CHECK(sum == Approx(100).margin(0.5));
  }
  std::string verdict = report.at("prediction").at("verdict").get<std::string>();
  for (std::size_t at; (at = verdict.find('\'')) != std::string::npos;) verdict.replace(at, 1, "&#39;");  // as the page escapes it
  CHECK_THAT(page, Catch::Contains("<p id=\"prediction-verdict\">" + verdict));

  const auto r = open_with_script(html, R"(
    var views = window.weavePrediction || [], drawn = [];
    views.forEach(function (v) {
      var rect = v.canvas.getBoundingClientRect(), n = 0;
      for (var i = 1; i < 10; ++i) {
        var p = v.pixel(rect.left + rect.width * i / 10, rect.top + rect.height / 2);
        n += Math.abs(p[0] - 0x20) + Math.abs(p[1] - 0x24) + Math.abs(p[2] - 0x2b) > 24 ? 1 : 0;
      }
      drawn.push({ id: v.canvas.id, drawn: n });
    });
    document.getElementById('test-out').textContent = JSON.stringify(drawn);)",
                                  s, 2600);
  const auto j = out_json(r);
  REQUIRE(j.size() == 2);
  CHECK(j[0].at("id") == "predicted-view");
  CHECK(j[1].at("id") == "flat-view");
  for (const auto& v : j) CHECK(v.at("drawn").get<int>() >= 3);  // the fabric across the middle of each view
}
