// The formatter: tokens (comments among them) -> declarations, statements and bracket groups -> a layout.
#include "weave/lang/format.hpp"

#include <algorithm>
#include <memory>
#include <string_view>
#include <utility>
#include <vector>

#include <fmt/core.h>

#include "weave/lang/parse.hpp"

namespace weave::lang {
namespace {

// ---- tokens -------------------------------------------------------------------------
// The lexer runs only on text the parser accepted, so it can be simple: it splits what the
// grammar (grammar.hpp) reads as words, numbers, strings, punctuation and comments, and
// counts the new lines before each token (statements end at a new line outside brackets;
// two new lines are a blank line).

struct Token {
  enum class Kind { word, number, string, punct, comment };
  Kind kind = Kind::word;
  std::string text;
  int newlines_before = 0;
  bool is(std::string_view p) const { return kind == Kind::punct && text == p; }
  bool comment() const { return kind == Kind::comment; }
  bool own_line() const { return newlines_before > 0; }
};

bool word_char(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
}
bool digit(char c) { return c >= '0' && c <= '9'; }

std::vector<Token> tokenize(std::string_view s) {
  std::vector<Token> out;
  std::size_t i = 0;
  if (s.substr(0, 3) == "\xEF\xBB\xBF") i = 3;
  int newlines = 0;
  auto push = [&](Token::Kind kind, std::size_t from) {
    out.push_back({kind, std::string(s.substr(from, i - from)), newlines});
    newlines = 0;
  };
  while (i < s.size()) {
    const char c = s[i];
    const std::size_t from = i;
    if (c == '\n') {
      ++newlines;
      ++i;
    } else if (c == ' ' || c == '\t' || c == '\r') {
      ++i;
    } else if (c == '#') {
      while (i < s.size() && s[i] != '\n') ++i;
      push(Token::Kind::comment, from);
      auto& t = out.back().text;
      while (!t.empty() && (t.back() == ' ' || t.back() == '\t' || t.back() == '\r')) t.pop_back();
    } else if (c == '"') {
      ++i;
      while (i < s.size() && s[i] != '"') ++i;
      ++i;
      push(Token::Kind::string, from);
    } else if (digit(c) || (c == '-' && i + 1 < s.size() && digit(s[i + 1]))) {
      // grammar::number: -?digits(.digits)?([eE][+-]?digits)?; `10..20` stops before the dots.
      ++i;
      while (i < s.size() && digit(s[i])) ++i;
      if (i + 1 < s.size() && s[i] == '.' && digit(s[i + 1])) {
        ++i;
        while (i < s.size() && digit(s[i])) ++i;
      }
      if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
        std::size_t j = i + 1;
        if (j < s.size() && (s[j] == '+' || s[j] == '-')) ++j;
        if (j < s.size() && digit(s[j])) {
          i = j;
          while (i < s.size() && digit(s[i])) ++i;
        }
      }
      push(Token::Kind::number, from);
    } else if (word_char(c)) {
      while (i < s.size() && word_char(s[i])) ++i;
      push(Token::Kind::word, from);
    } else {
      i += (c == '.' && i + 1 < s.size() && s[i + 1] == '.') ? 2 : 1;
      push(Token::Kind::punct, from);
    }
  }
  return out;
}

// ---- structure ----------------------------------------------------------------------
// A node is a token, or a bracket group `(...)` / `[...]` holding nodes, commas and comments.
struct Node {
  Token tok;  // the token, or the group's opening bracket
  bool group = false;
  std::string close;
  std::vector<Node> kids;
};

// A line-level unit: a declaration's head (with its block when it has one) or a statement.
struct Item {
  bool is_comment = false;  // an own-line comment; `head_comment` holds it
  bool blank_before = false;
  std::vector<Node> head;
  std::string head_comment;  // trailing the head line (after `{` for a block)
  bool has_block = false;
  std::vector<Item> block;
  std::string close_comment;  // trailing the `}` line
};

class Reader {
public:
  explicit Reader(std::vector<Token> toks) : t_(std::move(toks)) {}

