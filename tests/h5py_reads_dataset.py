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
        assert f.attrs["format_version"] == 3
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
    # Rendered frames: (T + 1, H, W, 3) uint8 per camera, one frame per chunk, and c per frame.
    path = os.path.join(folder, "p.h5")
    subprocess.run([os.environ["HPN_TOOL"], "generate", "--seed", "4", "--out", path, "--operators", "2",
                    "--tasks", "1", "--episodes", "1", "--steps", "6", "--render", "cam0,cam1",
                    "--image-size", "16", "--quiet"], check=True)
    with h5py.File(path, "r") as f:
        assert list(f.attrs["cameras"]) == ["cam0", "cam1"]
        obs = f["data/demo_1/obs"]
        rgb = obs["cam1_rgb"]
        assert rgb.shape == (7, 16, 16, 3) and rgb.dtype == np.uint8, (rgb.shape, rgb.dtype)
        assert rgb.chunks == (1, 16, 16, 3) and rgb.compression == "gzip"
        nuisance = obs["cam1_nuisance"]
        assert nuisance.shape == (7, len(nuisance.attrs["names"])) and nuisance.dtype == np.float64
        assert list(nuisance.attrs["names"]) == list(f.attrs["nuisance_names"])
        assert rgb[:].std() > 1.0  # a picture, not a blank
        assert json.loads(f.attrs["render_config"])["image_size"] == 16
print("h5py read the dataset")
sys.exit(0)
