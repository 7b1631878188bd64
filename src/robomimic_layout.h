// What an hpn HDF5 file holds beside its own layout so that robomimic's tools open it
// (robomimic's documented dataset structure, checked with h5py in the tests), and the
// mask/ group both share:
//
//   /data                     attrs: env_args (JSON: env_name, type, env_kwargs)
//   /data/demo_<i>/rewards    (T,) float64: 0 (hpn's worlds define no reward)
//   /data/demo_<i>/dones      (T,) int64: 1 at the episode's last step, else 0
//   /data/demo_<i>/obs/state       hard link to states (no copy)
//   /data/demo_<i>/next_obs/state  hard link to next_states
//   /mask/<name>              (n,) fixed-length strings: the demo groups of a subset
//
// env_args is the imported file's own where the dataset came from robomimic (the
// world_config's "env_args"), else {"env_name": "hpn.<world>", "type": null,
// "env_kwargs": world_config}: no simulator robomimic can create, so its rollouts are
// off; training from the file works.
#ifndef HPN_SRC_ROBOMIMIC_LAYOUT_H_
#define HPN_SRC_ROBOMIMIC_LAYOUT_H_

#include <H5Cpp.h>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "hdf5_support.h"
#include "hdf5_writing.h"
#include "hpn/dataset.h"

namespace hpn::hdf5 {

// After /data/demo_<i> are written (demo i is dataset.episodes[i]).
void WriteRobomimicView(hid_t data, const Dataset& dataset);
void WriteMasks(hid_t root, const Dataset& dataset);

// The mask/ group, if any: each subset's episode ids, through the demo group names.
// Throws DatasetError naming mask/<name> for a demo the file does not have.
std::map<std::string, std::vector<int64_t>> ReadMasks(FieldReader& reader, H5::Group& root,
                                                      const std::map<std::string, int64_t>& episode_of_demo);

}  // namespace hpn::hdf5

#endif  // HPN_SRC_ROBOMIMIC_LAYOUT_H_
