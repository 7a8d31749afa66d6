// The parser: grammar actions (each calls the SyntaxBuilder), error messages per must<> target, and recovery.
#include "weave/lang/parse.hpp"

#include <map>
#include <mutex>

#include <string_view>
#include <type_traits>

#include <fmt/core.h>
#include <tao/pegtl.hpp>

#include "diag_names.hpp"
#include "builder.hpp"
#include "weave/diag/suggest.hpp"
#include "weave/lang/grammar.hpp"

namespace weave::lang {
namespace {

namespace pegtl = tao::pegtl;
namespace g = grammar;
using Kind = ast::Decl::Kind;

template <typename Input>
ast::Pos pos_of(const Input& in) {
  const auto p = in.position();
  return {static_cast<int>(p.line), static_cast<int>(p.column)};
}

// ---- actions: one line each, forwarding to the builder -------------------------
template <typename Rule>
struct action : pegtl::nothing<Rule> {};

#define WEAVE_ACTION(RULE, CALL)                                          \
  template <>                                                             \
  struct action<g::RULE> {                                                \
    template <typename Input>                                             \
    static void apply(const Input& in, SyntaxBuilder& b) {                \
      [[maybe_unused]] const auto pos = pos_of(in);                       \
      [[maybe_unused]] const std::string_view text(in.begin(), in.size()); \
      CALL;                                                               \
    }                                                                     \
  };

WEAVE_ACTION(number, b.number(text, pos))
WEAVE_ACTION(unit, b.unit(text, pos))
WEAVE_ACTION(string_literal, b.string(text, pos))
WEAVE_ACTION(name_value, b.name(text, pos))
WEAVE_ACTION(list_open, b.list_open(pos))
WEAVE_ACTION(list_element, b.list_element())
WEAVE_ACTION(next_list_element, b.list_element())
WEAVE_ACTION(list_close, b.list_close())
WEAVE_ACTION(call_open, b.call_open(text, pos))
WEAVE_ACTION(arg_head, b.arg_key(text, pos))
WEAVE_ACTION(arg_value, b.arg_value())
WEAVE_ACTION(positional_arg, b.positional_arg())
WEAVE_ACTION(call_close, b.call_close())
WEAVE_ACTION(pair_second, b.pair())

WEAVE_ACTION(assign_key, b.begin_assign(text, pos))
WEAVE_ACTION(assigned_value, b.statement_value())
WEAVE_ACTION(assignment, b.end_statement())
WEAVE_ACTION(selector_open, b.begin_warp_select(pos))
WEAVE_ACTION(every_count, b.select_every(text, pos))
WEAVE_ACTION(every_origin, b.select_origin(text, pos))
WEAVE_ACTION(select_first, b.select_first(text, pos))
WEAVE_ACTION(range_end, b.select_last(text, pos))
WEAVE_ACTION(warp_select, b.end_statement())
WEAVE_ACTION(inlay_head, b.begin_inlay(pos))
WEAVE_ACTION(inlay_material, b.inlay_material(text, pos))
WEAVE_ACTION(inlay_stmt, b.end_statement())
WEAVE_ACTION(dart_head, b.begin_dart(pos))
WEAVE_ACTION(dart_point, b.dart_point())
WEAVE_ACTION(dart_boundary, b.dart_boundary())
WEAVE_ACTION(dart_to_point, b.dart_to_point())
WEAVE_ACTION(dart_stmt, b.end_statement())

WEAVE_ACTION(kw_import, b.begin_decl(Kind::import, text, pos))
WEAVE_ACTION(import_path, b.import_path(text, pos))
WEAVE_ACTION(import_decl, b.end_decl())
WEAVE_ACTION(kw_machine, b.begin_decl(Kind::machine, text, pos))
WEAVE_ACTION(machine_name, b.decl_name(text, pos))
WEAVE_ACTION(machine_decl, b.end_decl())
WEAVE_ACTION(kw_material, b.begin_decl(Kind::material, text, pos))
WEAVE_ACTION(material_name, b.decl_name(text, pos))
WEAVE_ACTION(material_decl, b.end_decl())
WEAVE_ACTION(kw_piece, b.begin_decl(Kind::piece, text, pos))
WEAVE_ACTION(piece_name, b.decl_name(text, pos))
WEAVE_ACTION(piece_decl, b.end_decl())
WEAVE_ACTION(base_name, b.decl_base(text, pos))
WEAVE_ACTION(block_open, b.block_open(pos))
WEAVE_ACTION(builtin_kind, b.begin_decl(Kind::function, text, pos))
WEAVE_ACTION(builtin_name, b.decl_name(text, pos))
WEAVE_ACTION(param_name, b.param_name(text, pos))
WEAVE_ACTION(param_type, b.param_type(text, pos))
WEAVE_ACTION(param_value, b.param_default())
WEAVE_ACTION(builtin_decl, b.end_decl())

#undef WEAVE_ACTION

// ---- messages: one per must<> / raise<> target -----------------------------------
template <typename Rule>
inline constexpr const char* message = nullptr;

#define WEAVE_MESSAGE(RULE, TEXT) \
  template <>                     \
  inline constexpr const char* message<g::RULE> = TEXT;

WEAVE_MESSAGE(string_tail, "unterminated string: close it with `\"` on the same line")
WEAVE_MESSAGE(next_list_element, "expected a value after `,`")
WEAVE_MESSAGE(list_close, "expected `,` or `]` to continue or close the list")
WEAVE_MESSAGE(arg_value, "expected a value after `=`")
WEAVE_MESSAGE(next_argument, "expected an argument after `,`")
WEAVE_MESSAGE(call_close, "expected `,` or `)` to continue or close the argument list")
WEAVE_MESSAGE(pair_second, "expected a value after `by` (e.g. `2 mm by 1 mm`)")
WEAVE_MESSAGE(end_of_statement, "unexpected text after the statement: put one statement per line")
WEAVE_MESSAGE(assign_equals, "expected `=` after the key (write `key = value`)")
WEAVE_MESSAGE(assigned_value, "expected a value after `=`")
WEAVE_MESSAGE(range_end, "expected a number after `..` (a range is written `10..20`)")
WEAVE_MESSAGE(next_select_item, "expected a number or a range after `,`")
WEAVE_MESSAGE(every_count, "expected a count after `every` (e.g. `every 7 from center`)")
WEAVE_MESSAGE(every_from, "expected `from` after the count (e.g. `every 7 from center`)")
WEAVE_MESSAGE(every_origin, "expected `center`, `left` or `right` after `from`")
WEAVE_MESSAGE(selector_body, "expected warp numbers (`3, 5, 10..20`) or `every K from center` inside `warp[...]`")
WEAVE_MESSAGE(selector_close, "expected `,` or `]` to close the warp selector")
WEAVE_MESSAGE(inlay_material, "expected the in-lay material after `inlay` (e.g. `inlay optical_fibre after rows 40, 80`)")
WEAVE_MESSAGE(inlay_after, "expected `after rows ...` after the in-lay material")
WEAVE_MESSAGE(inlay_rows, "expected `rows` after `after` (e.g. `after rows 40, 80`)")
WEAVE_MESSAGE(row_list, "expected row numbers after `rows` (e.g. `40, 80` or `10..20`)")
WEAVE_MESSAGE(dart_from, "expected `from` after `dart` (e.g. `dart from [10, 20, 30] to boundary`)")
WEAVE_MESSAGE(dart_point, "expected the dart's start point after `from` (e.g. `[10, 20, 30]`)")
WEAVE_MESSAGE(dart_to, "expected `to boundary` or `to [x, y, z]` after the dart's start point")
WEAVE_MESSAGE(dart_target, "expected `boundary` or an end point after `to`")
WEAVE_MESSAGE(bad_statement, "expected a statement (`key = value`, `warp[...] = material`, `inlay ...` or `dart ...`)")
WEAVE_MESSAGE(block_close, "expected `}`")
WEAVE_MESSAGE(machine_body, "expected `{` after the base machine: a derived machine needs a body")
WEAVE_MESSAGE(material_body, "expected `{` to start the material's body (e.g. `material red : cotton { color = \"#c0392b\" }`)")
WEAVE_MESSAGE(piece_body, "expected `{` to start the piece's body")
WEAVE_MESSAGE(import_path, "expected a quoted module or file after `import` (e.g. `import \"materials\"`)")
WEAVE_MESSAGE(base_name, "expected the name of the base after `:`")
WEAVE_MESSAGE(machine_name, "expected a machine name after `machine`")
WEAVE_MESSAGE(material_name, "expected a material name after `material`")
WEAVE_MESSAGE(piece_name, "expected a piece name after `piece`")
WEAVE_MESSAGE(builtin_kind, "expected `surface` or `source` after `builtin`")
WEAVE_MESSAGE(builtin_name, "expected the built-in's name")
WEAVE_MESSAGE(params_open, "expected `(` to start the parameter list")
WEAVE_MESSAGE(params_close, "expected `,` or `)` to continue or close the parameter list")
WEAVE_MESSAGE(param_colon, "expected `:` and a type after the parameter name (e.g. `radius: length`)")
WEAVE_MESSAGE(param_type, "expected the parameter's type (length, angle, number, direction, position, positions, string, unit)")
WEAVE_MESSAGE(param_value, "expected a default value after `=`")
WEAVE_MESSAGE(next_param, "expected a parameter after `,`")
WEAVE_MESSAGE(unknown_declaration, "expected `import`, `machine`, `material` or `piece`")

#undef WEAVE_MESSAGE

const char* const kTopKeywords[] = {"import", "machine", "material", "piece", "builtin"};

std::string_view word_at(const char* p, const char* end) {
  const char* q = p;
  while (q < end && (std::isalnum(static_cast<unsigned char>(*q)) || *q == '_')) ++q;
  return {p, static_cast<std::size_t>(q - p)};
}

// True when the line starting at `p` begins (after blanks) with a top-level keyword.
bool declaration_line(const char* p, const char* end) {
  while (p < end && (*p == ' ' || *p == '\t')) ++p;
  auto w = word_at(p, end);
  for (const char* k : kTopKeywords)
    if (w == k) return true;
  return false;
}

// True when the line starting at `p` looks like the start of a statement or the end of a
// block: `}`, `name =`, `warp[`, `inlay `, `dart `, or a declaration.
bool statement_line(const char* p, const char* end) {
  while (p < end && (*p == ' ' || *p == '\t')) ++p;
  if (p < end && *p == '}') return true;
  if (declaration_line(p, end)) return true;
  auto w = word_at(p, end);
  if (w.empty() || std::isdigit(static_cast<unsigned char>(w[0]))) return false;
  if (w == "inlay" || w == "dart") return true;
  const char* q = p + w.size();
  while (q < end && (*q == ' ' || *q == '\t')) ++q;
  return q < end && (*q == '=' || (w == "warp" && *q == '['));
}

// Where to resume after an error at `error` in the statement that starts at `start`:
// the end of the statement's last line. A statement runs on over new lines while a
// bracket is open, unless the next line plainly starts another statement (so that an
// unclosed `[` does not swallow the rest of the block). Never past a `}` on the error's
// line, which belongs to the block.
std::size_t statement_end(const char* base, std::size_t size, std::size_t start, std::size_t error) {
  int depth = 0;
  std::size_t i = start;
  for (; i < size; ++i) {
    const char c = base[i];
    if (c == '"') {
      while (i + 1 < size && base[i + 1] != '"' && base[i + 1] != '\n') ++i;
      if (i + 1 < size && base[i + 1] == '"') ++i;
    } else if (c == '#') {
      while (i + 1 < size && base[i + 1] != '\n') ++i;
    } else if (c == '(' || c == '[') {
      ++depth;
    } else if (c == ')' || c == ']') {
      depth = std::max(0, depth - 1);
    } else if (c == '}' && i >= error && depth == 0) {
      return i;
    } else if (c == '\n' && i >= error) {
      if (depth == 0 || statement_line(base + i + 1, base + size)) return i;
    }
  }
  return size;
}

template <typename Rule>
inline constexpr bool recovery_point = std::is_same_v<Rule, g::statement> || std::is_same_v<Rule, g::declaration>;

// ---- the errors control: messages, action errors re-raised at their position, recovery --
template <typename Rule>
struct errors : pegtl::normal<Rule> {
  template <typename Input>
  [[noreturn]] static void raise(const Input& in, SyntaxBuilder& b) {
    static_assert(message<Rule> != nullptr, "every must<> target needs its own message");
    auto p = in.position();
    if constexpr (std::is_same_v<Rule, g::string_tail>) {
      // Point at the opening quote: the last `"` before here (a string holds no `"` or new line).
      std::size_t back = 1;
      while (back < p.column && in.current()[-static_cast<std::ptrdiff_t>(back)] != '"') ++back;
      throw pegtl::parse_error(message<Rule>, pegtl::position(p.byte - back, p.line, p.column - back, p.source));
    } else if constexpr (std::is_same_v<Rule, g::block_close>) {
      const ast::Pos open = b.open_block();
      const bool at_end = in.empty();
      b.note_next_error(open, "the block opens here");
      throw pegtl::parse_error(
          fmt::format("{}: the `{{` of {} at line {} is never closed", at_end ? "missing `}` at the end of the file"
                                                                             : "expected `}` before this declaration",
                      b.open_block_what(), open.line),
          in);
    } else if constexpr (std::is_same_v<Rule, g::unknown_declaration>) {
      auto w = word_at(in.current(), in.end());
      std::string msg = message<Rule>;
      const char* after = in.current() + w.size();
      if (after < in.end() && static_cast<unsigned char>(*after) >= 0x80) {
        msg = "unexpected non-ASCII text: names and keywords are made of ASCII letters, digits and `_`";
      } else if (!w.empty()) {
        static const std::vector<std::string> words(std::begin(kTopKeywords), std::end(kTopKeywords) - 1);
        msg = fmt::format("unknown declaration `{}`: {}", w, msg);
        if (auto s = did_you_mean(std::string(w), words); !s.empty()) msg += fmt::format("; did you mean `{}`?", s);
      } else if (!in.empty() && (static_cast<unsigned char>(in.peek_char()) < 0x20 || in.peek_char() == 0x7f)) {
        msg = "unexpected control byte: this does not look like a text recipe";
      } else if (!in.empty() && static_cast<unsigned char>(in.peek_char()) >= 0x80) {
        msg = "unexpected non-ASCII byte: names and keywords are ASCII (this may not be a text recipe)";
      }
      throw pegtl::parse_error(msg, in);
    } else if constexpr (std::is_same_v<Rule, g::end_of_statement>) {
      // The usual slips after a value: `2 mm x 1.04 mm` or `2 mm * 1.04 mm` for a stitch.
      std::string msg = message<Rule>;
      const char* at = in.current();
      const bool times = !in.empty() && (*at == '*' || ((*at == 'x' || *at == 'X') && at + 1 < in.end() &&
                                                        (at[1] == ' ' || at[1] == '\t' || (at[1] >= '0' && at[1] <= '9'))));
      if (times) msg = fmt::format("unexpected `{}` after the value: a stitch is written `2 mm by 1.04 mm` (width by height)", *at);
      throw pegtl::parse_error(msg, in);
    } else {
      throw pegtl::parse_error(message<Rule>, in);
    }
  }

