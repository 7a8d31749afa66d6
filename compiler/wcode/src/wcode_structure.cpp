// The W-code's cross-line rules, apart from the line reader (wcode_reader.cpp) that feeds them.
#include "structure.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include <fmt/core.h>

#include "wording.hpp"
#include "weave/diag/numbers.hpp"
#include "weave/wcode/isa.hpp"

namespace weave::wcode::detail {
namespace {

constexpr std::string_view kRowShape = "each row is B (lift), one or more C (release), D (shuttle)";

// The cross-line rules: A first, rows of B, C (one or more), D, E last, one width, alternating D,
// no lift while held, at most kMaxReleasesPerRow C lines a row and within the machine's
// height_max_mm, the machine's width.
class Structure {
public:
  Structure(const diag::SourceFile& src, BoundedDiagnostics& diags, const ReadLines& r)
      : src_(src), diags_(diags), r_(r) {}

  WcodeSummary run(const CheckOptions& options) {
    defaults_ = options.release_defaults ? &*options.release_defaults : nullptr;
    WcodeSummary sum;
    if (options.machine_warps) {
      sum.machine_warps = *options.machine_warps;
      sum.machine_source = options.machine_source;
    } else if (!r_.machine_lines.empty()) {
      sum.machine_warps = r_.machine_lines.front().second;
      sum.machine_source = fmt::format("@machine at line {}", r_.machine_lines.front().first);
    } else {
      sum.machine_warps = kPrototypeWarps;
      sum.machine_source = "the prototype's default";
    }
    for (std::size_t k = 1; k < r_.machine_lines.size(); ++k)
      if (r_.machine_lines[k].second != r_.machine_lines.front().second)
        diags_.error(
            src_, r_.machine_lines[k].first, 0,
            fmt::format("@machine says {} here but {} at line {}; one job runs on one machine: remove one "
                        "of them or make them agree",
                        detail::count(r_.machine_lines[k].second, "warp"),
                        detail::count(r_.machine_lines.front().second, "warp"), r_.machine_lines.front().first));

    for (const auto& s : r_.program.statements) {
      if (const auto* in = std::get_if<Instruction>(&s))
        instruction(*in);
      else if (const auto* d = std::get_if<Directive>(&s))
        directive(*d);
    }
    finish();
    // Warp indices, and the warps a row turns at, can only be judged once the width is known.
    for (const Directive* d : turn_directives_) {
      long long last = 0;
      if (width_ > 0 && parse_int(d->get("last", ""), last) && last > width_)
        diags_.error(src_, d->line, key_column(*d, "last"),
                     fmt::format("@row last={} names a warp beyond the {} this program drives; the weft turns at "
                                 "a warp of the row (1..{})",
                                 last, width_, width_));
    }
    for (const Directive* d : warp_directives_) {
      long long j = 0;
      if (width_ > 0 && parse_int(d->get("index", ""), j) && j > width_)
        diags_.warning(src_, d->line, 0,
                       fmt::format("@warp index={} names a warp beyond the {} this program drives; fix its index or "
                                   "remove it",
                                   j, width_));
    }
    sum.rows = rows_;
    sum.warps = width_;
    if (options.check_width && width_ > sum.machine_warps)
      diags_.error(src_, width_line_, sum.machine_warps + 2,
                   fmt::format("this program drives {} but the machine has {} (limit from {}); use a wider "
                               "machine (@machine warps=N or --machine-warps N) or a narrower piece",
                               detail::count(width_, "warp"), sum.machine_warps, sum.machine_source));
    return sum;
  }

private:
  enum class State { before_a, row_or_e, need_c, need_d, after_e };

  bool malformed(const Instruction& in) const { return r_.malformed.count(in.line) > 0; }

