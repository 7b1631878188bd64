"""hpn from Python: reverse scoring for robot world models (habit, physics, nuisance).

This first part of the bindings reads, writes, draws and builds datasets:

    import hpn
    ds = hpn.generate("arm7", seed=0, episodes=1)    # as `hpn generate`
    ds.actions.shape                                 # (N, 7): one row per transition
    hpn.write_dataset(ds, "arm7.h5")
    same = hpn.read_dataset("arm7.h5")
    train, test, held_out = ds.split(by="operator", test_fraction=0.125, seed=7)
    mine = hpn.Dataset.from_arrays(states, actions, next_states, commands, operator, episode)

Arrays are (N, D), one row per transition in episode order, read-only views into the
dataset. Errors in files are hpn.DatasetError (a ValueError), with the message the CLI
prints; bad arguments are ValueError.
"""
from ._hpn import Dataset, DatasetError, generate, read_dataset, write_dataset

__all__ = ["Dataset", "DatasetError", "generate", "read_dataset", "write_dataset"]