  std::vector<Item> items(bool in_block) {
    std::vector<Item> out;
    while (i_ < t_.size()) {
      const Token& tok = t_[i_];
      if (in_block && tok.is("}")) break;
      if (tok.comment()) {
        // A comment on the line of what came before trails it; otherwise it stands alone.
        if (!tok.own_line() && !out.empty() && !out.back().is_comment) {
          std::string& slot = out.back().has_block ? out.back().close_comment : out.back().head_comment;
          if (slot.empty()) {
            slot = tok.text;
            ++i_;
            continue;
          }
        }
        Item c;
        c.is_comment = true;
        c.blank_before = tok.newlines_before >= 2;
        c.head_comment = tok.text;
        out.push_back(std::move(c));
        ++i_;
        continue;
      }
      const std::size_t before = i_;
      out.push_back(unit());
      // Only text the parser accepted gets here, so every unit consumes a token.
      if (i_ == before) throw diag::InternalError(fmt::format("weave fmt: no statement at `{}` (a bug)", tok.text));
    }
    return out;
  }

private:
  Item unit() {
    Item it;
    it.blank_before = t_[i_].newlines_before >= 2;
    while (i_ < t_.size()) {
      const Token& tok = t_[i_];
      if (tok.comment() || tok.is("}")) break;
      if (!it.head.empty() && tok.own_line()) break;
      if (tok.is(";")) {
        ++i_;
        break;
      }
      if (tok.is("{")) {
        ++i_;
        it.has_block = true;
        if (i_ < t_.size() && t_[i_].comment() && !t_[i_].own_line()) it.head_comment = t_[i_++].text;
        it.block = items(true);
        ++i_;  // the `}`
        break;
      }
      it.head.push_back(node());
    }
    return it;
  }

  Node node() {
    Node n;
    n.tok = t_[i_++];
    if (n.tok.is("(") || n.tok.is("[")) {
      n.group = true;
      n.close = n.tok.is("(") ? ")" : "]";
      while (i_ < t_.size() && !t_[i_].is(n.close)) n.kids.push_back(node());
      ++i_;
    }
    return n;
  }