  void directive(const Directive& d) {
    if (state_ == State::after_e) {
      diags_.error(src_, d.line, 1,
                   fmt::format("@{} after E (line {}): only comments and blank lines may follow E", d.name, e_line_));
      return;
    }
    // The release limit needs s_h (@stitch, from where it stands on) and the machine's maximum.
    if (d.name == "stitch")
      if (auto h = d.number("height_mm")) stitch_height_ = {*h, d.line};
    if (d.name == "machine")
      if (auto hi = d.number("height_max_mm")) height_max_ = {*hi, d.line};
    if (d.name == "warp") warp_directives_.push_back(&d);
    if (d.name == "row") turns(d);
    // @row annotates the next row: its index must be that row's number.
    long long index = 0;
    if (d.name == "row" && parse_int(d.get("index", ""), index)) {
      const int next = rows_ + 1;
      if (state_ == State::need_c || state_ == State::need_d)
        diags_.warning(src_, d.line, 1, "@row inside a row (between its B and D); it annotates the next row");
      else if (index != next && index != next + row_shift_) {
        diags_.warning(src_, d.line, 0,
                       fmt::format("@row index={} stands before row {}; the index should be {}", index, next, next));
        // One warning per slip: later indices may follow this one's numbering (or the rows').
        row_shift_ = index - next;
      }
    }
  }

  // @row first= last=: both or neither, first <= last (the width is judged at the end).
  void turns(const Directive& d) {
    const auto first = d.text("first"), last = d.text("last");
    if (!first && !last) return;
    if (!first || !last) {
      diags_.error(src_, d.line, key_column(d, first ? "first" : "last"),
                   fmt::format("@row gives {}= without {}=; the weft turns at two warps: give both (first <= last) "
                               "or neither",
                               first ? "first" : "last", first ? "last" : "first"));
      return;
    }
    long long f = 0, l = 0;
    if (!parse_int(*first, f) || !parse_int(*last, l)) return;  // the reader has reported the value
    if (f > l) {
      diags_.error(src_, d.line, key_column(d, "last"),
                   fmt::format("@row last={} is left of first={}; first is the row's leftmost turning warp, last its "
                               "rightmost (first <= last)",
                               l, f));
      return;
    }
    turn_directives_.push_back(&d);
  }

  // The 1-based column of ` key=` on the directive's line (0 when it cannot be found).
  int key_column(const Directive& d, std::string_view key) const {
    const std::string_view l = src_.line(d.line);
    for (std::size_t at = l.find(key); at != std::string_view::npos; at = l.find(key, at + 1))
      if (at > 0 && (l[at - 1] == ' ' || l[at - 1] == '\t') && at + key.size() < l.size() && l[at + key.size()] == '=')
        return static_cast<int>(at) + 1;
    return 0;
  }

