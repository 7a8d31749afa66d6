// Test helper: open pages in headless Chromium (SwiftShader WebGL), returning their DOM, console lines and screenshots.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <catch2/catch.hpp>

#include "png_decode.hpp"
#include "test_files.hpp"

namespace weave::test {

struct PageRun {
  std::string dom;
  std::vector<std::string> console;  ///< every console message the page logged
  Decoded screenshot;
  std::string status;                ///< #status data-status
  std::string status_text;
  int vx = 0, vy = 0, vw = 0, vh = 0;  ///< #status data-viewport: the canvas in CSS px
  std::string status_attributes;       ///< #status's other attributes (data-darts, data-camera)
  std::string test_out;                ///< what a script added by open_with_script left in <pre id="test-out">
};

inline std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

/// What one headless run says before any check: "" when it ran, else why not (checked by the caller;
/// this part runs on worker threads, where Catch's macros may not be used).
struct RawRun {
  std::string problem;
  std::string dom, err, png;
};

/// The flags every headless run shares: SwiftShader WebGL, a 1000 x `height` window, its
/// profile in `dir`. As root (CI) it needs --no-sandbox.
inline std::vector<std::string> chromium_flags(const std::filesystem::path& dir, int height) {
  std::vector<std::string> f{"--headless=new", "--use-angle=swiftshader", "--enable-unsafe-swiftshader"};
  if (::geteuid() == 0) f.push_back("--no-sandbox");
  for (const char* flag : {"--hide-scrollbars", "--force-device-scale-factor=1", "--no-first-run", "--disable-extensions",
                           "--disable-background-networking", "--disable-sync", "--enable-logging=stderr", "--v=0"})
    f.push_back(flag);
  f.push_back("--window-size=1000," + std::to_string(height));
  f.push_back("--user-data-dir=" + (dir / "profile").string());
  return f;
}

/// Opens `html` in `chromium --headless=new` (chromium_flags), bounded to 90 s, with its
/// DOM, log and screenshot in `dir`.
inline RawRun run_chromium(const std::filesystem::path& html, const std::filesystem::path& dir, int height) {
  RawRun r;
  std::filesystem::create_directories(dir);
  const auto shot = dir / "screenshot.png", dom = dir / "dom.html", err = dir / "chromium.err";
  std::string cmd = "timeout -k 5 90 chromium ";
  for (const auto& f : chromium_flags(dir, height)) cmd += shell_quote(f) + " ";
  cmd += "--screenshot=" + shell_quote(shot.string()) + " --dump-dom ";
  cmd += shell_quote("file://" + std::filesystem::absolute(html).string());
  cmd += " >" + shell_quote(dom.string()) + " 2>" + shell_quote(err.string());
  const int status = std::system(cmd.c_str());
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
    r.problem = "chromium failed (exit status " + std::to_string(status) + "): " + cmd;
    return r;
  }
  auto read = [](const std::filesystem::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  r.dom = read(dom);
  r.err = read(err);
  r.png = read(shot);
  return r;
}

/// The checks' view of a run: its status line, console messages and decoded screenshot.
inline PageRun page_run(const RawRun& raw) {
  INFO(raw.problem);
  REQUIRE(raw.problem.empty());
  PageRun r;
  r.dom = raw.dom;
  std::istringstream lines(raw.err);
  for (std::string line; std::getline(lines, line);)
    if (line.find(":CONSOLE") != std::string::npos) r.console.push_back(line);
  r.screenshot = decode_png(raw.png, true);
  std::smatch m;
  static const std::regex status_re(
      "<p id=\"status\" data-status=\"([a-z]+)\"(?: data-viewport=\"(\\d+),(\\d+),(\\d+),(\\d+)\")?([^>]*)>([^<]*)");
  if (std::regex_search(r.dom, m, status_re)) {
    r.status = m[1];
    r.status_attributes = m[6];
    r.status_text = m[7];
    if (m[2].matched) {
      r.vx = std::stoi(m[2]);
      r.vy = std::stoi(m[3]);
      r.vw = std::stoi(m[4]);
      r.vh = std::stoi(m[5]);
    }
  }
  return r;
}

/// The text of <pre id="test-out"> in a dumped DOM, its entities decoded; "" when there is none.
inline std::string test_out_of(const std::string& dom) {
  const std::string open = "<pre id=\"test-out\">";
  const auto a = dom.find(open);
  if (a == std::string::npos) return "";
  const auto b = dom.find("</pre>", a);
  std::string t = dom.substr(a + open.size(), b == std::string::npos ? std::string::npos : b - a - open.size());
  std::string o;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] != '&') {
      o += t[i];
      continue;
    }
    const auto e = t.find(';', i);
    const std::string ent = t.substr(i, e == std::string::npos ? 1 : e - i + 1);
    o += ent == "&amp;" ? "&" : ent == "&lt;" ? "<" : ent == "&gt;" ? ">" : ent == "&quot;" ? "\"" : ent == "&nbsp;" ? " " : ent;
    i += ent.size() - 1;
  }
  return o;
}

