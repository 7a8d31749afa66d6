// MachineState <-> JSON, for the simulator's --state file and for reports.
#include "weave/hal/state.hpp"

#include <nlohmann/json.hpp>

#include <fmt/core.h>

#include "weave/diag/crc32.hpp"
#include "weave/diag/diagnostics.hpp"
#include "weave/diag/file_text.hpp"
#include "weave/diag/numbers.hpp"

namespace weave::hal {

MachineState MachineState::power_up(int warps) {
  MachineState s;
  s.warps = warps;
  const auto n = static_cast<std::size_t>(warps);
  s.solenoids.assign(n, 0);
  s.lifted.assign(n, 0);
  s.paid_out_mm.assign(n, 0.0);
  return s;
}

namespace {

Platform platform_from(const std::string& v) {
  if (v == "up") return Platform::up;
  if (v == "down") return Platform::down;
  throw std::invalid_argument("platform must be up or down");
}
ReedPos reed_from(const std::string& v) {
  for (auto p : {ReedPos::near_heddle, ReedPos::middle, ReedPos::under_clamp})
    if (name(p) == v) return p;
  throw std::invalid_argument("reed must be near-heddle, middle or under-clamp");
}
Side side_from(const std::string& v) {
  if (v == "left") return Side::left;
  if (v == "right") return Side::right;
  throw std::invalid_argument("shuttle must be left or right");
}
WarpBits bits_from(const std::string& v, int warps) {
  if (static_cast<int>(v.size()) != warps) throw std::invalid_argument("bit string length differs from warps");
  WarpBits b;
  for (char c : v) {
    if (c != '0' && c != '1') throw std::invalid_argument("bit strings hold only 0 and 1");
    b.push_back(c == '1' ? 1 : 0);
  }
  return b;
}

constexpr double kMaxLengthMm = 1e9;  ///< a kilometre of thread, and more
constexpr double kMaxClockS = 1e10;   ///< three centuries of machine time

/// The checksum of a state's JSON text without its `checksum` key.
std::string checksum_of(const nlohmann::ordered_json& body) {
  return fmt::format("crc32:{:08x}", diag::crc32(body.dump(1)));
}

}  // namespace

std::string to_json(const MachineState& s) {
  nlohmann::ordered_json j;
  j["format"] = "weave-machine-state-1";
  j["warps"] = s.warps;
  j["homed"] = s.homed;
  j["faulted"] = s.faulted;
  j["fault"] = s.fault;
  j["platform"] = std::string(name(s.platform));
  j["solenoids"] = bits_text(s.solenoids);
  j["lifted"] = bits_text(s.lifted);
  j["reed"] = std::string(name(s.reed));
  j["blade_holding"] = s.blade_holding;
  j["limiters_closed"] = s.limiters_closed;
  j["clamp_pressing"] = s.clamp_pressing;
  j["shuttle"] = std::string(name(s.shuttle));
  j["paid_out_mm"] = s.paid_out_mm;
  j["weft_mm"] = s.weft_mm;
  j["travels"] = s.travels;
  j["beatups"] = s.beatups;
  j["clock_s"] = s.clock_s;
  j["motions"] = s.motions;
  j["last_tag"] = {{"stmt", s.last.stmt}, {"motion", s.last.motion}};
  j["checksum"] = checksum_of(j);
  return j.dump(1) + "\n";
}

MachineState state_from_json(const std::string& text, const std::string& what) {
  // Ordered, so that the checksum is taken over the keys in the order they were written.
  using json = nlohmann::ordered_json;
  // Each key read by name, so that a problem names the key (never the JSON library's words).
  const auto field = [](const json& obj, const char* key, json::value_t type, const char* kind) -> const json& {
    const auto it = obj.find(key);
    if (it == obj.end()) throw std::invalid_argument(fmt::format("key `{}` is missing", key));
    const bool ok = type == json::value_t::number_float ? it->is_number()
                    : type == json::value_t::number_integer ? it->is_number_integer()
                    : type == json::value_t::number_unsigned ? it->is_number_unsigned()
                                                             : it->type() == type;
    if (!ok) throw std::invalid_argument(fmt::format("key `{}` must be {}", key, kind));
    return *it;
  };
  const auto str = [&](const json& o, const char* k) { return field(o, k, json::value_t::string, "a string").get<std::string>(); };
  const auto flag = [&](const json& o, const char* k) { return field(o, k, json::value_t::boolean, "true or false").get<bool>(); };
  const auto real = [&](const json& o, const char* k, double lo, double hi, const char* unit) {
    const double v = field(o, k, json::value_t::number_float, "a number").get<double>();
    if (!(v >= lo && v <= hi))
      throw std::invalid_argument(fmt::format("key `{}` must be a number {}..{} {}, not {}", k, diag::number(lo),
                                              diag::number(hi), unit, diag::number(v)));
    return v;
  };
  const auto integer = [&](const json& o, const char* k, long long lo, long long hi) {
    const json& v = field(o, k, json::value_t::number_integer, "an integer");
    const long long n = v.is_number_unsigned() && v.get<unsigned long long>() > static_cast<unsigned long long>(hi) ? hi + 1 : v.get<long long>();
    if (n < lo || n > hi) throw std::invalid_argument(fmt::format("key `{}` must be an integer {}..{}", k, lo, hi));
    return n;
  };
  try {
    json j;
    try {
      j = json::parse(text);
    } catch (const json::parse_error& e) {
      throw std::invalid_argument(diag::json_syntax_problem(text, e.byte));
    } catch (const json::out_of_range&) {  // a number beyond double (found by fuzz.state)
      throw std::invalid_argument("it holds a number too large for a machine state");
    }
    if (!j.is_object()) throw std::invalid_argument("it must be a JSON object");
    if (str(j, "format") != "weave-machine-state-1")
      throw std::invalid_argument("unknown format (expected weave-machine-state-1)");
    MachineState s;
    s.warps = static_cast<int>(integer(j, "warps", 1, 100000));
    s.homed = flag(j, "homed");
    s.faulted = flag(j, "faulted");
    s.fault = str(j, "fault");
    s.platform = platform_from(str(j, "platform"));
    s.solenoids = bits_from(str(j, "solenoids"), s.warps);
    s.lifted = bits_from(str(j, "lifted"), s.warps);
    s.reed = reed_from(str(j, "reed"));
    s.blade_holding = flag(j, "blade_holding");
    s.limiters_closed = flag(j, "limiters_closed");
    s.clamp_pressing = flag(j, "clamp_pressing");
    s.shuttle = side_from(str(j, "shuttle"));
    const json& paid = field(j, "paid_out_mm", json::value_t::array, "an array of numbers");
    for (const json& v : paid) {
      if (!v.is_number()) throw std::invalid_argument("key `paid_out_mm` must be an array of numbers");
      const double mm = v.get<double>();
      // A beam cannot pull back more than it paid out.
      if (!(mm >= 0 && mm <= kMaxLengthMm))
        throw std::invalid_argument(fmt::format("key `paid_out_mm` entry {} (warp {}) must be a number 0..{} mm, not {}",
                                                s.paid_out_mm.size(), s.paid_out_mm.size() + 1,
                                                diag::number(kMaxLengthMm), diag::number(mm)));
      s.paid_out_mm.push_back(mm);
    }
    if (static_cast<int>(s.paid_out_mm.size()) != s.warps) throw std::invalid_argument("paid_out_mm needs one entry per warp");
    s.weft_mm = real(j, "weft_mm", 0, kMaxLengthMm, "mm");
    s.travels = static_cast<int>(integer(j, "travels", 0, 2147483647));
    s.beatups = static_cast<int>(integer(j, "beatups", 0, 2147483647));
    s.clock_s = real(j, "clock_s", 0, kMaxClockS, "s");
    s.motions = static_cast<std::uint64_t>(integer(j, "motions", 0, 9223372036854775807LL));
    const json& tag = field(j, "last_tag", json::value_t::object, "an object {\"stmt\": N, \"motion\": N}");
    s.last.stmt = integer(tag, "stmt", -1, 9223372036854775807LL);
    s.last.motion = static_cast<int>(integer(tag, "motion", -1, 2147483647));
    if ((s.last.stmt < 0) != (s.last.motion < 0))
      throw std::invalid_argument("key `last_tag` must have both `stmt` and `motion` -1 (no job motion) or both >= 0");
    // What the motions allow together: the shed is the energised hooks with the platform up,
    // none with it down; every travel and beat-up is a motion.
    for (std::size_t i = 0; i < s.lifted.size(); ++i)
      if (s.lifted[i] != (s.platform == Platform::up ? s.solenoids[i] : 0))
        throw std::invalid_argument(fmt::format(
            "key `lifted` must be {} with the platform {} (warp {} differs)",
            s.platform == Platform::up ? "the energised `solenoids`" : "all 0", name(s.platform), i + 1));
    if (static_cast<std::uint64_t>(s.travels) > s.motions || static_cast<std::uint64_t>(s.beatups) > s.motions)
      throw std::invalid_argument(fmt::format("keys `travels` ({}) and `beatups` ({}) cannot exceed `motions` ({})",
                                              s.travels, s.beatups, s.motions));
    // Last: a value in range that was changed by hand is caught by the checksum.
    const std::string sum = str(j, "checksum");
    json body = j;
    body.erase("checksum");
    if (sum != checksum_of(body))
      throw std::invalid_argument(fmt::format("key `checksum` ({}) does not match its contents ({}): the file was changed "
                                              "after weave wrote it",
                                              sum, checksum_of(body)));
    return s;
  } catch (const std::invalid_argument& e) {
    throw diag::UserError(what + ": not a valid machine state file: " + e.what() +
                          " (delete it to start from a powered-up machine)");
  }
}

}  // namespace weave::hal
