#include "hpn/episode_stream.h"

#include <charconv>
#include <limits>

#include "episode_streams.h"
#include "hpn/dataset_io.h"
#include "hpn/error.h"
#include "hpn/internal/check.h"
#include "metadata_json.h"

namespace hpn {

std::optional<Episode> EpisodeStream::Next() {
  if (!validator_) validator_.emplace(metadata(), source_);
  std::optional<Episode> e = ReadNext();
  if (!e) return e;
  validator_->Check(*e);
  if (!seen_.insert(e->episode_id).second) {
    throw DatasetError(DatasetErrorKind::kCorrupted, {source_, "episode_id", e->episode_id, std::nullopt},
                       "two episodes have this id", "give every episode its own id");
  }
  return e;
}

std::unique_ptr<EpisodeStream> OpenEpisodeStream(const std::filesystem::path& path) {
  return internal::DatasetFormatOfInput(path) == DatasetFormat::kHdf5 ? internal::OpenHdf5EpisodeStream(path)
                                                                      : internal::OpenCsvEpisodeStream(path);
}

int64_t EpisodeBytes(const Episode& e) {
  const auto matrix = [](const Eigen::MatrixXd& m) { return static_cast<int64_t>(m.size() * sizeof(double)); };
  return matrix(e.states) + matrix(e.actions) + matrix(e.next_states) + matrix(e.commands) +
         static_cast<int64_t>(e.steps.size() * sizeof(int64_t) + e.phases.size() * sizeof(int));
}

std::vector<Episode> ReadChunk(EpisodeStream& stream, int64_t max_bytes) {
  std::vector<Episode> chunk;
  int64_t bytes = 0;
  while (chunk.empty() || bytes < max_bytes) {
    std::optional<Episode> e = stream.Next();
    if (!e) break;
    bytes += EpisodeBytes(*e);
    chunk.push_back(std::move(*e));
  }
  return chunk;
}

TransitionTable ReadTransitionTable(EpisodeStream& stream, int64_t max_chunk_bytes,
                                    const std::function<void(const Episode&)>& each) {
  hpn::internal::CheckPositive("ReadTransitionTable", "max_chunk_bytes", max_chunk_bytes);
  TransitionTableBuilder table(stream.metadata(), stream.num_transitions().value_or(0));
  while (true) {  // one chunk alive at a time: each is gone before the next is read
    const std::vector<Episode> chunk = ReadChunk(stream, max_chunk_bytes);
    if (chunk.empty()) break;
    for (const Episode& e : chunk) {
      table.Append(e);
      if (each) each(e);
    }
  }
  return table.Finish();
}

int64_t ParseByteSize(std::string_view text, std::string_view what) {
  const auto fail = [&]() {
    hpn::internal::ThrowInvalidArgument("ParseByteSize", what,
                                        "is '" + std::string(text) +
                                            "', but must be a positive size: bytes, or a number with K, M or G "
                                            "(powers of 1024), e.g. 512M.");
  };
  int64_t number = 0;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), number);
  if (error != std::errc() || number < 1) fail();
  const std::string_view suffix(end, text.data() + text.size() - end);
  int shift = 0;
  if (suffix == "K" || suffix == "k") {
    shift = 10;
  } else if (suffix == "M" || suffix == "m") {
    shift = 20;
  } else if (suffix == "G" || suffix == "g") {
    shift = 30;
  } else if (!suffix.empty()) {
    fail();
  }
  if (number > (std::numeric_limits<int64_t>::max() >> shift)) fail();
  return number << shift;
}

}  // namespace hpn
