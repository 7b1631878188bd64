// The arm7 world's difficulty flags, shared by `hpn generate` and `hpn demo`: a whole-world
// preset, the habit preset over it, each knob over both, whatever their order on the line.
#ifndef HPN_SRC_CLI_WORLD_FLAGS_H_
#define HPN_SRC_CLI_WORLD_FLAGS_H_

#include <string>

#include "flags.h"
#include "hpn/internal/check.h"
#include "hpn/models/arm7_world.h"

namespace hpn::cli {

struct Arm7WorldFlags {
  std::string preset = "default", habit_preset;
  double habit_spread = 0.0, action_noise_scale = 0.0, process_noise = 0.0, state_noise = 0.0;

  void Add(Flags& flags) {
    flags
        .Add("preset", &preset,
             "arm7: default, or droid-like (subtle habits, process and sensor noise: a shuffle ratio near real "
             "data's ~10-15x)",
             "arm7 preset")
        .Optional("habit-preset", &habit_preset,
                  "arm7: distinct (every habit attribute over its whole range; the default's) or subtle (operators "
                  "drawn close together, identification near real teleoperators')",
                  "habit preset")
        .Optional("habit-spread", &habit_spread,
                  "arm7: fraction of each habit attribute's range the operators share, in [0, 1] (distinct 1, "
                  "subtle " + internal::FormatValue(models::kSubtleHabitSpread) + ")",
                  "habit_spread")
        .Optional("action-noise-scale", &action_noise_scale,
                  "arm7: multiplies every operator's action noise (distinct 1, subtle " +
                      internal::FormatValue(models::kSubtleActionNoiseScale) + ")",
                  "action_noise_scale")
        .Optional("process-noise", &process_noise, "arm7: std of the noise on z' per step, rad (default 1e-3)",
                  "process_noise")
        .Optional("state-noise", &state_noise, "arm7: sensor noise on the recorded z and z', rad (default 0)",
                  "state_noise");
  }

  bool AnyGiven(const Flags& flags) const {
    for (const char* flag : kNames) {
      if (flags.Given(flag) && !flags.Defaulted(flag)) return true;
    }
    return false;
  }

  // The preset with the given flags over it, keeping the sizes already in *o.
  void Apply(const Flags& flags, models::Arm7Options* o) const {
    flags.Check([&] {
      models::Arm7Difficulty d;
      d.preset = models::ParseArm7Preset(preset);
      if (flags.Given("habit-preset")) d.habit_preset = models::ParseHabitPreset(habit_preset);
      if (flags.Given("habit-spread")) d.habit_spread = habit_spread;
      if (flags.Given("action-noise-scale")) d.action_noise_scale = action_noise_scale;
      if (flags.Given("process-noise")) d.process_noise = process_noise;
      if (flags.Given("state-noise")) d.state_noise = state_noise;
      d.ApplyTo(*o);
    });
  }

  static constexpr const char* kNames[] = {"preset",       "habit-preset",  "habit-spread",
                                           "action-noise-scale", "process-noise", "state-noise"};
};

}  // namespace hpn::cli

#endif  // HPN_SRC_CLI_WORLD_FLAGS_H_