  std::vector<Token> t_;
  std::size_t i_ = 0;
};

// ---- documents ----------------------------------------------------------------------
// A small Wadler-style layout: a group prints flat when it fits on the rest of the line
// and holds no comment, else broken (each line break inside it a new line, indented).
struct Doc {
  enum class Kind { text, line, group, nest };
  Kind kind = Kind::text;
  std::string text;     // text; line: what it is when flat (" " or "")
  bool comment = false; // text that does not count for fitting (a trailing comment)
  bool must_break = false;
  int fill = -1;        // line in a filled group: the width of what follows up to the next line
  std::vector<Doc> kids;
};

Doc text(std::string s, bool comment = false) {
  Doc d;
  d.text = std::move(s);
  d.comment = comment;
  return d;
}
Doc line(const char* flat) {
  Doc d;
  d.kind = Doc::Kind::line;
  d.text = flat;
  return d;
}

// Spacing between two neighbours inside one statement (no line break is allowed there);
// `first` says that `a` starts the statement.
std::string gap(const Node& a, const Node& b, bool in_group, bool first) {
  const Token& x = a.tok;
  const Token& y = b.tok;
  if (y.is(",")) return "";
  if (x.is(",")) return " ";
  if (x.is("..") || y.is("..")) return "";
  if (x.kind == Token::Kind::word && y.is("(")) return "";                              // f(...)
  if (x.kind == Token::Kind::word && y.is("[") && first && x.text == "warp") return "";  // warp[...] = m
  if (y.is(":")) return in_group ? "" : " ";
  return " ";
}

Doc group_doc(const Node& g);

std::string trailing(const std::string& comment) { return "  " + comment; }

// Nodes of one element (no commas) side by side, from `from` on. A comment among them (only
// possible after an argument's `=`) ends its line, and the rest of the element continues on
// the next line, indented.
void append_run(std::vector<Doc>& out, const std::vector<Node>& nodes, bool in_group, std::size_t from = 0) {
  for (std::size_t k = from; k < nodes.size(); ++k) {
    if (nodes[k].tok.comment()) {
      Doc rest;
      rest.kind = Doc::Kind::nest;
      std::size_t j = k;
      for (; j < nodes.size() && nodes[j].tok.comment(); ++j) {
        if (j == k && !nodes[j].tok.own_line()) {
          rest.kids.push_back(text(trailing(nodes[j].tok.text), true));
        } else {
          rest.kids.push_back(line(""));
          rest.kids.push_back(text(nodes[j].tok.text));
        }
      }
      rest.kids.push_back(line(""));
      append_run(rest.kids, nodes, in_group, j);
      out.push_back(std::move(rest));
      return;
    }
    if (k > from) {
      const std::string g = gap(nodes[k - 1], nodes[k], in_group, k == 1);
      if (!g.empty()) out.push_back(text(g));
    }
    out.push_back(nodes[k].group ? group_doc(nodes[k]) : text(nodes[k].tok.text));
  }
}

Doc group_doc(const Node& g) {
  struct Elem {
    std::vector<std::string> leading;
    std::vector<Node> nodes;
    std::string trailing;
  };
  std::vector<Elem> elems;
  std::string opener_comment;
  std::vector<std::string> closing;
  Elem cur;
  std::vector<const Token*> pending;  // comments after cur's last node, not yet placed
  bool any_comment = false;
  auto settle = [&](bool at_end) {
    // cur is complete: its first pending comment, if on cur's line, trails it; the rest go on.
    std::vector<std::string> rest;
    for (std::size_t k = 0; k < pending.size(); ++k) {
      if (k == 0 && !pending[k]->own_line()) cur.trailing = pending[k]->text;
      else rest.push_back(pending[k]->text);
    }
    pending.clear();
    elems.push_back(std::move(cur));
    cur = Elem{};
    if (at_end) closing = std::move(rest);
    else cur.leading = std::move(rest);
  };
  for (const Node& k : g.kids) {
    if (k.tok.comment()) {
      any_comment = true;
      if (!cur.nodes.empty()) {
        pending.push_back(&k.tok);
      } else if (!k.tok.own_line() && cur.leading.empty() && !elems.empty() && elems.back().trailing.empty()) {
        elems.back().trailing = k.tok.text;
      } else if (!k.tok.own_line() && cur.leading.empty() && elems.empty() && opener_comment.empty()) {
        opener_comment = k.tok.text;
      } else {
        cur.leading.push_back(k.tok.text);
      }
    } else if (k.tok.is(",")) {
      settle(false);
    } else {
      // A comment inside an element (after `key =`) stays there.
      for (const Token* p : pending) cur.nodes.push_back(Node{*p, false, "", {}});
      pending.clear();
      cur.nodes.push_back(k);
    }
  }
  if (!cur.nodes.empty()) settle(true);
  else for (auto& c : cur.leading) closing.push_back(std::move(c));

  // A broken list of plain numbers and ranges (warp numbers, coordinates) is filled: as many
  // a line as fit, rather than one a line.
  const bool numbers = !any_comment && std::all_of(elems.begin(), elems.end(), [](const Elem& e) {
    return !e.nodes.empty() && std::all_of(e.nodes.begin(), e.nodes.end(), [](const Node& n) {
      return n.tok.kind == Token::Kind::number || n.tok.is("..");
    });
  });
  Doc body;
  body.kind = Doc::Kind::nest;
  for (std::size_t e = 0; e < elems.size(); ++e) {
    body.kids.push_back(line(e == 0 ? "" : " "));
    if (numbers && e > 0) {
      std::string next;
      for (const Node& n : elems[e].nodes) next += n.tok.text;
      body.kids.back().fill = static_cast<int>(next.size()) + (e + 1 < elems.size() ? 1 : 0);
    }
    for (const auto& c : elems[e].leading) {
      body.kids.push_back(text(c));
      body.kids.push_back(line(""));
    }
    append_run(body.kids, elems[e].nodes, true);
    if (e + 1 < elems.size()) body.kids.push_back(text(","));
    if (!elems[e].trailing.empty()) body.kids.push_back(text(trailing(elems[e].trailing), true));
  }
  for (const auto& c : closing) {
    body.kids.push_back(line(""));
    body.kids.push_back(text(c));
  }
  Doc d;
  d.kind = Doc::Kind::group;
  d.must_break = any_comment;
  d.kids.push_back(text(g.tok.text));
  if (!opener_comment.empty()) d.kids.push_back(text(trailing(opener_comment), true));
  if (!elems.empty() || !closing.empty()) {
    d.kids.push_back(std::move(body));
    d.kids.push_back(line(""));
  }
  d.kids.push_back(text(g.close));
  return d;
}

// A broken group breaks the groups around it.
bool propagate_breaks(Doc& d) {
  bool any = d.must_break;
  for (Doc& k : d.kids) any = propagate_breaks(k) || any;
  if (d.kind == Doc::Kind::group) d.must_break = any;
  return any;
}

class Printer {
public:
  // Prints `d` starting at column `indent` (the caller has written the indent).
  std::string print(const Doc& d, int indent) {
    col_ = indent;
    stack_.push_back({indent, true, &d});
    while (!stack_.empty()) {
      const Cmd c = stack_.back();
      stack_.pop_back();
      const Doc& x = *c.doc;
      switch (x.kind) {
        case Doc::Kind::text:
          out_ += x.text;
          col_ += static_cast<int>(x.text.size());
          break;
        case Doc::Kind::line:
          if (c.broken && x.fill >= 0 && col_ + 1 + x.fill <= kFormatWidth) {
            out_ += ' ';
            ++col_;
          } else if (c.broken) {
            out_ += '\n';
            out_.append(static_cast<std::size_t>(c.indent), ' ');
            col_ = c.indent;
          } else {
            out_ += x.text;
            col_ += static_cast<int>(x.text.size());
          }
          break;
        case Doc::Kind::nest:
        case Doc::Kind::group: {
          const int in = x.kind == Doc::Kind::nest ? c.indent + 2 : c.indent;
          bool broken = c.broken;
          if (x.kind == Doc::Kind::group) broken = x.must_break || !fits(x, kFormatWidth - col_);
          for (auto k = x.kids.rbegin(); k != x.kids.rend(); ++k) stack_.push_back({in, broken, &*k});
          break;
        }
      }
    }
    return out_;
  }

private:
  struct Cmd {
    int indent;
    bool broken;
    const Doc* doc;
  };

