// The W-code reader: line syntax here; the cross-line structure (wcode_structure.cpp) runs on what it read.
#include "weave/diag/diagnostics.hpp"
#include "weave/wcode/wcode_reader.hpp"

#include <algorithm>
#include <charconv>
#include <set>

#include <fmt/core.h>

#include "bounded.hpp"
#include "structure.hpp"
#include "wording.hpp"
#include "weave/wcode/isa.hpp"

namespace weave::wcode {

namespace {

using detail::BoundedDiagnostics;
using detail::show_byte;

bool is_ident_start(char c) { return (c >= 'a' && c <= 'z') || c == '_'; }
bool is_ident(char c) { return is_ident_start(c) || (c >= '0' && c <= '9'); }

std::string directive_names() {
  std::string out;
  for (const auto& d : kDirectives) {
    out += out.empty() ? "@" : ", @";
    out += d.name;
  }
  return out;
}

std::string directive_keys(std::string_view name) {
  const std::string keys = directive_key_list(name, ", ");
  return keys.empty() ? "none" : keys;
}

using detail::parse_int;

bool parse_length(std::string_view v, double& out) {
  if (v.empty() || !std::all_of(v.begin(), v.end(), [](char c) { return (c >= '0' && c <= '9') || c == '.'; }))
    return false;
  auto [p, ec] = std::from_chars(v.data(), v.data() + v.size(), out);
  return ec == std::errc() && p == v.data() + v.size();
}

// One reading pass over the lines; the structural pass runs on what it produced.
class Reader {
public:
  Reader(const diag::SourceFile& src, BoundedDiagnostics& diags) : src_(src), diags_(diags) {}

  // Statements in order; lines whose A-E payload was malformed are remembered so
  // the structural pass keeps their place in the row but does not judge their bits.
  Program program;
  std::set<int> malformed;
  std::set<int> unreadable;                         // lines of unknown commands
  std::vector<std::pair<int, int>> machine_lines;  // (line, warps) of @machine warps=N

