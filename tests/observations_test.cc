// The nuisance arm's data: the renderer r(z, c), do(c) against the physics, and frames in
// dataset files (round trip and bad input).
#include <H5Cpp.h>
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "hpn/dataset_io.h"
#include "hpn/error.h"
#include "hpn/models/pixels/nuisance.h"
#include "hpn/models/pixels/observation_model.h"
#include "hpn/models/pixels/rendered_observations.h"
#include "hpn/models/stack/stack_physics.h"
#include "hpn/observations.h"
#include "hpn/png_image.h"
#include "test_util.h"

namespace hpn {
namespace {

using models::Image;
using models::Nuisance;
using models::NuisanceRanges;
using models::ObservationModel;

constexpr int kSize = 24;  // small frames keep the suite fast

Eigen::VectorXd Arm7Posture(double shift) {
  Eigen::VectorXd z(7);
  z << 0.3 + shift, -0.2, 0.1, -1.9, 0.2, 1.8, 0.5;
  return z;
}

double MeanAbsoluteDifference(const Image& a, const Image& b) {
  double total = 0.0;
  for (size_t i = 0; i < a.rgb.size(); ++i) total += std::abs(static_cast<int>(a.rgb[i]) - static_cast<int>(b.rgb[i]));
  return total / static_cast<double>(a.rgb.size());
}

TEST(Nuisance, VectorRoundTripAndNames) {
  std::mt19937_64 rng(4);
  const Nuisance c = NuisanceRanges{}.Sample(rng);
  EXPECT_EQ(static_cast<int>(models::NuisanceNames().size()), models::kNuisanceDim);
  const Eigen::VectorXd v = c.ToVector();
  EXPECT_EQ(Nuisance::FromVector(v).ToVector(), v);
  Eigen::VectorXd bad = v;
  bad[3] = 7.0;  // light_intensity
  EXPECT_THROW(Nuisance::FromVector(bad), std::domain_error);
  bad = v;
  bad[24] = 0.5;  // noise_seed must be an integer
  EXPECT_THROW(Nuisance::FromVector(bad), std::domain_error);
  EXPECT_THROW(Nuisance::FromVector(Eigen::VectorXd::Zero(3)), std::invalid_argument);
}

TEST(Nuisance, NoRangesGiveTheNominal) {
  std::mt19937_64 rng(1);
  Nuisance nominal;
  nominal.light_intensity = 0.6;
  const Nuisance c = NuisanceRanges::None().Sample(rng, nominal);
  Eigen::VectorXd a = c.ToVector(), b = nominal.ToVector();
  a[24] = b[24] = 0.0;  // the noise pattern is drawn afresh
  EXPECT_TRUE(a.isApprox(b, 1e-12));
}

// A dataset's render_config records its ranges; they read back as they were written.
TEST(Nuisance, RangesRoundTripThroughJson) {
  const NuisanceRanges r = NuisanceRanges{}.Scaled(0.3);
  EXPECT_EQ(NuisanceRanges::FromJson(r.ToJson()).ToJson(), r.ToJson());
  nlohmann::json missing = r.ToJson();
  missing.erase("blur_sigma");
  EXPECT_THROW(NuisanceRanges::FromJson(missing), std::invalid_argument);
  nlohmann::json negative = r.ToJson();
  negative["colour"] = -1.0;
  EXPECT_THROW(NuisanceRanges::FromJson(negative), std::domain_error);
}

TEST(SceneRenderer, SameStateAndNuisanceGiveTheSameBytes) {
  auto r = ObservationModel::Arm7({.image_size = kSize});
  auto other = ObservationModel::Arm7({.image_size = kSize});
  std::mt19937_64 rng(2);
  const Nuisance c = NuisanceRanges{}.Sample(rng, r->nominal());
  const Image a = r->Render(Arm7Posture(0), 0, c);
  r->Render(Arm7Posture(0.5), 1, NuisanceRanges{}.Sample(rng, r->nominal()));  // state left behind must not matter
  const Image b = r->Render(Arm7Posture(0), 0, c);
  const Image d = other->Render(Arm7Posture(0), 0, c);
  ASSERT_EQ(a.rgb.size(), static_cast<size_t>(kSize * kSize * 3));
  EXPECT_EQ(a.rgb, b.rgb);
  EXPECT_EQ(a.rgb, d.rgb);
}

TEST(SceneRenderer, PixelsSeeTheStateTheNuisanceAndTheCamera) {
  auto r = ObservationModel::Arm7({.image_size = kSize});
  const Nuisance nominal = r->nominal();
  const Image base = r->Render(Arm7Posture(0), 0, nominal);
  EXPECT_GT(MeanAbsoluteDifference(base, r->Render(Arm7Posture(0.8), 0, nominal)), 0.5);  // another z
  Nuisance dark = nominal;
  dark.light_intensity = 0.2;
  dark.floor_colour = {0.1, 0.6, 0.2};
  EXPECT_GT(MeanAbsoluteDifference(base, r->Render(Arm7Posture(0), 0, dark)), 2.0);  // another c
  EXPECT_GT(MeanAbsoluteDifference(base, r->Render(Arm7Posture(0), 1, nominal)), 2.0);  // another camera
  Nuisance noisy = nominal;
  noisy.noise_std = 10.0;
  noisy.noise_seed = 3;
  const Image n1 = r->Render(Arm7Posture(0), 0, noisy);
  noisy.noise_seed = 4;
  EXPECT_NE(n1.rgb, r->Render(Arm7Posture(0), 0, noisy).rgb);  // the noise pattern is c's
}

TEST(SceneRenderer, RefusesBadInput) {
  auto r = ObservationModel::Arm7({.image_size = kSize});
  EXPECT_THROW(r->Render(Eigen::VectorXd::Zero(6), 0, r->nominal()), std::invalid_argument);
  Eigen::VectorXd z = Arm7Posture(0);
  z[2] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(r->Render(z, 0, r->nominal()), std::domain_error);
  EXPECT_THROW(r->Render(Arm7Posture(0), 5, r->nominal()), std::invalid_argument);
  EXPECT_THROW(r->CameraIndex("cam9"), std::invalid_argument);
  Nuisance bad = r->nominal();
  bad.blur_sigma = -1;
  EXPECT_THROW(r->Render(Arm7Posture(0), 0, bad), std::domain_error);
  EXPECT_THROW(ObservationModel::Arm7({.image_size = 400, .supersampling = 4}), std::domain_error);
}

// do(c) changes c only: stepping the stack world while rendering under any c gives the
// same states, bit for bit, as stepping it alone.
TEST(SceneRenderer, DoCLeavesThePhysicsBitIdentical) {
  models::StackPhysics alone, watched;
  auto r = ObservationModel::Stack({.image_size = kSize});
  std::mt19937_64 noise_a(9), noise_b(9), draws(5);
  Eigen::VectorXd a = Eigen::VectorXd::Zero(models::StackPhysics::kActionDim);
  for (int step = 0; step < 12; ++step) {
    a.head(7).setConstant(0.3 * std::sin(0.4 * step));
    a[7] = step % 2;
    alone.Step(a, &noise_a);
    r->Render(watched.State(), step % 2, NuisanceRanges{}.Sample(draws, r->nominal()));
    watched.Step(a, &noise_b);
    const Eigen::VectorXd za = alone.State(), zb = watched.State();
    ASSERT_EQ(0, std::memcmp(za.data(), zb.data(), sizeof(double) * za.size())) << "step " << step;
  }
}

class RenderedDatasetTest : public ::testing::Test {
 protected:
  void SetUp() override {
    models::Arm7Options o = testing::SmallArm7Options();
    o.num_operators = 2;
    o.num_tasks = 1;
    o.steps_per_episode = 5;
    dataset_ = models::GenerateArm7(o, 7);
    config_.options.image_size = 16;
    config_.seed = 11;
    path_ = dir_ / "pixels.h5";
    models::WriteRenderedDataset(dataset_, *models::ObservationModel::Arm7(config_.options), path_, config_);
  }

