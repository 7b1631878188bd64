"""Reads an hpn HDF5 dataset with h5py and numpy only, as a user without hpn would."""
import json
import os
import subprocess
import sys
import tempfile

import h5py
import numpy as np

with tempfile.TemporaryDirectory() as folder:
    path = os.path.join(folder, "d.h5")
    subprocess.run([os.environ["HPN_TOOL"], "generate", "--seed", "2", "--out", path,
                    "--operators", "3", "--tasks", "2", "--episodes", "2", "--steps", "20",
                    "--quiet"], check=True)
    with h5py.File(path, "r") as f:
        assert f.attrs["hpn_format"] == "hpn.dataset"
        assert f.attrs["format_version"] == 2
        assert list(f.attrs["state_names"])[0] == "joint0"
        config = json.loads(f.attrs["world_config"])
        assert config["num_operators"] == 3
        num_episodes = int(f["data"].attrs["num_episodes"])
        assert num_episodes == 12
        total = 0
        for i in range(num_episodes):
            demo = f[f"data/demo_{i}"]
            states = demo["states"][:]
            assert states.shape == (20, 7), states.shape
            assert demo["commands"].shape == (20, 4)
            assert np.array_equal(states[1:], demo["next_states"][:-1])
            assert 0 <= demo.attrs["operator_id"] < 3
            total += int(demo.attrs["num_samples"])
        assert total == int(f["data"].attrs["total"]) == 240
        assert "success" not in f["data/demo_0"].attrs  # arm7 has no notion of success
    # The stack world records each episode's success as an attribute.
    path = os.path.join(folder, "s.h5")
    subprocess.run([os.environ["HPN_TOOL"], "generate", "--world", "stack", "--seed", "1", "--out", path,
                    "--operators", "2", "--tasks", "1", "--episodes", "1", "--quiet"], check=True)
    with h5py.File(path, "r") as f:
        assert f.attrs["world"] == "stack"
        demo = f["data/demo_0"]
        assert demo["states"].shape == (200, 29)
        assert demo["actions"].shape == (200, 8)
        assert demo.attrs["success"] in (0, 1)
        assert json.loads(f.attrs["world_config"])["mjcf"].startswith("<!--")
print("h5py read the dataset")
sys.exit(0)
