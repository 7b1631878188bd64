// The world types hpn ships, registered before any other (world_registry.cc).
#ifndef HPN_WORLDS_BUILTIN_WORLDS_H_
#define HPN_WORLDS_BUILTIN_WORLDS_H_

#include "hpn/worlds/world_registry.h"

namespace hpn::worlds::internal {

WorldType Arm7WorldType();
WorldType StackWorldType();
WorldType RobomimicWorldType();

}  // namespace hpn::worlds::internal

#endif  // HPN_WORLDS_BUILTIN_WORLDS_H_