  testing::TempDir dir_;
  Dataset dataset_;
  models::RenderConfig config_;
  std::filesystem::path path_;
};

TEST_F(RenderedDatasetTest, RoundTripsFramesAndTransitions) {
  const Dataset read = ReadDataset(path_);
  EXPECT_EQ(read.metadata.format_version, kDatasetFormatVersion);
  EXPECT_EQ(read.metadata.observations.cameras, config_.cameras);
  EXPECT_EQ(read.metadata.observations.image_height, 16);
  EXPECT_EQ(read.metadata.observations.nuisance_names, models::NuisanceNames());
  for (size_t i = 0; i < read.episodes.size(); ++i) {
    EXPECT_EQ(read.episodes[i].states, dataset_.episodes[i].states);
  }
  ObservationReader frames(path_);
  ASSERT_EQ(frames.num_episodes(), static_cast<int>(dataset_.episodes.size()));
  auto r = ObservationModel::Arm7(config_.options);
  for (int e : {0, frames.num_episodes() - 1}) {
    for (int k = 0; k < 2; ++k) {
      const EpisodeFrames f = frames.Read(e, config_.cameras[k]);
      ASSERT_EQ(f.num_frames(), dataset_.episodes[e].num_transitions() + 1);
      const EpisodeFrames expected = models::RenderEpisode(*r, dataset_.episodes[e], e, k, config_);
      EXPECT_EQ(f.rgb, expected.rgb);
      EXPECT_EQ(f.nuisance, expected.nuisance);
      // The last frame is the next observation of the last transition.
      const int64_t t = dataset_.episodes[e].num_transitions();
      const Nuisance c = Nuisance::FromVector(f.nuisance.col(t));
      const Image last = r->Render(dataset_.episodes[e].next_states.col(t - 1), r->CameraIndex(config_.cameras[k]), c);
      EXPECT_EQ(0, std::memcmp(last.rgb.data(), f.frame(t), f.frame_bytes()));
    }
  }
  // Lighting and colours are one scene per episode, seen by both cameras; jitter is per camera.
  const Eigen::MatrixXd c0 = frames.Read(0, "cam0").nuisance, c1 = frames.Read(0, "cam1").nuisance;
  EXPECT_EQ(c0.col(0).head(16), c1.col(0).head(16));
  EXPECT_NE(c0.col(0).segment(16, 6), c1.col(0).segment(16, 6));
  EXPECT_NE(c0(24, 0), c0(24, 1));  // a new noise pattern each frame
  EXPECT_THROW(frames.Read(0, "cam7"), std::invalid_argument);
  EXPECT_THROW(frames.Read(99, "cam0"), std::invalid_argument);
}

TEST_F(RenderedDatasetTest, SameSeedSameBytes) {
  const std::filesystem::path again = dir_ / "again.h5";
  models::WriteRenderedDataset(dataset_, *models::ObservationModel::Arm7(config_.options), again, config_);
  EXPECT_EQ(testing::ReadBytes(path_), testing::ReadBytes(again));
}

TEST_F(RenderedDatasetTest, AFileWithoutFramesIsRefusedByTheFrameReader) {
  const std::filesystem::path plain = dir_ / "plain.h5";
  WriteDataset(ReadDataset(path_), plain);  // a Dataset holds no frames: written without them
  EXPECT_TRUE(ReadDataset(plain).metadata.observations.empty());
  try {
    ObservationReader frames(plain);
    FAIL() << "expected DatasetError";
  } catch (const DatasetError& e) {
    EXPECT_EQ(e.kind(), DatasetErrorKind::kMissingField);
    EXPECT_NE(std::string(e.what()).find("render the dataset's frames first"), std::string::npos) << e.what();
  }
}

// Replaces demo_0's cam0 frames with `write(obs)`'s dataset.
template <typename F>
void ReplaceFrames(const std::filesystem::path& path, F&& write) {
  H5::H5File file(path.string(), H5F_ACC_RDWR);
  H5::Group obs = file.openGroup("data/demo_0/obs");
  obs.unlink("cam0_rgb");
  write(obs);
}

DatasetError ReadFramesError(const std::filesystem::path& path) {
  try {
    ObservationReader(path).Read(0, "cam0");
  } catch (const DatasetError& e) {
    return e;
  }
  ADD_FAILURE() << "expected DatasetError";
  return DatasetError(DatasetErrorKind::kIo, {}, "none");
}

TEST_F(RenderedDatasetTest, RefusesFramesOfTheWrongDtype) {
  ReplaceFrames(path_, [&](H5::Group& obs) {
    const hsize_t dims[4] = {6, 16, 16, 3};
    std::vector<float> values(6 * 16 * 16 * 3, 0.5f);
    obs.createDataSet("cam0_rgb", H5::PredType::IEEE_F32LE, H5::DataSpace(4, dims))
        .write(values.data(), H5::PredType::NATIVE_FLOAT);
  });
  const DatasetError e = ReadFramesError(path_);
  EXPECT_EQ(e.kind(), DatasetErrorKind::kCorrupted);
  EXPECT_NE(std::string(e.what()).find("uint8"), std::string::npos) << e.what();
  EXPECT_EQ(e.where().field, "cam0_rgb");
}

TEST_F(RenderedDatasetTest, RefusesFramesOfTheWrongShape) {
  ReplaceFrames(path_, [&](H5::Group& obs) {
    const hsize_t dims[4] = {6, 16, 8, 3};
    std::vector<uint8_t> values(6 * 16 * 8 * 3, 7);
    obs.createDataSet("cam0_rgb", H5::PredType::STD_U8LE, H5::DataSpace(4, dims))
        .write(values.data(), H5::PredType::NATIVE_UINT8);
  });
  const DatasetError e = ReadFramesError(path_);
  EXPECT_EQ(e.kind(), DatasetErrorKind::kDimensionMismatch);
  EXPECT_NE(std::string(e.what()).find("(6, 16, 8, 3)"), std::string::npos) << e.what();
}

TEST_F(RenderedDatasetTest, RefusesACorruptedChunk) {
  // Overwrite the middle of demo_0's first compressed frame: inflating it must fail.
  haddr_t offset = 0;
  hsize_t size = 0;
  {
    H5::H5File file(path_.string(), H5F_ACC_RDONLY);
    H5::DataSet rgb = file.openDataSet("data/demo_0/obs/cam0_rgb");
    const hsize_t first[4] = {0, 0, 0, 0};
    unsigned filter_mask = 0;
    ASSERT_GE(H5Dget_chunk_info_by_coord(rgb.getId(), first, &filter_mask, &offset, &size), 0);
  }
  ASSERT_GT(size, 16u);
  std::string bytes = testing::ReadBytes(path_);
  for (hsize_t i = size / 4; i < size / 2; ++i) bytes[offset + i] = static_cast<char>(0xA5 ^ i);
  testing::WriteBytes(path_, bytes);
  const DatasetError e = ReadFramesError(path_);
  EXPECT_EQ(e.kind(), DatasetErrorKind::kCorrupted);
  EXPECT_EQ(e.where().episode, 0);
}

TEST(RenderedDataset, RefusesFramesThatDoNotMatchTheEpisode) {
  testing::TempDir dir;
  models::Arm7Options o = testing::SmallArm7Options();
  o.steps_per_episode = 4;
  Dataset d = models::GenerateArm7(o, 1);
  models::RenderConfig config;
  config.options.image_size = 8;
  d.metadata.observations = models::ObservationMetadataFor(config);
  const FrameSource short_frames = [](int, int) {
    EpisodeFrames f;
    f.height = f.width = 8;
    f.nuisance = Eigen::MatrixXd::Zero(models::kNuisanceDim, 4);  // 4 frames, not 5
    f.rgb.assign(4 * f.frame_bytes(), 0);
    return f;
  };
  EXPECT_THROW(WriteHdf5Dataset(d, dir / "bad.h5", short_frames), DatasetError);
  EXPECT_FALSE(std::filesystem::exists(dir / "bad.h5"));  // nothing half-written
}

TEST(PngImage, WritesAGridOfFrames) {
  testing::TempDir dir;
  const std::vector<uint8_t> a(4 * 5 * 3, 10), b(4 * 5 * 3, 200);
  const ImageGrid grid = TileFrames({&a, &b, &a}, 4, 5, 2, 1);
  EXPECT_EQ(grid.width, 2 * 5 + 3);
  EXPECT_EQ(grid.height, 2 * 4 + 3);
  WritePng(dir / "grid.png", grid.height, grid.width, grid.rgb);
  const std::string bytes = testing::ReadBytes(dir / "grid.png");
  ASSERT_GT(bytes.size(), 8u);
  EXPECT_EQ(bytes.substr(1, 3), "PNG");
  EXPECT_THROW(WritePng(dir / "bad.png", 3, 3, a), std::invalid_argument);
}

}  // namespace
}  // namespace hpn
