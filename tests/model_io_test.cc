#include <fstream>

#include <gtest/gtest.h>

#include "hpn/error.h"
#include "hpn/models/model_io.h"
#include "hpn/models/model_training.h"
#include "test_util.h"

namespace hpn::models {
namespace {

using hpn::testing::TempDir;

DynamicsModel SmallDynamics() {
  DynamicsTraining t;
  t.train.epochs = 2;
  return FitDynamicsModel(hpn::testing::SmallArm7Dataset(), {DynamicsKind::kResidual, {16, 16}}, t)
      .model;
}

HabitModel SmallHabit(bool pooled) {
  HabitTraining t;
  t.train.epochs = 2;
  HabitSpec spec{{8}, Activation::kSilu, pooled};
  return FitHabitModel(hpn::testing::SmallArm7Dataset(), spec, t).model;
}

DatasetErrorKind KindOfLoadError(const std::filesystem::path& path, bool dynamics = true) {
  try {
    if (dynamics) {
      LoadDynamicsModel(path);
    } else {
      LoadHabitModel(path);
    }
  } catch (const DatasetError& e) {
    EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
    return e.kind();
  }
  ADD_FAILURE() << "the file was accepted";
  return DatasetErrorKind::kIo;
}

// Rewrites one field of a saved model's JSON.
void Edit(const std::filesystem::path& path, const std::function<void(nlohmann::json&)>& edit) {
  nlohmann::json j = nlohmann::json::parse(hpn::testing::ReadBytes(path));
  edit(j);
  hpn::testing::WriteBytes(path, j.dump());
}

TEST(ModelIo, DynamicsRoundTripPredictsIdentically) {
  TempDir dir;
  const DynamicsModel model = SmallDynamics();
  SaveDynamicsModel(model, {{"seed", 0}}, dir / "f.json");
  const DynamicsModel back = LoadDynamicsModel(dir / "f.json");
  const TransitionTable t = hpn::testing::SmallArm7Dataset(9).Flatten();
  const Eigen::MatrixXd a = model.PredictBatch(t.states, t.actions);
  const Eigen::MatrixXd b = back.PredictBatch(t.states, t.actions);
  EXPECT_EQ(0, std::memcmp(a.data(), b.data(), sizeof(double) * a.size()));
  EXPECT_EQ(model.noise().sigma(), back.noise().sigma());
  EXPECT_EQ(LoadModelTraining(dir / "f.json")["seed"], 0);
}

TEST(ModelIo, HabitRoundTripPredictsIdentically) {
  TempDir dir;
  for (bool pooled : {false, true}) {
    const HabitModel model = SmallHabit(pooled);
    SaveHabitModel(model, {}, dir / "g.json");
    const HabitModel back = LoadHabitModel(dir / "g.json");
    ASSERT_EQ(back.pooled(), pooled);
    const TransitionTable t = hpn::testing::SmallArm7Dataset(9).Flatten();
    for (int k = 0; k < model.num_operators(); ++k) {
      EXPECT_EQ(model.LogLikelihood(k, t.states, t.commands, t.actions),
                back.LogLikelihood(k, t.states, t.commands, t.actions));
    }
  }
}

TEST(ModelIo, RefusesWrongKind) {
  TempDir dir;
  SaveHabitModel(SmallHabit(false), {}, dir / "g.json");
  EXPECT_EQ(KindOfLoadError(dir / "g.json"), DatasetErrorKind::kWrongFormat);
}

TEST(ModelIo, RefusesNewerVersion) {
  TempDir dir;
  SaveDynamicsModel(SmallDynamics(), {}, dir / "f.json");
  Edit(dir / "f.json", [](auto& j) { j["format_version"] = kModelFormatVersion + 1; });
  EXPECT_EQ(KindOfLoadError(dir / "f.json"), DatasetErrorKind::kWrongFormat);
}

TEST(ModelIo, RefusesWrongDimensions) {
  TempDir dir;
  SaveDynamicsModel(SmallDynamics(), {}, dir / "f.json");
  Edit(dir / "f.json", [](auto& j) { j["networks"][0]["parameters"].erase(0); });
  EXPECT_EQ(KindOfLoadError(dir / "f.json"), DatasetErrorKind::kDimensionMismatch);
  SaveDynamicsModel(SmallDynamics(), {}, dir / "f.json");
  Edit(dir / "f.json", [](auto& j) { j["state_dim"] = 6; });
  EXPECT_EQ(KindOfLoadError(dir / "f.json"), DatasetErrorKind::kDimensionMismatch);
  SaveHabitModel(SmallHabit(true), {}, dir / "g.json");
  Edit(dir / "g.json", [](auto& j) { j["noise_sigma"].erase(0); });
  EXPECT_EQ(KindOfLoadError(dir / "g.json", false), DatasetErrorKind::kDimensionMismatch);
}

TEST(ModelIo, RefusesTruncatedEmptyAndMissing) {
  TempDir dir;
  SaveDynamicsModel(SmallDynamics(), {}, dir / "f.json");
  const std::string text = hpn::testing::ReadBytes(dir / "f.json");
  hpn::testing::WriteBytes(dir / "cut.json", text.substr(0, text.size() / 3));
  EXPECT_EQ(KindOfLoadError(dir / "cut.json"), DatasetErrorKind::kCorrupted);
  hpn::testing::WriteBytes(dir / "empty.json", "");
  EXPECT_EQ(KindOfLoadError(dir / "empty.json"), DatasetErrorKind::kEmptyFile);
  EXPECT_EQ(KindOfLoadError(dir / "absent.json"), DatasetErrorKind::kIo);
  Edit(dir / "f.json", [](auto& j) { j.erase("noise_sigma"); });
  EXPECT_EQ(KindOfLoadError(dir / "f.json"), DatasetErrorKind::kMissingField);
}

TEST(ModelIo, RefusesNonPositiveNoise) {
  TempDir dir;
  SaveDynamicsModel(SmallDynamics(), {}, dir / "f.json");
  Edit(dir / "f.json", [](auto& j) { j["noise_sigma"][2] = -1.0; });
  EXPECT_EQ(KindOfLoadError(dir / "f.json"), DatasetErrorKind::kCorrupted);
}

}  // namespace
}  // namespace hpn::models