/// A named attribute's value in PageRun::status_attributes ("" when absent).
inline std::string status_attribute(const PageRun& r, const std::string& name) {
  std::smatch m;
  if (std::regex_search(r.status_attributes, m, std::regex(" " + name + "=\"([^\"]*)\""))) return m[1];
  return "";
}

/// Opens one page (fails the test when chromium is missing: bootstrap installs it).
inline PageRun open_in_chromium(const std::filesystem::path& html, const Scratch& s, int height = 900) {
  REQUIRE(std::system("command -v chromium >/dev/null 2>&1") == 0);
  return page_run(run_chromium(html, s.dir / "chromium", height));
}

/// Opens a copy of `html` with `script` run after the page's own scripts (inserted before
/// </body>, as an inline script the page's policy allows); the script reports by writing into
/// a <pre id="test-out"> (PageRun::test_out).
inline PageRun open_with_script(const std::filesystem::path& html, const std::string& script, const Scratch& s,
                                int height = 900) {
  std::string page = slurp(html);
  const auto at = page.rfind("</body>");
  REQUIRE(at != std::string::npos);
  page.insert(at, "<pre id=\"test-out\"></pre>\n<script>\n" + script + "\n</script>\n");
  const auto copy = s.dir / ("scripted-" + html.filename().string());
  spit(copy, page);
  PageRun r = open_in_chromium(copy, s, height);
  r.test_out = test_out_of(r.dom);
  return r;
}

/// Inside the viewport of `r`'s screenshot: the standard deviation of the luminance and the
/// share of pixels that differ from the clear colour (#20242b) by more than 24 in some channel.
struct ViewportStats {
  double stddev = 0;
  double drawn = 0;
};

inline ViewportStats viewport_stats(const PageRun& r) {
  ViewportStats st;
  const Decoded& d = r.screenshot;
  double sum = 0, sum2 = 0;
  long n = 0, drawn = 0;
  for (int y = r.vy; y < std::min(d.height, r.vy + r.vh); ++y)
    for (int x = r.vx; x < std::min(d.width, r.vx + r.vw); ++x) {
      const int R = d.at(x, y, 0), G = d.at(x, y, 1), B = d.at(x, y, 2);
      const double l = 0.299 * R + 0.587 * G + 0.114 * B;
      sum += l;
      sum2 += l * l;
      ++n;
      drawn += std::abs(R - 0x20) > 24 || std::abs(G - 0x24) > 24 || std::abs(B - 0x2b) > 24;
    }
  if (n == 0) return st;
  const double mean = sum / static_cast<double>(n);
  st.stddev = std::sqrt(std::max(0.0, sum2 / static_cast<double>(n) - mean * mean));
  st.drawn = static_cast<double>(drawn) / static_cast<double>(n);
  return st;
}

}  // namespace weave::test
