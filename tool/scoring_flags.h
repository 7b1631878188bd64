// The reverse-scoring flags shared by `hpn score`, `hpn demo` and the operator readouts:
// the rows of the library's scoring option table (hpn/studies/scoring_option_table.h),
// which Python's hpn.score reads as its keywords.
#ifndef HPN_TOOL_SCORING_FLAGS_H_
#define HPN_TOOL_SCORING_FLAGS_H_

#include <variant>

#include "flags.h"
#include "hpn/studies/scoring_option_table.h"

namespace hpn::cli {

// Binds every row `to` holds as a flag.
inline void AddScoringFlags(Flags& flags, const studies::ScoringTargets& to) {
  for (const studies::ScoringOption& o : studies::ScoringOptionTable()) {
    if (!o.In(to)) continue;
    std::visit([&](auto target) { flags.Add(o.name, target(to), o.help, o.field); }, o.target);
  }
}

// Parses the generators and the precision and validates everything; errors name the flag.
inline void ApplyScoringFlags(const Flags& flags, const studies::ScoringTargets& to) {
  flags.Check([&] { studies::ApplyScoringOptions(to); });
}

}  // namespace hpn::cli

#endif  // HPN_TOOL_SCORING_FLAGS_H_
