// "Did you mean": the edit distance against the whole table computed independently, and the choice's rules.
#include <catch2/catch.hpp>

#include <algorithm>
#include <random>
#include <string>
#include <vector>

#include "weave/diag/suggest.hpp"

namespace {

// Optimal string alignment over the whole (n+1) x (m+1) table, as the textbook writes it.
int reference_distance(const std::string& a, const std::string& b) {
  const std::size_t n = a.size(), m = b.size();
  std::vector<std::vector<int>> d(n + 1, std::vector<int>(m + 1, 0));
  for (std::size_t i = 0; i <= n; ++i) d[i][0] = static_cast<int>(i);
  for (std::size_t j = 0; j <= m; ++j) d[0][j] = static_cast<int>(j);
  for (std::size_t i = 1; i <= n; ++i)
    for (std::size_t j = 1; j <= m; ++j) {
      d[i][j] = std::min({d[i - 1][j] + 1, d[i][j - 1] + 1, d[i - 1][j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1]) d[i][j] = std::min(d[i][j], d[i - 2][j - 2] + 1);
    }
  return d[n][m];
}

// The nearest candidate within the limit by the reference distance, first on ties; a case-only
// difference first of all.
std::string reference_choice(const std::string& word, const std::vector<std::string>& candidates) {
  auto lower = [](std::string s) {
    for (char& c : s) c = static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
    return s;
  };
  for (const auto& c : candidates)
    if (c != word && lower(c) == lower(word)) return c;
  const int limit = std::max(1, static_cast<int>(word.size()) / 3);
  std::string best;
  int best_d = limit + 1;
  for (const auto& c : candidates)
    if (c != word && reference_distance(word, c) < best_d) {
      best_d = reference_distance(word, c);
      best = c;
    }
  return best;
}

}  // namespace

TEST_CASE("suggest: edit distance of known pairs", "[diag]") {
  using weave::diag::edit_distance;
  CHECK(edit_distance("", "") == 0);
  CHECK(edit_distance("", "abc") == 3);
  CHECK(edit_distance("abc", "") == 3);
  CHECK(edit_distance("stitch", "stitch") == 0);
  CHECK(edit_distance("stich", "stitch") == 1);   // an insertion
  CHECK(edit_distance("stithc", "stitch") == 1);  // neighbours swapped
  CHECK(edit_distance("kitten", "sitting") == 3);
  CHECK(edit_distance("ca", "abc") == 3);  // optimal string alignment: no edit of a swapped pair
}

TEST_CASE("suggest: edit distance equals the whole table's on random words", "[diag]") {
  std::mt19937 rng(20261224);
  std::uniform_int_distribution<int> len(0, 12), letter(0, 3);  // four letters: many swaps and repeats
  for (int k = 0; k < 3000; ++k) {
    std::string a, b;
    for (int i = len(rng); i > 0; --i) a += static_cast<char>('a' + letter(rng));
    for (int i = len(rng); i > 0; --i) b += static_cast<char>('a' + letter(rng));
    INFO(a << " / " << b);
    REQUIRE(weave::diag::edit_distance(a, b) == reference_distance(a, b));
  }
}

TEST_CASE("suggest: did you mean chooses as the reference does", "[diag]") {
  using weave::diag::did_you_mean;
  const std::vector<std::string> keys = {"stitch", "material", "warps", "machine", "source", "surface", "STEP", "step"};
  CHECK(did_you_mean("stich", keys) == "stitch");
  CHECK(did_you_mean("Step", keys) == "STEP");  // a case-only difference first, in the candidates' order
  CHECK(did_you_mean("colour", keys).empty());  // too far from all
  CHECK(did_you_mean("stitch", keys).empty());  // the word itself is no suggestion
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> len(1, 10), letter(0, 4);
  std::vector<std::string> words;
  for (int k = 0; k < 40; ++k) {
    std::string w;
    for (int i = len(rng); i > 0; --i) w += static_cast<char>('a' + letter(rng));
    words.push_back(w);
  }
  for (int k = 0; k < 400; ++k) {
    std::string w;
    for (int i = len(rng); i > 0; --i) w += static_cast<char>((k % 5 == 0 ? 'A' : 'a') + letter(rng));
    INFO(w);
    REQUIRE(did_you_mean(w, words) == reference_choice(w, words));
  }
}
