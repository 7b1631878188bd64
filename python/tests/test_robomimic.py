"""robomimic <-> hpn: robomimic-layout files (written here with h5py, no network) import
as hpn datasets, and hpn's own files open the way robomimic's tools open theirs (its
documented layout: data/demo_<N>/{actions, rewards, dones, obs/*, next_obs/*}, attrs
num_samples and env_args, mask/<filter key> of demo names)."""
import json
import subprocess

import h5py
import numpy as np
import pytest

import hpn


def write_robomimic(path, *, next_obs=True, dtype=np.float32, operators=("better_operator_1", "okay_operator_2"),
                    lengths=(12, 9, 15, 10)):
    """A robomimic-shaped low-dim file: 4 demos, 7 joints, a 3-D eef position, 7-D actions."""
    rng = np.random.default_rng(0)
    with h5py.File(path, "w") as f:
        data = f.create_group("data")
        data.attrs["env_args"] = json.dumps({"env_name": "Lift", "type": 1, "env_kwargs": {"control_freq": 20}})
        data.attrs["total"] = sum(lengths)
        demos = []
        for i, t in enumerate(lengths):
            name = f"demo_{i * 2 + 1}"  # robomimic's numbers need not be contiguous
            demos.append(name)
            demo = data.create_group(name)
            demo.attrs["num_samples"] = t
            joints = np.cumsum(rng.normal(size=(t + 1, 7)), axis=0).astype(dtype)
            eef = rng.normal(size=(t + 1, 3)).astype(dtype)
            demo["actions"] = rng.uniform(-1, 1, size=(t, 7)).astype(dtype)
            demo["obs/robot0_joint_pos"] = joints[:-1]
            demo["obs/robot0_eef_pos"] = eef[:-1]
            demo["obs/object"] = rng.normal(size=(t, 2, 2)).astype(dtype)
            if next_obs:
                demo["next_obs/robot0_joint_pos"] = joints[1:]
                demo["next_obs/robot0_eef_pos"] = eef[1:]
            demo.attrs["operator"] = operators[i % 2]
        f["mask/train"] = np.array(demos[:3], dtype="S")
        f["mask/valid"] = np.array(demos[3:], dtype="S")
        f[f"mask/{operators[0]}"] = np.array(demos[0::2], dtype="S")
        f[f"mask/{operators[1]}"] = np.array(demos[1::2], dtype="S")
    return demos


def test_import_maps_the_layout(tmp_path):
    demos = write_robomimic(tmp_path / "low_dim.hdf5")
    d = hpn.import_robomimic(tmp_path / "low_dim.hdf5", state=["obs/robot0_joint_pos", "obs/robot0_eef_pos"],
                             command=["obs/object"], operator_from="mask:operator")
    assert d.world == "robomimic" and d.num_episodes == 4 and len(d) == 12 + 9 + 15 + 10
    assert d.state_names[:2] == ["robot0_joint_pos[0]", "robot0_joint_pos[1]"] and len(d.state_names) == 10
    assert d.command_names == [f"object[{i}]" for i in range(4)]  # (T, 2, 2) flattened
    assert d.operator_names == ["better_operator_1", "okay_operator_2"]
    with h5py.File(tmp_path / "low_dim.hdf5", "r") as f:
        first = f["data/demo_1"]
        z = np.hstack([first["obs/robot0_joint_pos"][()], first["obs/robot0_eef_pos"][()]])
        zn = np.hstack([first["next_obs/robot0_joint_pos"][()], first["next_obs/robot0_eef_pos"][()]])
        rows = d.episode == 1
        np.testing.assert_array_equal(d.states[rows], z.astype(np.float64))  # float32 read exactly
        np.testing.assert_array_equal(d.next_states[rows], zn.astype(np.float64))
        np.testing.assert_array_equal(d.actions[rows], first["actions"][()].astype(np.float64))
    assert sorted(set(d.episode)) == [1, 3, 5, 7]
    assert d.masks["train"] == [1, 3, 5] and d.masks["valid"] == [7]
    # The same from the operator attribute and from a map.
    by_attribute = hpn.import_robomimic(tmp_path / "low_dim.hdf5", state=["obs/robot0_joint_pos"],
                                        operator_from="operator")
    np.testing.assert_array_equal(by_attribute.operator, d.operator)
    by_map = hpn.import_robomimic(tmp_path / "low_dim.hdf5", state=["obs/robot0_joint_pos"],
                                  operator_from={name: [10, 2][i % 2] for i, name in enumerate(demos)})
    assert by_map.operator_names == ["2", "10"]  # integer names in numeric order
    assert by_attribute.command_names == ["constant"] and (by_attribute.commands == 1).all()
    # Written and read back, masks included.
    hpn.write_dataset(d, tmp_path / "hpn.h5")
    back = hpn.read_dataset(tmp_path / "hpn.h5")
    assert back.masks == d.masks
    np.testing.assert_array_equal(back.states, d.states)


def test_without_next_obs_the_following_step_is_the_successor(tmp_path):
    write_robomimic(tmp_path / "plain.hdf5", next_obs=False, dtype=np.float64)
    d = hpn.import_robomimic(tmp_path / "plain.hdf5", state=["obs/robot0_joint_pos"], dt=0.1)
    assert len(d) == (12 - 1) + (9 - 1) + (15 - 1) + (10 - 1)
    same = d.episode[1:] == d.episode[:-1]
    np.testing.assert_array_equal(d.next_states[:-1][same], d.states[1:][same])