  void instruction(const Instruction& in) {
    const char letter = spec(in.op).letter;
    // After a line that could not be read at all, the row it belonged to is not judged: it
    // may have been the missing B or C. Judging resumes with the next row.
    const auto unread = r_.unreadable.upper_bound(prev_line_);
    if (unread != r_.unreadable.end() && *unread < in.line) quiet_until_row_ = true;
    prev_line_ = in.line;
    if (quiet_until_row_ && state_ != State::before_a && state_ != State::after_e && in.op != Op::init &&
        in.op != Op::end) {
      if (in.op == Op::lift) {
        b_ = &in;
        c_ = nullptr;
        state_ = State::need_c;
        quiet_until_row_ = false;
        bits(in);
        return;
      }
      if (in.op == Op::release) {
        if (state_ != State::need_d) {
          c_ = &in;
          c_lines_ = 0;
        }
        ++c_lines_;
        judge_lift_ = false;
        state_ = State::need_d;
        bits(in);
        return;
      }
      if (in.op == Op::shuttle) {
        if (!malformed(in)) last_d_ = &in;
        ++rows_;  // the unreadable line stood for this row's B or C: the rows after keep their numbers
        b_ = c_ = nullptr;
        state_ = State::row_or_e;
        quiet_until_row_ = false;
        return;
      }
    }
    quiet_until_row_ = false;
    if (state_ == State::after_e) {
      diags_.error(src_, in.line, 1,
                   fmt::format("{} after E (line {}): only comments and blank lines may follow E", letter, e_line_));
      return;
    }
    if (state_ == State::before_a && in.op != Op::init) {
      diags_.error(
          src_, in.line, 1,
          fmt::format("W-code starts with A (init), but the first command is {}; add a line 'A' before it", letter));
      state_ = State::row_or_e;
    }
    if (in.op != Op::init && in.op != Op::end) any_row_ = true;
    switch (in.op) {
      case Op::init:
        if (state_ == State::before_a) {
          state_ = State::row_or_e;
          a_line_ = in.line;
        } else {
          diags_.error(src_, in.line, 1,
                       fmt::format("a second A (the first is at line {}); A appears once, first", a_line_));
        }
        break;
      case Op::lift:
        if (state_ == State::need_c)
          diags_.error(src_, in.line, 1,
                       fmt::format("expected C (release) after the B at line {}; {}", b_->line, kRowShape));
        else if (state_ == State::need_d)
          diags_.error(src_, in.line, 1,
                       fmt::format("expected D (shuttle) to finish the row that starts at line {}; {}",
                                   b_ ? b_->line : c_->line, kRowShape));
        end_row_lifts();
        b_ = &in;
        c_ = nullptr;
        state_ = State::need_c;
        bits(in);
        break;
      case Op::release:
        // A C after the row's first releases one more stitch height (a float longer than its rows).
        if (state_ == State::need_d) {
          ++c_lines_;
          bits(in);
          release_limits(in);
          // A further C line that releases no warp pays out nothing: a mistake, never written.
          if (!malformed(in) && std::find(in.bits.begin(), in.bits.end(), std::uint8_t{1}) == in.bits.end())
            diags_.error(src_, in.line, 1,
                         fmt::format("C line {} of the row that starts at line {} releases no warp (every bit 0): "
                                     "only a row's first C may hold every warp; set the bits of the warps to "
                                     "release once more, or drop the line",
                                     c_lines_, b_ ? b_->line : c_->line));
          if (malformed(in) || in.bits.size() != released_.size()) judge_lift_ = false;
          else
            for (std::size_t j = 0; j < released_.size(); ++j) released_[j] |= in.bits[j];
          break;
        }
        if (state_ != State::need_c) {
          diags_.error(src_, in.line, 1,
                       fmt::format("C without a B before it; {}", kRowShape));
          b_ = nullptr;
        }
        c_ = &in;
        c_lines_ = 1;
        state_ = State::need_d;
        bits(in);
        release_limits(in);
        // A lifted warp must be released in the row: by any of its C lines, judged at its D.
        judge_lift_ = b_ && !malformed(*b_) && !malformed(in);
        released_ = in.bits;
        break;
      case Op::shuttle:
        if (state_ == State::need_c)
          diags_.error(src_, in.line, 1,
                       fmt::format("expected C (release) after the B at line {}; {}", b_->line, kRowShape));
        else if (state_ != State::need_d)
          diags_.error(src_, in.line, 1, fmt::format("D without a B and C before it; {}", kRowShape));
        if (!malformed(in)) {
          if (last_d_ && last_d_->direction == in.direction)
            diags_.error(src_, in.line, 2,
                         fmt::format("D{} repeats the direction of the previous row (line {}); the shuttle "
                                     "alternates, so this row must be D{}",
                                     in.direction, last_d_->line, 1 - in.direction));
          last_d_ = &in;
        }
        if (state_ == State::need_d && b_) ++rows_;
        end_row_lifts();
        b_ = c_ = nullptr;
        state_ = State::row_or_e;
        break;
      case Op::end:
        if (state_ == State::need_c || state_ == State::need_d)
          diags_.error(src_, in.line, 1,
                       fmt::format("E ends the job in the middle of the row that starts at line {}: {} missing",
                                   b_ ? b_->line : c_->line, state_ == State::need_c ? "C and D are" : "D is"));
        else if (!any_row_)
          diags_.error(src_, in.line, 1, "E right after A: a job needs at least one row (B, C, D)");
        end_row_lifts();
        state_ = State::after_e;
        e_line_ = in.line;
        break;
    }
  }

