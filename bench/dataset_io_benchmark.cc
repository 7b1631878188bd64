// Dataset IO throughput in MB/s of numeric payload (states, actions, next states,
// commands, steps, phases) for the default arm7 corpus. Target: HDF5 reading at
// 100 MB/s or more. BM_ReadDataset/hdf5_small reads a file of 2 short episodes, where
// the fixed cost of each read dominates: HDF5 reads are checked in a forked child first
// (src/hdf5_read_guard.h), and HPN_HDF5_CHECK_SECONDS=0 measures them without it.
#include <benchmark/benchmark.h>

#include <filesystem>

#include "hpn/dataset_io.h"
#include "hpn/models/arm7/arm7_world.h"

namespace {

const hpn::Dataset& Corpus() {
  static const hpn::Dataset corpus = hpn::models::GenerateArm7(hpn::models::Arm7Options{}, 0);
  return corpus;
}

const hpn::Dataset& SmallCorpus() {
  static const hpn::Dataset corpus = [] {
    hpn::models::Arm7Options options;
    options.num_operators = 1;
    options.num_tasks = 1;
    options.episodes_per_operator_task = 2;
    options.steps_per_episode = 20;
    return hpn::models::GenerateArm7(options, 0);
  }();
  return corpus;
}

int64_t PayloadBytes(const hpn::Dataset& d) {
  int64_t bytes = 0;
  for (const hpn::Episode& e : d.episodes) {
    bytes += 8 * (e.states.size() + e.actions.size() + e.next_states.size() + e.commands.size());
    bytes += 8 * static_cast<int64_t>(e.steps.size()) + 4 * static_cast<int64_t>(e.phases.size());
  }
  return bytes;
}

std::filesystem::path ScratchPath(const char* name) {
  return std::filesystem::temp_directory_path() / name;
}

void BM_WriteDataset(benchmark::State& state, const char* name) {
  const auto path = ScratchPath(name);
  for (auto _ : state) hpn::WriteDataset(Corpus(), path);
  state.SetBytesProcessed(state.iterations() * PayloadBytes(Corpus()));
  std::filesystem::remove(path);
}

void BM_ReadDataset(benchmark::State& state, const char* name, const hpn::Dataset& (*corpus)()) {
  const auto path = ScratchPath(name);
  hpn::WriteDataset(corpus(), path);
  for (auto _ : state) {
    hpn::Dataset d = hpn::ReadDataset(path);
    benchmark::DoNotOptimize(d.episodes.data());
  }
  state.SetBytesProcessed(state.iterations() * PayloadBytes(corpus()));
  state.counters["file_bytes"] = static_cast<double>(std::filesystem::file_size(path));
  std::filesystem::remove(path);
}

BENCHMARK_CAPTURE(BM_WriteDataset, hdf5, "hpn_bench.h5")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ReadDataset, hdf5, "hpn_bench.h5", Corpus)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ReadDataset, hdf5_small, "hpn_bench_small.h5", SmallCorpus)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_WriteDataset, csv, "hpn_bench.csv")->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_ReadDataset, csv, "hpn_bench.csv", Corpus)->Unit(benchmark::kMillisecond);

}  // namespace