def test_import_refuses_what_it_cannot_map(tmp_path):
    write_robomimic(tmp_path / "low_dim.hdf5")
    with pytest.raises(hpn.DatasetError, match="obs/gripper.*episode 1|episode 1.*obs/gripper"):
        hpn.import_robomimic(tmp_path / "low_dim.hdf5", state=["obs/gripper"])
    with pytest.raises(hpn.DatasetError, match="exactly one"):
        hpn.import_robomimic(tmp_path / "low_dim.hdf5", state=["obs/robot0_joint_pos"], operator_from="mask:a")  # train and an operator mask
    with h5py.File(tmp_path / "low_dim.hdf5", "a") as f:
        f["data/demo_3/obs/robot0_joint_pos"][2, 1] = np.nan
        del f["data"].attrs["env_args"]
    with pytest.raises(hpn.DatasetError, match="pass dt="):
        hpn.import_robomimic(tmp_path / "low_dim.hdf5", state=["obs/robot0_joint_pos"])
    with pytest.raises(hpn.DatasetError, match="episode 3"):
        hpn.import_robomimic(tmp_path / "low_dim.hdf5", state=["obs/robot0_joint_pos"], dt=0.05)
    with pytest.raises(ValueError, match="mask:"):
        hpn.import_robomimic(tmp_path / "low_dim.hdf5", state=["obs/robot0_joint_pos"], operator_from="mask:", dt=0.05)
    with h5py.File(tmp_path / "low_dim.hdf5", "a") as f:
        f.copy("data/demo_1", "data/demo_01")  # the same episode number twice
    with pytest.raises(hpn.DatasetError, match="demo_1.*same episode|same episode.*demo_1"):
        hpn.import_robomimic(tmp_path / "low_dim.hdf5", state=["obs/robot0_joint_pos"], dt=0.05)
    generated = hpn.generate("arm7", seed=0, operators=2, tasks=1, episodes=1, steps=5)
    hpn.write_dataset(generated, tmp_path / "arm7.h5")
    with pytest.raises(hpn.DatasetError, match="hpn dataset already"):
        hpn.import_robomimic(tmp_path / "arm7.h5", state=["obs/state"])


def test_cli_import(tmp_path, tool):
    write_robomimic(tmp_path / "low_dim.hdf5")
    subprocess.run([tool, "import", "robomimic", str(tmp_path / "low_dim.hdf5"), "--state",
                    "obs/robot0_joint_pos", "--operator-from", "mask:operator", "--out", str(tmp_path / "out.h5"),
                    "-q"], check=True)
    d = hpn.read_dataset(tmp_path / "out.h5")
    assert d.num_operators == 2 and abs(hpn.read_dataset(tmp_path / "out.h5").num_episodes - 4) == 0
    bad = subprocess.run([tool, "import", "robomimic", str(tmp_path / "low_dim.hdf5"), "--state", "obs/nope",
                          "--out", str(tmp_path / "bad.h5")], capture_output=True, text=True)
    assert bad.returncode != 0 and bad.stderr.count("\n") == 1 and "obs/nope" in bad.stderr
    assert not (tmp_path / "bad.h5").exists()


def test_hpn_files_open_as_robomimic_datasets(tmp_path):
    """The accesses robomimic's get_dataset_info script and SequenceDataset make, on an hpn file."""
    data = hpn.generate("arm7", seed=1, operators=2, tasks=1, episodes=2, steps=8)
    train, valid, _ = data.split(by="episode", test_fraction=0.25, seed=0)
    data = data.with_masks({"train": sorted(set(train.episode)), "valid": sorted(set(valid.episode))})
    hpn.write_dataset(data, tmp_path / "arm7.h5")
    with h5py.File(tmp_path / "arm7.h5", "r") as f:
        env_meta = json.loads(f["data"].attrs["env_args"])
        assert env_meta["env_name"] == "hpn.arm7" and "env_kwargs" in env_meta
        demos = sorted(f["data"].keys())
        order = np.argsort([int(name[5:]) for name in demos])
        demos = [demos[i] for i in order]
        assert len(demos) == data.num_episodes
        for name in demos:
            demo = f[f"data/{name}"]
            t = demo.attrs["num_samples"]
            for key in ("actions", "rewards", "dones", "obs/state", "next_obs/state"):
                assert demo[key].shape[0] == t, key
            assert demo["dones"][-1] == 1 and demo["dones"][:-1].sum() == 0
            np.testing.assert_array_equal(demo["obs/state"][()], demo["states"][()])
        train_demos = sorted(elem.decode("utf-8") for elem in np.array(f["mask/train"]))
        valid_demos = sorted(elem.decode("utf-8") for elem in np.array(f["mask/valid"]))
        assert not set(train_demos) & set(valid_demos)
        assert len(train_demos) + len(valid_demos) == len(demos)
    assert hpn.read_dataset(tmp_path / "arm7.h5").masks == data.masks
    with pytest.raises(hpn.DatasetError, match="episode 999"):
        data.with_masks({"train": [999]})
    # Splits keep each mask's episodes that are left.
    left, right, _ = data.split(by="episode", test_fraction=0.5, seed=3)
    for part in (left, right):
        kept = set(part.episode)
        assert {name: set(ids) for name, ids in part.masks.items()} == {
            name: set(ids) & kept for name, ids in data.masks.items()}
    # With masks, an episode id must name one episode.
    z = np.zeros((4, 2))
    twice = hpn.Dataset.from_arrays(z, z, z, z, operator=[0, 0, 0, 0], episode=[0, 1, 0, 0])
    with pytest.raises(hpn.DatasetError, match="two episodes have this id"):
        twice.with_masks({"train": [0]})