  void line(int no, std::string_view l) {
    if (l.find_first_not_of(" \t") == std::string_view::npos) return;  // blank
    char c = l.front();
    if (c == ';') {
      std::string_view t = l.substr(1);
      if (!t.empty() && t.front() == ' ') t.remove_prefix(1);
      program.statements.emplace_back(Comment{std::string(t), no});
      return;
    }
    if (c == '@') return directive(no, l);
    if (const OpSpec* op = find_op(c)) return instruction(no, l, *op);
    std::string hint;
    if (c == ' ' || c == '\t')
      hint = "; commands start in column 1, without blanks before them";
    else if (!detail::bom_hint(src_, no, 0).empty())
      hint = "; " + detail::bom_hint(src_, no, 0);
    const OpSpec* upper = c >= 'a' && c <= 'z' ? find_op(static_cast<char>(c - 'a' + 'A')) : nullptr;
    if (upper) hint = fmt::format("; commands are upper case: '{}'", upper->letter);
    diags_.error(src_, no, 1,
                 fmt::format("unknown command {}: a W-code line is one of A-E, a '; comment' or an '@directive'{}",
                             show_byte(c), hint));
    // Whatever it was meant to be (a B or C in the wrong case, an extra line), the row around it
    // is not judged (no follow-on "C without a B", no shifted @row indices): one slip, one error.
    unreadable.insert(no);
  }

private:
  // A whole number too large says so (it is not "not a whole number").
  static std::string whole_number_message(const std::string& directive, std::string_view key, std::string_view value,
                                          int least) {
    const bool digits = !value.empty() && std::all_of(value.begin(), value.end(), [](char c) { return c >= '0' && c <= '9'; });
    if (digits && value.find_first_not_of('0') != std::string_view::npos && (value.size() > 10 || std::stoll(std::string(value)) > 1'000'000'000))
      return fmt::format("@{} {} = {} is too large: at most 1000000000", directive, key, value);
    return fmt::format("@{} {} must be a whole number >= {}, not \"{}\"", directive, key, least, value);
  }

  void instruction(int no, std::string_view l, const OpSpec& op) {
    Instruction in;
    in.op = op.op;
    in.line = no;
    std::string_view payload = l.substr(1);
    bool bad = false;
    switch (op.payload) {
      case Payload::none:
        if (!payload.empty()) {
          diags_.error(src_, no, 2,
                       fmt::format("{} ({}) takes nothing after its letter; found {}", op.letter, op.name,
                                   show_byte(payload.front())));
          bad = true;
        }
        break;
      case Payload::warp_bits:
        if (payload.empty()) {
          diags_.error(src_, no, 2,
                       fmt::format("{} ({}) needs one bit 0/1 per warp after its letter, e.g. {}0110", op.letter,
                                   op.name, op.letter));
          bad = true;
          break;
        }
        in.bits.reserve(payload.size());
        for (std::size_t k = 0; k < payload.size(); ++k) {
          char b = payload[k];
          if (b == '0' || b == '1') {
            in.bits.push_back(static_cast<std::uint8_t>(b - '0'));
            continue;
          }
          diags_.error(src_, no, static_cast<int>(k) + 2,
                       fmt::format("{} in the bits of {} ({}): every warp bit is 0 or 1{}", show_byte(b), op.letter,
                                   op.name, b == ' ' || b == '\t' ? "; a W-code command has no blanks" : ""));
          bad = true;
          break;
        }
        break;
      case Payload::direction:
        if (payload == "0" || payload == "1") {
          in.direction = payload.front() - '0';
        } else {
          int col = payload.empty() ? 2 : (payload.front() == '0' || payload.front() == '1' ? 3 : 2);
          diags_.error(src_, no, col,
                       fmt::format("{} ({}) takes one direction digit: {}0 (left to right) or {}1 (right to left)",
                                   op.letter, op.name, op.letter, op.letter));
          bad = true;
        }
        break;
    }
    if (bad) malformed.insert(no);
    program.statements.emplace_back(std::move(in));
  }

  void directive(int no, std::string_view l) {
    Directive d;
    d.line = no;
    std::size_t k = 1;
    while (k < l.size() && is_ident(l[k])) ++k;
    d.name = std::string(l.substr(1, k - 1));
    if (d.name.empty() || !is_ident_start(d.name.front())) {
      diags_.error(src_, no, 2, "a directive is '@name key=value ...' with a lower-case name");
      return;
    }
    if (k < l.size() && l[k] != ' ' && l[k] != '\t') {
      diags_.error(src_, no, static_cast<int>(k) + 1,
                   fmt::format("{} after the directive name @{}; separate key=value pairs with blanks", show_byte(l[k]),
                               d.name));
      return;
    }
    std::vector<int> key_cols;
    while (true) {
      while (k < l.size() && (l[k] == ' ' || l[k] == '\t')) ++k;
      if (k >= l.size()) break;
      std::size_t ks = k;
      while (k < l.size() && is_ident(l[k])) ++k;
      if (k == ks || !is_ident_start(l[ks]) || k >= l.size() || l[k] != '=') {
        std::size_t at = (k == ks || !is_ident_start(l[ks])) ? ks : k;
        diags_.error(src_, no, static_cast<int>(at) + 1,
                     fmt::format("expected key=value in @{} (a key is lower-case letters, digits and '_')", d.name));
        return;
      }
      std::string key(l.substr(ks, k - ks));
      ++k;  // '='
      std::string value;
      if (k < l.size() && l[k] == '"') {
        std::size_t qs = k++;
        bool closed = false;
        while (k < l.size()) {
          char c = l[k++];
          if (c == '"') {
            closed = true;
            break;
          }
          if (c != '\\') {
            value.push_back(c);
            continue;
          }
          char e = k < l.size() ? l[k++] : '\0';
          switch (e) {
            case '"': value.push_back('"'); break;
            case '\\': value.push_back('\\'); break;
            case 'n': value.push_back('\n'); break;
            case 't': value.push_back('\t'); break;
            case 'r': value.push_back('\r'); break;
            default:
              diags_.error(src_, no, static_cast<int>(k) - 1,
                           "unknown escape in a quoted value; use \\\" \\\\ \\n \\t or \\r");
              return;
          }
        }
        if (!closed) {
          diags_.error(src_, no, static_cast<int>(qs) + 1, "unterminated quoted value: add the closing '\"'");
          return;
        }
        if (k < l.size() && l[k] != ' ' && l[k] != '\t') {
          diags_.error(src_, no, static_cast<int>(k) + 1, "expected a blank after the closing '\"'");
          return;
        }
      } else {
        std::size_t vs = k;
        while (k < l.size() && l[k] != ' ' && l[k] != '\t') {
          if (l[k] == '"') {
            diags_.error(src_, no, static_cast<int>(k) + 1, "a quote inside a bare value; quote the whole value");
            return;
          }
          ++k;
        }
        value = std::string(l.substr(vs, k - vs));
      }
      for (const auto& [ok, ov] : d.args)
        if (ok == key) {
          diags_.error(src_, no, static_cast<int>(ks) + 1, fmt::format("key '{}' given twice in @{}", key, d.name));
          return;
        }
      d.args.emplace_back(std::move(key), std::move(value));
      key_cols.push_back(static_cast<int>(ks) + 1);
    }

    const DirectiveSpec* spec_d = find_directive(d.name);
    if (!spec_d) {
      diags_.warning(src_, no, 2,
                     fmt::format("unknown directive @{} (known: {}); it is kept, and a machine skips it", d.name,
                                 directive_names()));
    } else if (!value_checks(no, d, key_cols)) {
      return;
    }
    program.statements.emplace_back(std::move(d));
  }

  // Checks the values of a known directive; false (after an error) when one is unusable.
  bool value_checks(int no, const Directive& d, const std::vector<int>& cols) {
    bool ok = true;
    for (std::size_t a = 0; a < d.args.size(); ++a) {
      const auto& [key, value] = d.args[a];
      const DirectiveKey* ks = find_directive_key(d.name, key);
      int col = cols[a];
      int vcol = col + static_cast<int>(key.size()) + 1;
      if (!ks) {
        diags_.warning(src_, no, col,
                       fmt::format("unknown key '{}' for @{} (known: {}); it is kept but means nothing", key, d.name,
                                   directive_keys(d.name)));
        continue;
      }
      long long n = 0;
      double x = 0;
      switch (ks->kind) {
        case ValueKind::text: break;
        case ValueKind::positive:
          if (!parse_int(value, n) || n < 1 || n > 1'000'000'000) {
            diags_.error(src_, no, vcol, whole_number_message(d.name, key, value, 1));
            ok = false;
          }
          break;
        case ValueKind::natural:
          if (!parse_int(value, n) || n > 1'000'000'000) {
            diags_.error(src_, no, vcol, whole_number_message(d.name, key, value, 0));
            ok = false;
          }
          break;
        case ValueKind::length_mm:
          if (!parse_length(value, x)) {
            diags_.error(
                src_, no, vcol,
                fmt::format("@{} {} must be a length in millimetres like 2 or 1.5, not \"{}\"", d.name, key, value));
            ok = false;
          }
          break;
      }
      if (ok && d.name == "wcode" && key == "version" && n != kWcodeVersion) {
        diags_.error(
            src_, no, vcol,
            fmt::format("W-code version {} is not supported; this weave reads version {}", value, kWcodeVersion));
        ok = false;
      }
      if (ok && d.name == "machine" && key == "warps") machine_lines.emplace_back(no, static_cast<int>(n));
    }
    return ok;
  }

  const diag::SourceFile& src_;
  BoundedDiagnostics& diags_;
};

}  // namespace

CheckResult check_wcode(const diag::SourceFile& src, const CheckOptions& options) {
  CheckResult out;
  BoundedDiagnostics diags(src.path(), options.max_errors);
  const std::string& text = src.text();
  auto bin = std::find_if(text.begin(), text.end(), detail::is_binary_byte);
  if (bin != text.end()) {
    auto [line, col] = src.position(static_cast<std::size_t>(bin - text.begin()));
    diags.error(
        src, line, col,
        fmt::format("not a text file ({} here); W-code is text: lines A, B<bits>, C<bits>, D0/D1, E", show_byte(*bin)));
    out.diagnostics = diags.finish();
    return out;
  }
  Reader reader(src, diags);
  detail::for_each_line(text, [&](int no, std::string_view l) {
    reader.line(no, l);
    return true;
  });
  diags.next_phase();
  out.summary = detail::check_structure(src, diags, {reader.program, reader.malformed, reader.machine_lines, reader.unreadable}, options);
  out.program = std::move(reader.program);
  out.diagnostics = diags.finish();
  return out;
}

Program read_wcode(const diag::SourceFile& src, const CheckOptions& options) {
  CheckResult r = check_wcode(src, options);
  if (!r.ok()) throw diag::UserError(r.diagnostics);
  return std::move(r.program);
}

Program load_wcode(const std::string& path, const CheckOptions& options) {
  return read_wcode(*diag::SourceFile::load(path, diag::InputKind::wcode), options);
}

CheckResult check_program(const Program& p, const CheckOptions& options, const std::string& name) {
  // The structural rules on the statements themselves (no text written and read back).
  const diag::SourceFile src(name, "");
  BoundedDiagnostics diags(name, options.max_errors);
  const std::set<int> malformed, unreadable;
  std::vector<std::pair<int, int>> machine_lines;
  for (const auto& s : p.statements)
    if (const auto* d = std::get_if<Directive>(&s); d && d->name == "machine")
      if (auto w = d->number("warps")) machine_lines.emplace_back(d->line, static_cast<int>(*w));
  CheckResult out;
  out.summary = detail::check_structure(src, diags, {p, malformed, machine_lines, unreadable}, options);
  out.program = p;
  out.diagnostics = diags.finish();
  return out;
}

}  // namespace weave::wcode
