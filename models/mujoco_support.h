// MuJoCo helpers shared by the stack world's physics and the renderer (private to
// hpn_models).
#ifndef HPN_MODELS_MUJOCO_SUPPORT_H_
#define HPN_MODELS_MUJOCO_SUPPORT_H_

#include <memory>
#include <string_view>

struct mjModel_;

namespace hpn::models::mujoco_support {

// Compiles MJCF text into a model. Throws std::invalid_argument naming `who` with
// MuJoCo's message (one line) when the text does not compile.
std::shared_ptr<const mjModel_> CompileMjcf(std::string_view mjcf, std::string_view who);

// MuJoCo prints its warnings on standard output and appends them to MUJOCO_LOG.TXT in
// the working directory; hpn sends them to standard error instead (never into a
// dataset written to standard output). Idempotent.
void RouteMujocoWarningsToStderr();

}  // namespace hpn::models::mujoco_support

#endif  // HPN_MODELS_MUJOCO_SUPPORT_H_
