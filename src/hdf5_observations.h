// The observation part of hpn's HDF5 dataset files (private to the core library).
#ifndef HPN_SRC_HDF5_OBSERVATIONS_H_
#define HPN_SRC_HDF5_OBSERVATIONS_H_

#include "hdf5_support.h"
#include "hdf5_writing.h"
#include "hpn/observations.h"

namespace hpn::hdf5 {

// Throws DatasetError at `where` unless f holds transitions + 1 frames of the file's size
// and nuisance dimension, with finite c.
void CheckFrames(const EpisodeFrames& f, const ObservationMetadata& o, const std::string& camera, int64_t transitions,
                 const FileLocation& where);

void WriteObservationAttributes(hid_t root, const ObservationMetadata& o);
void WriteEpisodeFrames(hid_t obs, const std::string& camera, const EpisodeFrames& f,
                        const std::vector<std::string>& nuisance_names);

// Empty when the file has no cameras attribute (no observations).
ObservationMetadata ReadObservationAttributes(FieldReader& reader, H5::Group& root);
EpisodeFrames ReadEpisodeFrames(FieldReader& reader, H5::Group& demo, const ObservationMetadata& o,
                                const std::string& camera, int64_t transitions);

}  // namespace hpn::hdf5

#endif  // HPN_SRC_HDF5_OBSERVATIONS_H_
