// hpn generate --world arm7|stack --seed S --out FILE [sizes] [--command LEVEL]
//   [--render cam0,cam1 --image-size 64]
#include <chrono>
#include <cstdio>
#include <fstream>
#include <optional>
#include <sstream>

#include "commands.h"
#include "flags.h"
#include "world_flags.h"
#include "hpn/atomic_file.h"
#include "hpn/dataset_io.h"
#include "hpn/progress.h"
#include "hpn/rng.h"
#include "hpn/internal/comma_list.h"
#include "hpn/models/arm7_world.h"
#include "hpn/models/rendered_observations.h"
#include "hpn/models/stack_world.h"

namespace hpn::cli {

namespace {

// The sizes both worlds share; a flag left out keeps the world's default.
struct Sizes {
  int operators = 0, tasks = 0, episodes = 0, steps = 0;
};

template <typename Options>
void ApplySizes(const Flags& flags, const Sizes& s, Options& o) {
  if (flags.Given("operators")) o.num_operators = s.operators;
  if (flags.Given("tasks")) o.num_tasks = s.tasks;
  if (flags.Given("episodes")) o.episodes_per_operator_task = s.episodes;
  if (flags.Given("steps")) o.steps_per_episode = s.steps;
}

std::string ReadText(const Flags& flags, const std::string& flag, const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) flags.Fail("--" + flag + " '" + path + "' cannot be opened for reading");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

int RunGenerate(const Args& args) {
  std::string world = "arm7", out, command = "oracle", mjcf_path;
  uint64_t seed = 0;
  Sizes sizes;
  int waypoints = 0;
  double torque_noise = 0.0;
  std::string render;
  models::RenderConfig rendering;
  double nuisance_scale = 1.0;
  Flags flags("generate", "--world arm7|stack --seed S --out FILE [options]");
  flags.Add("world", &world, "world to generate: arm7 (joint space) or stack (MuJoCo, contact)")
      .Add("seed", &seed, "seed of every random choice")
      .Required("out", &out, "output file: .h5/.hdf5 (HDF5) or .csv; - writes CSV to standard output")
      .Optional("operators", &sizes.operators, "number of operators K (default: arm7 8, stack 6)", "num_operators")
      .Optional("tasks", &sizes.tasks, "number of tasks (default 4)", "num_tasks")
      .Optional("episodes", &sizes.episodes, "episodes per (operator, task) pair (default 8)",
                "episodes_per_operator_task")
      .Optional("steps", &sizes.steps, "steps per episode (default: arm7 120, stack 200)", "steps_per_episode")
      .Optional("waypoints", &waypoints, "arm7: waypoints per task (default 4)", "waypoints_per_task")
      .Add("command", &command, "command level recorded as u: oracle, mid or coarse", "command level")
      .Optional("mjcf", &mjcf_path, "stack: the scene as an MJCF file (default: the embedded models/stack/stack.xml)")
      .Optional("torque-noise", &torque_noise, "stack: std of the torque noise on each arm joint per substep, N m "
                                               "(default 0.05)", "torque_noise")
      .Optional("render", &render, "render frames o = r(z, c) from these cameras (comma list, e.g. cam0,cam1) into "
                                   "the HDF5 file's obs/<camera>_rgb", "cameras")
      .Add("image-size", &rendering.options.image_size, "with --render: frame height and width, px", "image_size")
      .Add("supersampling", &rendering.options.supersampling, "with --render: drawn at image size x this, averaged down",
           "supersampling")
      .Optional("render-seed", &rendering.seed, "with --render: seed of the nuisance draws (default: derived from --seed)")
      .Add("nuisance-scale", &nuisance_scale, "with --render: multiplies every nuisance range (0: the scene as its "
                                              "file says in every frame, but the sensor noise pattern)")
      .Switch("redraw-every-frame", "with --render: every frame draws its own c (default: one per episode)")
      .Switch("quiet,q", "print nothing on success");
  Arm7WorldFlags difficulty;
  difficulty.Add(flags);
  if (!flags.Parse(args)) return 0;
  for (const char* flag : {"image-size", "supersampling", "render-seed", "nuisance-scale", "redraw-every-frame"}) {
    if (!flags.Given("render") && flags.Given(flag) && !flags.Defaulted(flag)) {
      flags.Fail(std::string("--") + flag + " needs --render");
    }
  }
  if (flags.Given("render")) {
    rendering.cameras.clear();
    for (std::string_view camera : internal::SplitCommaList(render)) rendering.cameras.emplace_back(camera);
    // Its own stream of --seed: the world's draws use DeriveSeed(seed, episode) too.
    if (!flags.Given("render-seed")) rendering.seed = DeriveSeed(seed, models::kRenderSeedStream);
    rendering.redraw_every_frame = flags.Given("redraw-every-frame");
    if (!(nuisance_scale >= 0.0 && nuisance_scale <= 2.0)) {
      flags.Fail("--nuisance-scale must be in [0, 2], not " + std::to_string(nuisance_scale));
    }
    rendering.ranges = rendering.ranges.Scaled(nuisance_scale);
    flags.Check([&] { rendering.Validate(); });
    if (IsStandardOutput(out) || DatasetFormatFromPath(out) != DatasetFormat::kHdf5) {
      flags.Fail("--render needs an HDF5 output (.h5 or .hdf5): CSV holds no images");
    }
  }
  if (world != "arm7" && world != "stack") flags.Fail("--world is '" + world + "', but must be arm7 or stack");
  const bool stack = world == "stack";
  for (const char* flag : {"mjcf", "torque-noise"}) {
    if (!stack && flags.Given(flag)) flags.Fail(std::string("--") + flag + " is for --world stack only");
  }
  if (stack && flags.Given("waypoints")) flags.Fail("--waypoints is for --world arm7 only");
  if (stack && difficulty.AnyGiven(flags)) {
    flags.Fail("--preset, --habit-preset, --habit-spread, --action-noise-scale, --process-noise and --state-noise "
               "are for --world arm7 only");
  }
  flags.CheckOutput("out", out);
  if (!IsStandardOutput(out)) {
    flags.CheckFlag("out", [&] { DatasetFormatFromPath(out); });  // refuse a bad extension before any work
  }

  const auto start = std::chrono::steady_clock::now();
  std::optional<Dataset> dataset;
  if (stack) {
    models::StackOptions o;
    ApplySizes(flags, sizes, o);
    if (flags.Given("torque-noise")) o.physics.torque_noise = torque_noise;
    if (flags.Given("mjcf")) o.mjcf = ReadText(flags, "mjcf", mjcf_path);
    flags.Check([&] {
      o.command_level = models::ParseCommandLevel(command);
      o.Validate();
    });
    // A user's scene that does not compile is that file's problem: name the flag.
    dataset = flags.Given("mjcf") ? flags.CheckFlag("mjcf", [&] { return models::GenerateStack(o, seed); })
                                  : models::GenerateStack(o, seed);
  } else {
    models::Arm7Options o;
    ApplySizes(flags, sizes, o);
    if (flags.Given("waypoints")) o.waypoints_per_task = waypoints;
    difficulty.Apply(flags, &o);
    flags.Check([&] {
      o.command_level = models::ParseCommandLevel(command);
      o.Validate();
    });
    dataset = models::GenerateArm7(o, seed);
  }
  if (flags.Given("render")) {
    ProgressBar bar("render " + render, static_cast<int64_t>(dataset->episodes.size()), !flags.Given("quiet"));
    flags.CheckFlag("render", [&] {
      models::WriteRenderedDataset(*dataset, out, rendering, [&](int done) { bar.Update(done); });
    });
  } else {
    WriteDataset(*dataset, out);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!flags.Given("quiet")) {
    std::fprintf(Flags::SummaryStream(out),
                 "wrote %lld transitions (%zu episodes, %d operators, %d tasks, %s, seed %llu) to %s in %.2f s\n",
                 static_cast<long long>(dataset->num_transitions()), dataset->episodes.size(),
                 dataset->metadata.num_operators(), dataset->metadata.num_tasks(), world.c_str(),
                 static_cast<unsigned long long>(seed), out.c_str(), seconds);
  }
  return 0;
}

}  // namespace hpn::cli
