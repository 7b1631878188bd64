#include <fstream>

#include <gtest/gtest.h>

#include "hpn/dataset_io.h"
#include "hpn/error.h"
#include "hpn/models/model_io.h"
#include "hpn/models/model_training.h"
#include "hpn/models/flows/toy_distributions.h"
#include "test_util.h"

namespace hpn::models {
namespace {

using hpn::testing::TempDir;

// Trained at most once per test process (training is deterministic); each caller gets a copy.
DynamicsModel SmallDynamics() {
  static const DynamicsModel model = [] {
    DynamicsTraining t;
    t.train.epochs = 2;
    return FitDynamicsModel(hpn::testing::SmallArm7Dataset(), {DynamicsKind::kResidual, {16, 16}}, t).model;
  }();
  return model;
}

HabitModel SmallHabit(bool pooled) {
  static const auto fit = [](bool p) {
    HabitTraining t;
    t.train.epochs = 2;
    return FitHabitModel(hpn::testing::SmallArm7Dataset(), HabitSpec{{8}, Activation::kSilu, p}, t).model;
  };
  if (pooled) {
    static const HabitModel any = fit(true);
    return any;
  }
  static const HabitModel per_operator = fit(false);
  return per_operator;
}

// The error loading `path` as a dynamics (or habit) model; fails the test if it loads.
DatasetError LoadError(const std::filesystem::path& path, bool dynamics = true) {
  try {
    if (dynamics) {
      LoadDynamicsModel(path);
    } else {
      LoadHabitModel(path);
    }
  } catch (const DatasetError& e) {
    return e;
  }
  ADD_FAILURE() << "the file was accepted";
  return DatasetError(DatasetErrorKind::kIo, {}, "accepted");
}

DatasetErrorKind KindOfLoadError(const std::filesystem::path& path, bool dynamics = true) {
  const DatasetError e = LoadError(path, dynamics);
  EXPECT_NE(std::string(e.what()).find(path.string()), std::string::npos) << e.what();
  return e.kind();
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

TEST(ModelIo, RefusesAWeightBeyondTheBound) {
  // 1e308 used to load, and scoring then wrote Inf and NaN.
  TempDir dir;
  SaveDynamicsModel(SmallDynamics(), {}, dir / "f.json");
  Edit(dir / "f.json", [](auto& j) { j["networks"][0]["parameters"][123] = 1e308; });
  const DatasetError e = LoadError(dir / "f.json");
  EXPECT_EQ(e.kind(), DatasetErrorKind::kCorrupted);
  EXPECT_EQ(e.where().file, (dir / "f.json").string());
  EXPECT_EQ(e.where().field, "networks[0].parameters[123]");
  EXPECT_NE(std::string(e.what()).find("beyond +/-1e+06"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find("float32"), std::string::npos) << e.what();
}

TEST(ModelIo, LoadsAWeightAtTheBound) {
  TempDir dir;
  SaveDynamicsModel(SmallDynamics(), {}, dir / "f.json");
  Edit(dir / "f.json", [](auto& j) { j["networks"][0]["parameters"][0] = -1e6; });
  EXPECT_EQ(LoadDynamicsModel(dir / "f.json").network().mlp().parameters()[0], -1e6);
}

TEST(ModelIo, RefusesNormalizersAndSigmasOutsideTheirBounds) {
  TempDir dir;
  SaveDynamicsModel(SmallDynamics(), {}, dir / "f.json");
  Edit(dir / "f.json", [](auto& j) { j["networks"][0]["input_normalizer"]["scale"][2] = 1e-300; });
  EXPECT_EQ(LoadError(dir / "f.json").where().field, "networks[0].input_normalizer.scale[2]");

  SaveDynamicsModel(SmallDynamics(), {}, dir / "f.json");
  Edit(dir / "f.json", [](auto& j) { j["networks"][0]["output_normalizer"]["mean"][0] = -1e300; });
  EXPECT_EQ(LoadError(dir / "f.json").where().field, "networks[0].output_normalizer.mean[0]");

  SaveDynamicsModel(SmallDynamics(), {}, dir / "f.json");
  Edit(dir / "f.json", [](auto& j) { j["noise_sigma"][4] = 1e200; });
  const DatasetError e = LoadError(dir / "f.json");
  EXPECT_EQ(e.kind(), DatasetErrorKind::kCorrupted);
  EXPECT_EQ(e.where().field, "noise_sigma[4]");
  EXPECT_NE(std::string(e.what()).find("outside [1e-12, 1e+12]"), std::string::npos) << e.what();

  SaveHabitModel(SmallHabit(true), {}, dir / "g.json");
  Edit(dir / "g.json", [](auto& j) { j["noise_sigma"][1][3] = 1e-20; });
  EXPECT_EQ(LoadError(dir / "g.json", false).where().field, "noise_sigma[1][3]");
}

TEST(ModelIo, RefusesAFlowWeightBeyondTheBound) {
  TempDir dir;
  VelocityFieldSpec spec;
  spec.hidden = {8};
  std::mt19937_64 rng(1);
  SaveFlowModel(MakeFlowModel(spec, ToyDistribution::kStandardNormal, rng), {}, dir / "v.json");
  EXPECT_NO_THROW(LoadFlowModel(dir / "v.json"));
  Edit(dir / "v.json", [](auto& j) { j["parameters"][5] = 3e38; });
  try {
    LoadFlowModel(dir / "v.json");
    FAIL();
  } catch (const DatasetError& e) {
    EXPECT_EQ(e.where().field, "parameters[5]") << e.what();
  }
}

TEST(ModelIo, RefusesHiddenWidthsThatDisagreeWithTheNetwork) {
  // Checked before the model is built from `hidden`, which would ask for 120 GB here.
  TempDir dir;
  SaveDynamicsModel(SmallDynamics(), {}, dir / "f.json");
  Edit(dir / "f.json", [](auto& j) { j["hidden"] = {1000000000}; });
  const DatasetError e = LoadError(dir / "f.json");
  EXPECT_EQ(e.kind(), DatasetErrorKind::kDimensionMismatch) << e.what();
  EXPECT_EQ(e.where().field, "hidden") << e.what();
}

TEST(ModelIo, RefusesWidthsWhoseParameterCountExceedsAnInt) {
  TempDir dir;
  SaveDynamicsModel(SmallDynamics(), {}, dir / "f.json");
  Edit(dir / "f.json", [](auto& j) {
    j["hidden"] = {65536, 65536};
    j["networks"][0]["widths"] = {14, 65536, 65536, 7};
  });
  const DatasetError e = LoadError(dir / "f.json");
  EXPECT_EQ(e.where().field, "networks[0].parameters") << e.what();
  EXPECT_NE(std::string(e.what()).find("more than fit in an int"), std::string::npos) << e.what();
}

TEST(ModelIo, RefusesAnOperatorCountTheFileDoesNotHold) {
  // Checked before HabitModel builds one network per operator.
  TempDir dir;
  SaveHabitModel(SmallHabit(false), {}, dir / "g.json");
  Edit(dir / "g.json", [](auto& j) { j["num_operators"] = 1 << 30; });
  const DatasetError e = LoadError(dir / "g.json", false);
  EXPECT_EQ(e.kind(), DatasetErrorKind::kDimensionMismatch) << e.what();
  EXPECT_EQ(e.where().field, "networks") << e.what();
}

TEST(ModelIo, RefusesAFloatWhereAnIntegerBelongs) {
  // get<int>() of 1e30 is a float-to-int cast out of range: undefined behaviour.
  TempDir dir;
  SaveDynamicsModel(SmallDynamics(), {}, dir / "f.json");
  Edit(dir / "f.json", [](auto& j) { j["state_dim"] = 1e30; });
  const DatasetError e = LoadError(dir / "f.json");
  EXPECT_EQ(e.kind(), DatasetErrorKind::kCorrupted);
  EXPECT_EQ(e.where().field, "state_dim");
  SaveDynamicsModel(SmallDynamics(), {}, dir / "f.json");
  Edit(dir / "f.json", [](auto& j) { j["networks"][0]["widths"][1] = 16.5; });
  EXPECT_EQ(LoadError(dir / "f.json").where().field, "networks[0].widths[1]");
}

// nlohmann keeps the last of two equal keys: a file edited to say "state_dim": -1 and
// still saying "state_dim": 7 further on must not load as either.
TEST(ModelIo, RefusesARepeatedKeyAndNamesIt) {
  TempDir dir;
  SaveDynamicsModel(SmallDynamics(), {}, dir / "f.json");
  const std::string text = hpn::testing::ReadBytes(dir / "f.json");
  hpn::testing::WriteBytes(dir / "top.json", "{\"state_dim\": -1, " + text.substr(text.find('{') + 1));
  DatasetError e = LoadError(dir / "top.json");
  EXPECT_EQ(e.kind(), DatasetErrorKind::kCorrupted);
  EXPECT_EQ(e.where().file, (dir / "top.json").string());
  EXPECT_EQ(e.where().field, "state_dim");
  EXPECT_NE(std::string(e.what()).find("appears more than once"), std::string::npos) << e.what();
  // Nested (in the first network's object): the path names where it is repeated.
  const size_t network = text.find('{', text.find("\"networks\": ["));
  ASSERT_NE(network, std::string::npos);
  std::string nested = text;
  nested.insert(network + 1, "\"note\": 1, \"note\": 2, ");
  hpn::testing::WriteBytes(dir / "nested.json", nested);
  e = LoadError(dir / "nested.json");
  EXPECT_EQ(e.where().field, "networks.note") << e.what();
  // The same key in different objects is no repetition.
  EXPECT_NO_THROW(LoadDynamicsModel(dir / "f.json"));
}

// A value of the wrong type names the file and field, without the JSON library's tags.
TEST(ModelIo, AWrongTypeSaysSoWithoutTheJsonLibrarysTag) {
  TempDir dir;
  SaveDynamicsModel(SmallDynamics(), {}, dir / "f.json");
  Edit(dir / "f.json", [](auto& j) { j["kind"] = 3; });
  const DatasetError e = LoadError(dir / "f.json");
  EXPECT_EQ(e.where().field, "kind") << e.what();
  EXPECT_EQ(std::string(e.what()).find("[json.exception"), std::string::npos) << e.what();
}

TEST(ModelIo, SaysADatasetIsNotAModelFile) {
  TempDir dir;
  WriteDataset(hpn::testing::SmallArm7Dataset(), dir / "d.h5");
  WriteDataset(hpn::testing::SmallArm7Dataset(), dir / "d.csv");
  for (const char* name : {"d.h5", "d.csv"}) {
    const DatasetError e = LoadError(dir / name);
    EXPECT_EQ(e.kind(), DatasetErrorKind::kWrongFormat) << e.what();
    EXPECT_NE(std::string(e.what()).find("this is an hpn dataset"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not a model file"), std::string::npos) << e.what();
    // What to do, in the library's terms: the front end names its own flag (--data).
    EXPECT_NE(std::string(e.what()).find("where a dataset is asked for"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << e.what();
  }
}

TEST(ModelIo, ReadDatasetSaysAModelFileIsNotADataset) {
  TempDir dir;
  SaveHabitModel(SmallHabit(false), {}, dir / "g.json");
  try {
    ReadDataset(dir / "g.json");
    FAIL();
  } catch (const DatasetError& e) {
    EXPECT_EQ(e.kind(), DatasetErrorKind::kWrongFormat);
    EXPECT_NE(std::string(e.what()).find("this is an hpn habit model file, not a dataset"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace hpn::models