  // Whether `g` printed flat, and what follows it up to the next line break, fit in `room`.
  bool fits(const Doc& g, int room) const {
    std::vector<std::pair<bool, const Doc*>> work{{false, &g}};
    std::size_t rest = stack_.size();
    while (room >= 0) {
      if (work.empty()) {
        if (rest == 0) return true;
        --rest;
        work.push_back({stack_[rest].broken, stack_[rest].doc});
      }
      const auto [broken, d] = work.back();
      work.pop_back();
      switch (d->kind) {
        case Doc::Kind::text:
          if (!d->comment) room -= static_cast<int>(d->text.size());
          break;
        case Doc::Kind::line:
          if (broken) return true;
          room -= static_cast<int>(d->text.size());
          break;
        case Doc::Kind::nest:
        case Doc::Kind::group: {
          const bool b = d->kind == Doc::Kind::group ? d->must_break : broken;
          for (auto k = d->kids.rbegin(); k != d->kids.rend(); ++k) work.push_back({b, &*k});
          break;
        }
      }
    }
    return false;
  }

  std::vector<Cmd> stack_;
  std::string out_;
  int col_ = 0;
};

// ---- lines --------------------------------------------------------------------------
struct OutLine {
  std::string code;  // with its indent; "" for a blank line
  std::string comment;
  bool aligned = false;  // one-line statement or declaration: its comment lines up with its neighbours'
};

class Layout {
public:
  void items(const std::vector<Item>& items, int indent, bool top) {
    for (std::size_t k = 0; k < items.size(); ++k) {
      const Item& it = items[k];
      if (k > 0 && blank_before(items, k, top)) lines_.push_back({});
      if (it.is_comment) {
        lines_.push_back({pad(indent) + it.head_comment, "", false});
        continue;
      }
      // The head itself never breaks (a new line ends a statement); only its bracket groups do.
      Doc head;
      head.kind = Doc::Kind::group;
      append_run(head.kids, it.head, false);
      propagate_breaks(head);
      head.must_break = true;
      std::string code = pad(indent) + Printer().print(head, indent);
      const bool empty_block = it.block.empty() && it.head_comment.empty() && it.close_comment.empty();
      if (it.has_block) code += empty_block ? " {}" : " {";
      std::size_t from = 0;
      for (std::size_t nl; (nl = code.find('\n', from)) != std::string::npos; from = nl + 1)
        lines_.push_back({code.substr(from, nl - from), "", false});
      lines_.push_back({code.substr(from), it.head_comment, from == 0 && !it.has_block});
      if (it.has_block && !empty_block) {
        this->items(it.block, indent + 2, false);
        lines_.push_back({pad(indent) + "}", it.close_comment, false});
      }
    }
  }

  std::string text() const {
    std::string out;
    std::size_t k = 0;
    while (k < lines_.size()) {
      // A run: lines whose comments line up (one-line statements side by side).
      std::size_t end = k + 1;
      if (lines_[k].aligned)
        while (end < lines_.size() && lines_[end].aligned) ++end;
      std::size_t column = 0;
      for (std::size_t j = k; j < end; ++j)
        if (!lines_[j].comment.empty()) column = std::max(column, lines_[j].code.size());
      for (std::size_t j = k; j < end; ++j) {
        std::string l = lines_[j].code;
        if (!lines_[j].comment.empty()) {
          if (!l.empty()) l += std::string(column - l.size() + 2, ' ');
          l += lines_[j].comment;
        }
        out += l + "\n";
      }
      k = end;
    }
    return out;
  }

private:
  static std::string pad(int n) { return std::string(static_cast<std::size_t>(n), ' '); }

