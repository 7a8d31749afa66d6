// The machine profile: geometry and the per-motion timing model (default: the paper's prototype, calibrated to Table 2).
#pragma once

#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace weave::hal {

/// Per-motion durations in seconds. The defaults make one row (B + C + D) take 60.9 s,
/// so the 138-row hemisphere weaves in ~140.8 min (Table 2: 140 min, cotton weft):
///   B  = platform down 4.0 + solenoids 0.5 + platform up 4.0          =  8.5 s
///   C  = release 1.5 s/mm x 2 mm stitch height                        =  3.0 s
///   D  = shuttle travel 24.4 (rod push, weft rotation, tightening)
///        + reed to middle 3.0 + limiters close 2.0 + blade hold 2.0
///        + clamp lift 2.0 + reed under clamp 4.0 + clamp press 2.0
///        + blade release 2.0 + limiters open 2.0 + reed back 6.0        = 49.4 s
///   (reed to near-heddle at the start of D is 0 s: it is already there)
/// plus once per job: reset 1 s, home 30 s, park 10 s.
struct Timings {
  double reset_s = 1.0;
  double home_s = 30.0;
  double park_s = 10.0;
  double platform_s = 4.0;          ///< each way
  double solenoids_s = 0.5;
  double beam_s_per_mm = 1.5;       ///< release or pull, all selected beams together
  double reed_to_middle_s = 3.0;
  double reed_under_clamp_s = 4.0;
  double reed_back_s = 6.0;         ///< to near the heddles, from either other stop
  double blade_s = 2.0;             ///< each way
  double limiters_s = 2.0;          ///< each way
  double clamp_s = 2.0;             ///< each way
  double shuttle_travel_s = 24.4;   ///< one side to the other, including weft tightening
  double inlay_s = 90.0;            ///< the operator lays in one in-lay thread (an @inlay pause)
};

/// The same machine in the seven phases a recipe's `machine` and the W-code's `@timing`
/// state, in ms: A (reset + home), B (platform down, solenoids, platform up), C per mm of
/// stitch height, D's shuttle travel, D's beat-up (reed, limiters, blade, clamp and back),
/// E (park), and one in-lay.
struct PhaseTimings {
  double init_ms = 0;
  double lift_ms = 0;
  double release_ms_per_mm = 0;
  double shuttle_ms = 0;
  double beat_ms = 0;
  double end_ms = 0;
  double inlay_ms = 0;
};

/// One number a JSON profile may set and its physical range (inclusive; `unit` empty = an
/// integer count). Profile::keys() is the table docs/runtime.md lists.
struct ProfileKey {
  std::string_view key;   ///< as written in the file: "warps", "timings_s.shuttle_travel"
  std::string_view unit;  ///< "mm", "s", "s per mm"; "" for a count
  double min = 0;
  double max = 0;
};

/// What the runtime and every backend need to know about the machine.
/// The one model of the machine: the recipe's machine (compile), the W-code's @machine and
/// @timing (check, run) and a --profile file are all read into this.
struct Profile {
  std::string name = "prototype";
  int warps = 100;                  ///< hooks = beams = maximal W-code width
  double stitch_width_mm = 2.0;     ///< reed pitch s_w (fixed by the reed)
  double stitch_height_mm = 2.0;    ///< s_h used when the job has no @stitch height_mm
  /// The stitch heights the machine weaves (the recipe machine's stitch_height_min/max, the
  /// same range `weave compile` checks); `@stitch height_mm=` outside it is refused by plan().
  double stitch_height_min_mm = 0.5;
  double stitch_height_max_mm = 4.0;
  Timings timings;

  /// The prototype of the paper (100 warps, 2 mm pitch, Table 2 timings).
  static Profile prototype() { return Profile{}; }
  /// Reads a JSON profile; missing keys keep the prototype's values, unknown keys and values
  /// outside their range (keys()) are refused. Throws diag::UserError naming the file, the
  /// key and the range.
  static Profile load(const std::string& path);

  /// Every number a profile file may set, with its range.
  static std::span<const ProfileKey> keys();
  /// This profile's timings as the seven phases (what `@timing` writes).
  PhaseTimings phases() const;
  /// The motion timings scaled phase by phase so that each phase takes what `p` says (the
  /// split of a phase between its motions is kept); phases() of the result is `p`.
  /// A phase given as 0 ms makes its motions take no time.
  void set_phases(const PhaseTimings& p);
  /// What one row asks of the machine, for estimate_s: whether its B changes the solenoids
  /// (a B like the row before's costs no solenoid time) and how many of its C lines release a
  /// beam (each pays `height_mm` of beam time; a row may repeat C, docs/wcode.md).
  struct Row {
    bool new_lift = true;
    int releases = 1;
  };
  /// Job time in seconds: A + each row's B + its C lines (`height_mm` of stitch height each) + D + `inlays`
  /// in-lays + E, paid motion by motion as the simulator pays them, so that the runtime's
  /// dry run of the same W-code reports the same time.
  double estimate_s(const std::vector<Row>& rows, int inlays, double height_mm) const;
};

}  // namespace weave::hal
