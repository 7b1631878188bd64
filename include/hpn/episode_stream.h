// hpn/episode_stream.h: a dataset read one episode at a time, so that memory holds a
// chunk of the corpus rather than all of it.
//
//   std::unique_ptr<hpn::EpisodeStream> in = hpn::OpenEpisodeStream("corpus.h5");
//   while (true) {
//     std::vector<hpn::Episode> chunk = hpn::ReadChunk(*in, hpn::ParseByteSize("256M", "--max-memory"));
//     if (chunk.empty()) break;
//     ...
//   }
//
// HDF5 files are read one demo group at a time with HDF5's default driver (never the
// whole file at once); rendered frames are never read. CSV files are read one row at a
// time, and an episode's rows must be contiguous (hpn's writer's order). Every episode
// is checked as ReadDataset checks it (EpisodeValidator), and episode ids must be
// distinct. Masks are not read: splits are the whole-file readers' business.
#ifndef HPN_EPISODE_STREAM_H_
#define HPN_EPISODE_STREAM_H_

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "hpn/dataset.h"

namespace hpn {

class EpisodeStream {
 public:
  virtual ~EpisodeStream() = default;
  virtual const DatasetMetadata& metadata() const = 0;
  // The file's transitions before its episodes are read, for reserving memory once: HDF5's
  // recorded count, a CSV's data lines counted when it opens; nullopt when unknown.
  virtual std::optional<int64_t> num_transitions() const = 0;
  // The next episode, checked; nullopt after the last. Throws DatasetError naming the
  // file, the episode and the field, as ReadDataset does.
  std::optional<Episode> Next();

 protected:
  explicit EpisodeStream(std::string source) : source_(std::move(source)) {}
  const std::string& source() const { return source_; }  // the file, as errors name it
  virtual std::optional<Episode> ReadNext() = 0;

 private:
  std::string source_;
  std::optional<EpisodeValidator> validator_;
  std::set<int64_t> seen_;  // episode ids so far
};

// Opens a dataset file (.h5/.hdf5 or .csv, as ReadDataset decides) and reads its
// metadata. Throws DatasetError as ReadDataset does.
std::unique_ptr<EpisodeStream> OpenEpisodeStream(const std::filesystem::path& path);

// The bytes an episode's arrays hold in memory.
int64_t EpisodeBytes(const Episode& episode);

// The next episodes until their bytes (EpisodeBytes) reach `max_bytes`: all but the last
// fit in it, and a chunk holds at least one. Empty at the end of the stream.
std::vector<Episode> ReadChunk(EpisodeStream& stream, int64_t max_bytes);

// Every transition of the stream's remaining episodes, as Dataset::Flatten lays them out,
// read `max_chunk_bytes` at a time: memory holds the table and one chunk. `each`, when
// given, sees every episode as it passes.
TransitionTable ReadTransitionTable(EpisodeStream& stream, int64_t max_chunk_bytes,
                                    const std::function<void(const Episode&)>& each = nullptr);

// A memory size as typed: "512M", "2G", "64K" (powers of 1024) or plain bytes. Throws
// hpn::InvalidArgument naming `what` (a flag) for anything else or below 1 byte.
int64_t ParseByteSize(std::string_view text, std::string_view what);

}  // namespace hpn

#endif  // HPN_EPISODE_STREAM_H_