  static bool block_decl(const Item& it) { return !it.is_comment && it.has_block; }

  // At the top level a declaration with a block is set apart by blank lines, together with
  // the comment lines right above it; elsewhere one blank line is kept where one or more were.
  static bool blank_before(const std::vector<Item>& items, std::size_t k, bool top) {
    if (items[k].blank_before) return true;
    if (!top) return false;
    if (block_decl(items[k - 1])) return true;
    if (items[k - 1].is_comment) return false;  // a comment right above belongs to what follows it
    std::size_t j = k;
    while (j < items.size() && items[j].is_comment) ++j;
    for (std::size_t c = k + 1; c <= j && c < items.size(); ++c)
      if (items[c].blank_before) return false;
    return j < items.size() && block_decl(items[j]);
  }

  std::vector<OutLine> lines_;
};

// ---- the syntax tree as text ------------------------------------------------------------
void value_text(std::string& out, const ast::Value& v) {
  using K = ast::Value::Kind;
  switch (v.kind) {
    case K::number: out += fmt::format("number({}", v.text); break;
    case K::string: out += fmt::format("string(\"{}\"", v.text); break;
    case K::name: out += fmt::format("name({}", v.text); break;
    case K::list: out += "list("; break;
    case K::call: out += fmt::format("call({}", v.text); break;
    case K::pair: out += "pair("; break;
  }
  if (!v.unit.empty()) out += fmt::format(" unit={}", v.unit);
  for (const auto& i : v.items) {
    out += " ";
    value_text(out, i);
  }
  for (const auto& a : v.args) {
    out += fmt::format(" {}=", a.key);
    value_text(out, a.value);
  }
  out += ")";
}

void select_text(std::string& out, const std::vector<ast::SelectItem>& items) {
  for (const auto& s : items) out += fmt::format(" {}..{}{}", s.first, s.last, s.too_large.empty() ? "" : "!" + s.too_large);
}

int comment_count(const std::vector<Token>& toks) {
  return static_cast<int>(std::count_if(toks.begin(), toks.end(), [](const Token& t) { return t.comment(); }));
}

}  // namespace

std::string syntax_tree_text(const ast::File& file) {
  std::string out;
  for (const auto& d : file.decls) {
    out += fmt::format("decl {} {} \"{}\" base={} body={}\n", static_cast<int>(d.kind), d.keyword, d.name, d.base,
                       d.has_body);
    for (const auto& p : d.params) {
      out += fmt::format("  param {}: {}", p.name, p.type);
      if (p.has_default) {
        out += " = ";
        value_text(out, p.fallback);
      }
      out += "\n";
    }
    for (const auto& s : d.body) {
      out += fmt::format("  stmt {} {} ", static_cast<int>(s.kind), s.key);
      value_text(out, s.value);
      out += fmt::format(" every={}{} from={}", s.selector.every, s.selector.every_too_large, s.selector.from);
      select_text(out, s.selector.items);
      out += " rows";
      select_text(out, s.rows);
      out += fmt::format(" boundary={} to=", s.to_boundary);
      value_text(out, s.to);
      out += "\n";
    }
  }
  return out;
}

std::string format_recipe(const diag::SourcePtr& src) {
  diag::Diagnostics diags;
  const ast::File before = parse(src, diags);
  if (diags.has_errors()) throw diag::UserError(diags);

  const std::vector<Token> toks = tokenize(src->text());
  Layout layout;
  layout.items(Reader(toks).items(false), 0, true);
  std::string out = layout.text();

  // The layout must mean what the file meant: same tree, every comment still there.
  diag::Diagnostics again;
  const auto formatted = std::make_shared<const diag::SourceFile>(src->path(), out);
  const ast::File after = parse(formatted, again);
  if (again.has_errors() || syntax_tree_text(after) != syntax_tree_text(before) ||
      comment_count(tokenize(out)) != comment_count(toks))
    throw diag::InternalError(fmt::format("formatting {} changed what it means (a bug in weave fmt){}", src->path(),
                                          again.has_errors() ? ":\n" + again.str() : ""));
  return out;
}

}  // namespace weave::lang