  void bits(const Instruction& in) {
    if (malformed(in)) return;
    const int w = static_cast<int>(in.bits.size());
    if (width_ == 0) {
      width_ = w;
      width_line_ = in.line;
      width_letter_ = spec(in.op).letter;
      return;
    }
    if (w != width_)
      diags_.error(src_, in.line, std::min(w, width_) + 2,
                   fmt::format("{} has {} bit{} but the {} at line {} has {}; every B and C line has one bit per warp",
                               spec(in.op).letter, w, w == 1 ? "" : "s", width_letter_, width_line_, width_));
  }

  // The row's c_lines_-th C: at most kMaxReleasesPerRow of them, and C lines x s_h within the
  // machine's height maximum, above which the beams' release loses the tension: the header's
  // (@stitch height_mm, @machine height_max_mm), else the defaults the caller gives (a note at the
  // first row that uses one says so). One error per row, at its first C line beyond the limit.
  void release_limits(const Instruction& c) {
    const int start = b_ ? b_->line : c_->line;
    if (c_lines_ == kMaxReleasesPerRow + 1) {
      diags_.error(src_, c.line, 1,
                   fmt::format("a {}th C in the row that starts at line {}; a row has at most {} C lines (one stitch "
                               "height each): spread the release over more rows",
                               c_lines_, start, kMaxReleasesPerRow));
      return;
    }
    // One C line is one s_h, which the runtime judges against the machine's range (@stitch).
    if (c_lines_ < 2 || c_lines_ > kMaxReleasesPerRow) return;
    if ((!stitch_height_ || !height_max_) && !defaults_) return;
    const double h = stitch_height_ ? stitch_height_->first : defaults_->stitch_height_mm;
    const double most = height_max_ ? height_max_->first : defaults_->height_max_mm;
    const std::string h_from = stitch_height_ ? fmt::format("@stitch at line {}", stitch_height_->second)
                                              : defaults_->source + "; the file has no @stitch height_mm";
    const std::string most_from = height_max_ ? fmt::format("@machine at line {}", height_max_->second)
                                              : defaults_->source + "; the file has no @machine height_max_mm";
    if (c_lines_ == 2 && (!stitch_height_ || !height_max_) && !defaults_noted_) {
      defaults_noted_ = true;
      const std::string missing = !height_max_ && !stitch_height_ ? "@machine height_max_mm= and @stitch height_mm="
                                  : !height_max_                  ? "@machine height_max_mm="
                                                                  : "@stitch height_mm=";
      diags_.add(diag::Diagnostic::at(
          diag::Severity::note, src_, c.line, 1,
          fmt::format("the row that starts at line {} repeats C and the file gives no {}: it is judged as `weave "
                      "run` without --profile judges it, with {} for that: C lines x {} mm within height_max_mm={}; "
                      "give {} in the header for another machine",
                      start, missing, defaults_->source, diag::number(h), diag::number(most), missing)));
    }
    // The row's first C line beyond the limit gets the error, the ones after it none.
    if (!releases_exceed(c_lines_, h, most) || releases_exceed(c_lines_ - 1, h, most)) return;
    const double paid = c_lines_ * h;
    const int fits = releases_fitting(h, most);
    // s_h alone beyond the maximum: that is the @stitch line's error (the dry run's range check), not this row's.
    if (fits < 1) return;
    diags_.error(src_, c.line, 1,
                 fmt::format("{} C lines in the row that starts at line {} release {} x {} mm = {} mm a row, beyond "
                             "the machine's height_max_mm={} ({}): the beams lose the tension; use at most {} C "
                             "line{} a row at this stitch height ({})",
                             c_lines_, start, c_lines_, diag::number(h), diag::number(paid), diag::number(most),
                             most_from, fits, fits == 1 ? "" : "s", h_from));
  }

