#include "mujoco_support.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>

#include <mujoco/mujoco.h>

#include "hpn/internal/check.h"

namespace hpn::models::mujoco_support {

namespace {

void WarningToStderr(const char* message) { std::fprintf(stderr, "MuJoCo: %s\n", message); }

}  // namespace

std::shared_ptr<const mjModel> CompileMjcf(std::string_view mjcf, std::string_view who) {
  // MuJoCo 2.2 compiles MJCF text only from a (virtual) file.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "scene.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(mjcf.size())) != 0) {
    internal::ThrowInvalidArgument(who, "mjcf", "could not be staged for MuJoCo (" +
                                                         std::to_string(mjcf.size()) + " bytes).");
  }
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), name)], mjcf.data(), mjcf.size());
  char error[1024] = "";
  mjModel* model = mj_loadXML(name, vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (model == nullptr) {
    std::string message(error);
    std::replace(message.begin(), message.end(), '\n', ' ');
    internal::ThrowInvalidArgument(who, "mjcf", "does not compile: " + message);
  }
  return std::shared_ptr<const mjModel>(model, [](const mjModel* m) { mj_deleteModel(const_cast<mjModel*>(m)); });
}

void RouteMujocoWarningsToStderr() {
  static const bool routed = [] {
    mju_user_warning = WarningToStderr;
    return true;
  }();
  (void)routed;
}

}  // namespace hpn::models::mujoco_support