  template <template <typename...> class Action, typename Iterator, typename Input, typename... States>
  static auto apply(const Iterator& begin, const Input& in, States&&... st)
      -> decltype(Action<Rule>::apply(std::declval<const typename Input::action_t&>(), st...)) {
    const typename Input::action_t action_input(begin, in);
    try {
      return Action<Rule>::apply(action_input, st...);
    } catch (const BuildError& e) {
      throw pegtl::parse_error(e.what(), action_input.position());
    }
  }

  template <pegtl::apply_mode A, pegtl::rewind_mode M, template <typename...> class Action,
            template <typename...> class Control, typename Input>
  [[nodiscard]] static bool match(Input& in, SyntaxBuilder& b) {
    if constexpr (recovery_point<Rule>) {
      const std::size_t start = in.byte();
      try {
        return pegtl::normal<Rule>::template match<A, M, Action, Control>(in, b);
      } catch (const pegtl::parse_error& e) {
        const auto& p = e.positions().front();
        constexpr bool whole = std::is_same_v<Rule, g::declaration>;
        b.syntax_error(static_cast<int>(p.line), static_cast<int>(p.column), std::string(e.message()), whole);
        skip(in, start, p.byte, whole);
        return true;
      }
    } else {
      return pegtl::normal<Rule>::template match<A, M, Action, Control>(in, b);
    }
  }

