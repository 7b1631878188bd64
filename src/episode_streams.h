// The format-specific EpisodeStreams behind OpenEpisodeStream (hpn/episode_stream.h).
#ifndef HPN_SRC_EPISODE_STREAMS_H_
#define HPN_SRC_EPISODE_STREAMS_H_

#include <filesystem>
#include <memory>

#include "hpn/episode_stream.h"

namespace hpn::internal {

std::unique_ptr<EpisodeStream> OpenHdf5EpisodeStream(const std::filesystem::path& path);
std::unique_ptr<EpisodeStream> OpenCsvEpisodeStream(const std::filesystem::path& path);

}  // namespace hpn::internal

#endif  // HPN_SRC_EPISODE_STREAMS_H_
