// libFuzzer target: the model-file readers. The first byte picks the reader (mod 3:
// LoadDynamicsModel, LoadHabitModel, LoadFlowModel), the rest is the .json file. A model
// that loads must save and load back with the same parameters.
#include <cstring>

#include "fuzz_input.h"
#include "hpn/models/model_io.h"

namespace {

using hpn::fuzz::Require;

bool SameParameters(const hpn::models::RegressionNetwork& a,
                    const hpn::models::RegressionNetwork& b) {
  const Eigen::VectorXd& p = a.mlp().parameters();
  const Eigen::VectorXd& q = b.mlp().parameters();
  return p.size() == q.size() && std::memcmp(p.data(), q.data(), sizeof(double) * p.size()) == 0;
}

void RoundTrip(const hpn::models::DynamicsModel& model, const std::filesystem::path& copy) {
  hpn::models::SaveDynamicsModel(model, {}, copy);
  const hpn::models::DynamicsModel back = hpn::models::LoadDynamicsModel(copy);
  Require(SameParameters(model.network(), back.network()) &&
              model.noise().sigma() == back.noise().sigma(),
          "a dynamics model does not survive a save and a load");
}

void RoundTrip(const hpn::models::HabitModel& model, const std::filesystem::path& copy) {
  hpn::models::SaveHabitModel(model, {}, copy);
  const hpn::models::HabitModel back = hpn::models::LoadHabitModel(copy);
  // Every density's networks, heads and noise are in its JSON, doubles written exactly.
  Require(hpn::models::HabitModelToJson(back, {}).dump() == hpn::models::HabitModelToJson(model, {}).dump(),
          "a habit model does not survive a save and a load");
}

void RoundTrip(const hpn::models::FlowModel& flow, const std::filesystem::path& copy) {
  hpn::models::SaveFlowModel(flow, {}, copy);
  const hpn::models::FlowModel back = hpn::models::LoadFlowModel(copy);
  const Eigen::VectorXd& p = flow.field.network().parameters();
  const Eigen::VectorXd& q = back.field.network().parameters();
  Require(p.size() == q.size() && std::memcmp(p.data(), q.data(), sizeof(double) * p.size()) == 0,
          "a flow model does not survive a save and a load");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size == 0) return 0;
  const int reader = data[0] % 3;
  const std::filesystem::path& path = hpn::fuzz::WriteInput(data + 1, size - 1, "model.json");
  const std::filesystem::path& copy = hpn::fuzz::ScratchPath("copy.json");
  try {
    if (reader == 0) {
      RoundTrip(hpn::models::LoadDynamicsModel(path), copy);
    } else if (reader == 1) {
      RoundTrip(hpn::models::LoadHabitModel(path), copy);
    } else {
      RoundTrip(hpn::models::LoadFlowModel(path), copy);
    }
  } catch (const hpn::DatasetError& e) {
    hpn::fuzz::CheckError(e, path);
  }
  return 0;
}