  // Moves `in` past the broken construct: a statement to the end of the line with the
  // error (leaving a `}` for the block), a declaration to the next line that starts one.
  template <typename Input>
  static void skip(Input& in, std::size_t start, std::size_t error_byte, bool declaration) {
    const char* base = in.current() - in.byte();
    const char* end = in.end();
    const std::size_t size = static_cast<std::size_t>(end - base);
    std::size_t target = std::min(std::max(error_byte, in.byte()), size);
    if (!declaration) {
      target = statement_end(base, size, start, target);
    } else {
      auto line_start = [&](std::size_t q) {
        while (q > 0 && base[q - 1] != '\n') --q;
        return q;
      };
      std::size_t q = line_start(target);
      if (!(q > start && declaration_line(base + q, end) && q <= target && [&] {
            for (std::size_t i = q; i < target; ++i)
              if (base[i] != ' ' && base[i] != '\t') return false;
            return true;
          }())) {
        q = target;
        for (;;) {
          while (q < size && base[q] != '\n') ++q;
          if (q >= size) break;
          ++q;
          if (declaration_line(base + q, end)) break;
        }
      }
      target = std::min(q, size);
    }
    if (target <= start && start < size) target = start + 1;  // always make progress
    if (target > in.byte()) in.bump(target - in.byte());
  }
};

}  // namespace

ast::File parse(const SourcePtr& src, Diagnostics& diags) {
  SyntaxBuilder builder(src, diags);
  pegtl::memory_input<> in(src->text().data(), src->text().size(), src->path());
  try {
    pegtl::parse<g::file, action, errors>(in, builder);
  } catch (const pegtl::parse_error& e) {
    const auto& p = e.positions().front();
    diags.error(*src, static_cast<int>(p.line), static_cast<int>(p.column), std::string(e.message()));
  }
  return builder.take();
}

std::shared_ptr<const ast::File> parse_shared(const SourcePtr& src, Diagnostics& diags, bool reuse) {
  struct Entry {
    std::string text;
    std::shared_ptr<const ast::File> file;
  };
  static std::mutex mutex;
  static std::map<std::string, Entry> cache;
  if (reuse) {
    const std::lock_guard<std::mutex> lock(mutex);
    if (auto it = cache.find(src->path()); it != cache.end() && it->second.text == src->text()) return it->second.file;
  }
  const std::size_t before = diags.items().size();
  auto file = std::make_shared<const ast::File>(parse(src, diags));
  if (reuse && diags.items().size() == before) {
    const std::lock_guard<std::mutex> lock(mutex);
    if (cache.size() >= 64) cache.clear();
    cache[src->path()] = Entry{src->text(), file};
  }
  return file;
}

}  // namespace weave::lang