  // The row's C lines are all read (its D, or the B or E that cuts it short): its lifted warps are judged.
  void end_row_lifts() {
    if (state_ == State::need_d && b_ && c_ && judge_lift_) lift_while_held(*b_, *c_);
    judge_lift_ = false;
  }

  // The row's B against released_, every C line of the row (c, its first, locates the error).
  void lift_while_held(const Instruction& b, const Instruction& c) {
    std::size_t n = std::min(b.bits.size(), released_.size());
    std::vector<std::size_t> bad;
    for (std::size_t j = 0; j < n; ++j)
      if (b.bits[j] == 1 && released_[j] == 0) bad.push_back(j + 1);
    if (bad.empty()) return;
    std::string list;
    for (std::size_t k = 0; k < bad.size() && k < 8; ++k) list += (k ? ", " : "") + std::to_string(bad[k]);
    if (bad.size() > 8) list += fmt::format(" and {} more", bad.size() - 8);
    diags_.error(src_, c.line, static_cast<int>(bad.front()) + 1,
                 fmt::format("warp{} {} lifted by the B at line {} but held here (C bit 0){}; a held warp (blue) "
                             "stays down, a lifted one (magenta) is released: set {} bit to 0 in the B or to 1 in one of the row's C lines",
                             bad.size() == 1 ? "" : "s", list, b.line,
                             c_lines_ > 1 ? fmt::format(" and in the row's {}", diag::count(c_lines_ - 1, "other C line")) : "",
                             bad.size() == 1 ? "its" : "their"));
  }

  void finish() {
    if (state_ == State::after_e) return;
    end_row_lifts();
    if (state_ == State::before_a) {
      const bool empty = src_.text().empty();
      diags_.error(src_, std::max(1, src_.line_count()), 0,
                   empty ? "empty file: W-code starts with A, then rows of B, C, D, then E"
                         : "no commands: W-code starts with A, then rows of B, C, D, then E");
      return;
    }
    diags_.error(src_, last_line(), 0, "the job does not end with E; add a line 'E' after the last row");
  }

  int last_line() const {
    for (int l = src_.line_count(); l >= 1; --l)
      if (src_.line(l).find_first_not_of(" \t") != std::string_view::npos) return l;
    return std::max(1, src_.line_count());
  }

  const diag::SourceFile& src_;
  BoundedDiagnostics& diags_;
  const ReadLines& r_;
  State state_ = State::before_a;
  const Instruction* b_ = nullptr;
  const Instruction* c_ = nullptr;  ///< the row's first C
  int c_lines_ = 0;                 ///< C lines of the current row so far
  std::vector<std::uint8_t> released_;  ///< the row's C lines' bits or-ed: the warps the row releases
  bool judge_lift_ = false;         ///< the row's B and C lines are readable: judge lift_while_held at D
  std::optional<std::pair<double, int>> stitch_height_;  ///< @stitch height_mm and its line, as met
  std::optional<std::pair<double, int>> height_max_;     ///< @machine height_max_mm and its line
  const CheckOptions::ReleaseDefaults* defaults_ = nullptr;  ///< what the header does not say, or none
  bool defaults_noted_ = false;     ///< the note on the defaults has been given
  const Instruction* last_d_ = nullptr;
  std::vector<const Directive*> warp_directives_;
  std::vector<const Directive*> turn_directives_;  ///< @row with a well-ordered first= last=
  int a_line_ = 0;
  int e_line_ = 0;
  int rows_ = 0;
  long long row_shift_ = 0;        ///< @row indices minus row numbers, after a warned slip
  int prev_line_ = 0;              ///< line of the previous instruction
  bool quiet_until_row_ = false;   ///< an unreadable line stands in this row: its structure is not judged
  bool any_row_ = false;
  int width_ = 0;
  int width_line_ = 0;
  char width_letter_ = 'B';
};

}  // namespace

WcodeSummary check_structure(const diag::SourceFile& src, BoundedDiagnostics& diags, const ReadLines& read,
                             const CheckOptions& options) {
  Structure structure(src, diags, read);
  return structure.run(options);
}

}  // namespace weave::wcode::detail
