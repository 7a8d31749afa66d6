// Reading a W-code program into the exports' draft: picks, materials, in-lays; and material colours.
#include "weave/exports/draft.hpp"

#include <charconv>
#include <cctype>

#include "weave/diag/diagnostics.hpp"

namespace weave::exports {
namespace {

// Directive values were checked by the reader (decimal >= 0, whole numbers); anything else is a bug.
double number(const std::string& text) {
  double v = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  WEAVE_ASSERT(ec == std::errc() && end == text.data() + text.size(), "a checked directive value is a number: " + text);
  return v;
}

const std::string* value(const wcode::Directive& d, const std::string& key) {
  for (const auto& [k, v] : d.args)
    if (k == key) return &v;
  return nullptr;
}

}  // namespace

bool Pick::short_row() const {
  for (auto r : release)
    if (!r) return true;
  return false;
}

double Pick::shortness() const {
  int held = 0;
  for (auto r : release) held += !r;
  const int woven = stitches.value_or(static_cast<int>(release.size()) - held);
  return held + woven == 0 ? 0.0 : static_cast<double>(held) / (held + woven);
}

int Draft::releases(int warp) const {
  int n = 0;
  for (const Pick& p : picks) n += p.release[static_cast<std::size_t>(warp - 1)];
  return n;
}

wcode::WeavingMap Draft::weaving_map() const {
  wcode::WeavingMap w(pick_count(), warps);
  for (int i = 1; i <= pick_count(); ++i) {
    const Pick& p = pick(i);
    for (int j = 1; j <= warps; ++j) {
      const auto k = static_cast<std::size_t>(j - 1);
      w.set(i, j, !p.release[k] ? wcode::Weave::blue : p.lift[k] ? wcode::Weave::magenta : wcode::Weave::green);
      if (p.release[k] > 1) w.set_releases(i, j, p.release[k]);
    }
    w.set_shuttle(i, p.shuttle);
    w.set_stitches(i, p.stitches.value_or(0));
  }
  return w;
}

Draft draft_of(const wcode::Program& program, const std::string& fallback_piece) {
  Draft d;
  d.piece = fallback_piece;
  std::string weft;
  std::vector<std::string> pending_inlays;
  std::vector<std::pair<int, std::string>> warp_names;
  for (const wcode::RowView& row : wcode::rows_of(program)) {
    Pick p;
    p.lift = row.lift->bits;
    for (int n : row.release_counts()) p.release.push_back(static_cast<std::uint8_t>(n));
    p.shuttle = row.shuttle->direction;
    for (const wcode::Directive* dir : row.directives) {
      if (dir->name == "weft") {
        if (const auto* m = value(*dir, "material")) weft = *m;
      } else if (dir->name == "inlay") {
        if (const auto* m = value(*dir, "material")) {
          pending_inlays.push_back(*m);
          p.pauses_before.push_back("lay in " + *m);
        }
      } else if (dir->name == "pause") {
        const auto* m = value(*dir, "message");
        p.pauses_before.push_back(m ? *m : std::string("pause"));
      } else if (dir->name == "row") {
        if (const auto* s = value(*dir, "stitches")) p.stitches = static_cast<int>(number(*s));
        if (const auto* l = value(*dir, "length_mm")) p.length_mm = number(*l);
      } else if (dir->name == "warp") {
        const auto* i = value(*dir, "index");
        const auto* m = value(*dir, "material");
        if (i && m) warp_names.emplace_back(static_cast<int>(number(*i)), *m);
      }
    }
    // An @inlay stands before the row it precedes: it is laid in after the previous pick.
    if (!pending_inlays.empty()) {
      if (d.picks.empty())
        d.inlays_before_first = pending_inlays;
      else
        d.picks.back().inlays_after = pending_inlays;
      pending_inlays.clear();
    }
    p.weft = weft;
    d.picks.push_back(std::move(p));
  }
  WEAVE_ASSERT(!d.picks.empty(), "a valid program has at least one row");
  d.warps = static_cast<int>(d.picks.front().lift.size());

  // Job-level directives before A; @warp and @weft may stand there too.
  for (const auto& s : program.statements) {
    if (std::holds_alternative<wcode::Instruction>(s)) break;
    const auto* dir = std::get_if<wcode::Directive>(&s);
    if (!dir) continue;
    if (dir->name == "job") {
      if (const auto* v = value(*dir, "piece"); v && !v->empty()) d.piece = *v;
      if (const auto* v = value(*dir, "source")) d.source = *v;
    } else if (dir->name == "stitch") {
      if (const auto* v = value(*dir, "width_mm")) d.stitch_width_mm = number(*v);
      if (const auto* v = value(*dir, "height_mm")) d.stitch_height_mm = number(*v);
    } else if (dir->name == "machine") {
      if (const auto* v = value(*dir, "pitch_mm")) d.pitch_mm = number(*v);
    } else if (dir->name == "warp") {
      const auto* i = value(*dir, "index");
      const auto* m = value(*dir, "material");
      if (i && m) warp_names.emplace_back(static_cast<int>(number(*i)), *m);
    } else if (dir->name == "weft") {
      if (const auto* m = value(*dir, "material"))
        for (Pick& p : d.picks)
          if (p.weft.empty()) p.weft = *m;
    }
  }
  d.warp_materials.assign(static_cast<std::size_t>(d.warps), "");
  for (const auto& [i, m] : warp_names)
    if (i >= 1 && i <= d.warps) d.warp_materials[static_cast<std::size_t>(i - 1)] = m;  // the reader warned about others
  return d;
}

std::optional<wcode::Rgb> parse_hex_colour(const std::string& text) {
  if (text.size() != 7 || text[0] != '#') return std::nullopt;
  unsigned v[3] = {0, 0, 0};
  for (int c = 0; c < 3; ++c) {
    const char* b = text.data() + 1 + 2 * c;
    const auto [end, ec] = std::from_chars(b, b + 2, v[c], 16);
    if (ec != std::errc() || end != b + 2) return std::nullopt;
  }
  return wcode::Rgb{static_cast<std::uint8_t>(v[0]), static_cast<std::uint8_t>(v[1]), static_cast<std::uint8_t>(v[2])};
}

Material material_of(const Materials& table, const std::string& name) {
  if (auto it = table.find(name); it != table.end()) return it->second;
  Material m;
  if (name.empty()) return m;
  // FNV-1a of the name -> a mid-saturation colour, the same for the same name in every file.
  std::uint32_t h = 2166136261u;
  for (unsigned char c : name) h = (h ^ c) * 16777619u;
  m.colour = {static_cast<std::uint8_t>(80 + (h & 0x7f)), static_cast<std::uint8_t>(80 + ((h >> 8) & 0x7f)),
              static_cast<std::uint8_t>(80 + ((h >> 16) & 0x7f))};
  std::string lower;
  for (char c : name) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  m.stiff = lower.find("fibre") != std::string::npos || lower.find("fiber") != std::string::npos ||
            lower.find("wire") != std::string::npos;
  m.description = "not described in the W-code";
  return m;
}

}  // namespace weave::exports
