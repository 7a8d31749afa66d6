// A unified diff: common ends, a longest common subsequence in between, hunks with context.
#include "unified_diff.hpp"

#include <algorithm>
#include <cstdint>
#include <vector>

#include <fmt/core.h>

namespace weave::cli {
namespace {

std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> out;
  std::size_t from = 0;
  while (from < s.size()) {
    const std::size_t nl = s.find('\n', from);
    if (nl == std::string::npos) {
      out.push_back(s.substr(from) + "\n\\ No newline at end of file");
      break;
    }
    out.push_back(s.substr(from, nl - from));
    from = nl + 1;
  }
  return out;
}

struct Edit {
  char op;  // ' ', '-' or '+'
  std::size_t a, b;  // line index in before (for ' ' and '-') and after (' ' and '+')
};

constexpr std::size_t kMaxCells = 4'000'000;
constexpr std::size_t kContext = 3;

std::vector<Edit> edits(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  std::size_t pre = 0;
  while (pre < a.size() && pre < b.size() && a[pre] == b[pre]) ++pre;
  std::size_t suf = 0;
  while (suf < a.size() - pre && suf < b.size() - pre && a[a.size() - 1 - suf] == b[b.size() - 1 - suf]) ++suf;
  const std::size_t n = a.size() - pre - suf, m = b.size() - pre - suf;
  std::vector<Edit> out;
  for (std::size_t k = 0; k < pre; ++k) out.push_back({' ', k, k});
  if (n * m <= kMaxCells && n > 0 && m > 0) {
    // lcs[i][j]: the longest common subsequence of a[pre+i..] and b[pre+j..].
    std::vector<std::uint32_t> lcs((n + 1) * (m + 1), 0);
    auto at = [&](std::size_t i, std::size_t j) -> std::uint32_t& { return lcs[i * (m + 1) + j]; };
    for (std::size_t i = n; i-- > 0;)
      for (std::size_t j = m; j-- > 0;)
        at(i, j) = a[pre + i] == b[pre + j] ? at(i + 1, j + 1) + 1 : std::max(at(i + 1, j), at(i, j + 1));
    std::size_t i = 0, j = 0;
    while (i < n || j < m) {
      if (i < n && j < m && a[pre + i] == b[pre + j]) {
        out.push_back({' ', pre + i++, pre + j++});
      } else if (i < n && (j == m || at(i + 1, j) >= at(i, j + 1))) {
        out.push_back({'-', pre + i++, pre + j});
      } else {
        out.push_back({'+', pre + i, pre + j++});
      }
    }
  } else {
    for (std::size_t k = 0; k < n; ++k) out.push_back({'-', pre + k, pre + m});
    for (std::size_t k = 0; k < m; ++k) out.push_back({'+', pre + n, pre + k});
  }
  for (std::size_t k = 0; k < suf; ++k) out.push_back({' ', a.size() - suf + k, b.size() - suf + k});
  return out;
}

// `start,count` of a hunk side; an empty side names the line before it.
std::string range(std::size_t first, std::size_t count) {
  if (count == 0) return fmt::format("{},0", first);
  if (count == 1) return fmt::format("{}", first + 1);
  return fmt::format("{},{}", first + 1, count);
}

}  // namespace

std::string unified_diff(const std::string& before, const std::string& after, const std::string& old_name,
                         const std::string& new_name) {
  if (before == after) return "";
  const auto a = lines_of(before), b = lines_of(after);
  const auto e = edits(a, b);
  std::string out = fmt::format("--- {}\n+++ {}\n", old_name, new_name);
  std::size_t k = 0;
  while (k < e.size()) {
    while (k < e.size() && e[k].op == ' ') ++k;
    if (k == e.size()) break;
    const std::size_t start = k >= kContext ? k - kContext : 0;
    // Extend over changes closer together than twice the context.
    std::size_t end = k;
    for (;;) {
      while (end < e.size() && e[end].op != ' ') ++end;
      std::size_t same = end;
      while (same < e.size() && e[same].op == ' ' && same - end < 2 * kContext) ++same;
      if (same < e.size() && e[same].op != ' ') end = same;
      else break;
    }
    const std::size_t stop = std::min(e.size(), end + kContext);
    std::size_t na = 0, nb = 0;
    for (std::size_t j = start; j < stop; ++j) {
      na += e[j].op != '+';
      nb += e[j].op != '-';
    }
    out += fmt::format("@@ -{} +{} @@\n", range(e[start].a, na), range(e[start].b, nb));
    for (std::size_t j = start; j < stop; ++j) {
      const std::string& text = e[j].op == '+' ? b[e[j].b] : a[e[j].a];
      out += fmt::format("{}{}\n", e[j].op, text);
    }
    k = stop;
  }
  return out;
}

}  // namespace weave::cli
