// hpn generate --world W --seed S --out FILE [the world's options] [--render cam0,cam1 --image-size 64]
#include <chrono>
#include <cstdio>

#include "commands.h"
#include "flags.h"
#include "world_flags.h"
#include "hpn/atomic_file.h"
#include "hpn/dataset_io.h"
#include "hpn/progress.h"
#include "hpn/rng.h"
#include "hpn/internal/comma_list.h"
#include "hpn/models/pixels/rendered_observations.h"

namespace hpn::cli {

int RunGenerate(const Args& args) {
  std::string out;
  uint64_t seed = 0;
  std::string render;
  models::RenderConfig rendering;
  double nuisance_scale = 1.0;
  Flags flags("generate", "--world W --seed S --out FILE [options]");
  WorldFlags world_flags;
  world_flags.Add(flags);
  flags.Add("seed", &seed, "seed of every random choice")
      .Required("out", &out, "output file: .h5/.hdf5 (HDF5) or .csv; - writes CSV to standard output")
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
  const std::unique_ptr<worlds::World> world = world_flags.Make(flags);
  std::unique_ptr<models::ObservationModel> scene;
  if (flags.Given("render")) {
    scene = flags.Given("mjcf") ? flags.CheckFlag("mjcf", [&] { return world->Scene(rendering.options); })
                                : flags.Check([&] { return world->Scene(rendering.options); });
    if (!scene) flags.Fail("--render needs a world with a camera scene, but " + world->name() + " has none");
    for (const std::string& camera : rendering.cameras) flags.CheckFlag("render", [&] { scene->CameraIndex(camera); });
  }
  flags.CheckOutput("out", out);
  if (!IsStandardOutput(out)) {
    flags.CheckFlag("out", [&] { DatasetFormatFromPath(out); });  // refuse a bad extension before any work
  }

  const auto start = std::chrono::steady_clock::now();
  // A user's scene that does not compile is that file's problem: name the flag.
  const Dataset dataset = flags.Given("mjcf") ? flags.CheckFlag("mjcf", [&] { return world->Generate(seed); })
                                              : flags.Check([&] { return world->Generate(seed); });
  if (flags.Given("render")) {
    ProgressBar bar("render " + render, static_cast<int64_t>(dataset.episodes.size()), !flags.Given("quiet"));
    flags.CheckFlag("render", [&] {
      models::WriteRenderedDataset(dataset, *scene, out, rendering, [&](int done) { bar.Update(done); });
    });
  } else {
    WriteDataset(dataset, out);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!flags.Given("quiet")) {
    std::fprintf(Flags::SummaryStream(out),
                 "wrote %lld transitions (%zu episodes, %d operators, %d tasks, %s, seed %llu) to %s in %.2f s\n",
                 static_cast<long long>(dataset.num_transitions()), dataset.episodes.size(),
                 dataset.metadata.num_operators(), dataset.metadata.num_tasks(), world->name().c_str(),
                 static_cast<unsigned long long>(seed), out.c_str(), seconds);
  }
  return 0;
}

}  // namespace hpn::cli
