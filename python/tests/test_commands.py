"""The CLI's commands from Python (hpn.run) and flows as numpy (hpn.FlowModel): the same
reports and samples as the hpn tool, errors as Python exceptions."""
import json
import pathlib
import subprocess

import numpy as np
import pytest

import hpn


def test_run_returns_the_commands_report(world, trained, tmp_path, report_problems):
    _, test = world
    f, _, _ = trained
    hpn.write_dataset(test, tmp_path / "test.h5")
    f.save(tmp_path / "f.json")
    r = hpn.run("intervene", data=tmp_path / "test.h5", dynamics=tmp_path / "f.json", seeds=[0, 1], quiet=True)
    assert r["hpn_format"] == "hpn.report.intervene" and r["num_seeds"] == 2
    assert r["ratios"]["shuffle"] > 0
    (tmp_path / "r.json").write_text(json.dumps(r))
    assert report_problems(tmp_path / "r.json") == []
    # A model-writing command returns None and leaves its file.
    assert hpn.run("train dynamics", data=tmp_path / "test.h5", out=tmp_path / "f2.json", epochs=1,
                   hidden=[8], quiet=True) is None
    assert hpn.DynamicsModel.load(tmp_path / "f2.json").state_dim == 7
    with pytest.raises(ValueError, match=r"unrecognised option '--lr'.*hpn intervene --help"):
        hpn.run("intervene", data=tmp_path / "test.h5", dynamics=tmp_path / "f.json", lr=3)
    with pytest.raises(hpn.DatasetError, match="no such file"):
        hpn.run("intervene", data=tmp_path / "none.h5", dynamics=tmp_path / "f.json")
    with pytest.raises(ValueError, match="unknown command 'teleport'"):
        hpn.run("teleport")
    # A value the checks refuse is a ValueError too.
    with pytest.raises(ValueError, match="hidden"):
        hpn.run("train dynamics", data=tmp_path / "test.h5", out=tmp_path / "f3.json", hidden="8,-3", quiet=True)
    # Commands without a report or without --out run as they are.
    assert hpn.run("info", tmp_path / "test.h5") is None


def test_run_finds_the_built_tool_without_hpn_tool(monkeypatch, tool):
    """hpn.run runs the hpn executable: $HPN_TOOL, else the one the build (or the install)
    put beside the package."""
    monkeypatch.delenv("HPN_TOOL", raising=False)
    assert pathlib.Path(hpn.tool()).samefile(tool)
    with pytest.raises(ValueError, match="unknown command 'teleport'"):
        hpn.run("teleport")


def test_flow_samples_and_densities_match_the_cli(tmp_path, tool):
    hpn.run("flow train", target="moons", iterations=60, hidden=[16, 16], out=tmp_path / "flow.json",
            quiet=True)
    flow = hpn.FlowModel.load(tmp_path / "flow.json")
    assert flow.state_dim == 2 and flow.condition_dim == 0
    x = flow.sample(count=50, seed=3, rtol=1e-6, atol=1e-6)
    subprocess.run([tool, "flow", "sample", "--model", str(tmp_path / "flow.json"), "--count", "50", "--seed", "3",
                    "--rtol", "1e-6", "--atol", "1e-6", "--out", str(tmp_path / "x.csv"), "-q"], check=True)
    np.testing.assert_allclose(x, np.loadtxt(tmp_path / "x.csv", delimiter=",", skiprows=1), rtol=0, atol=1e-12)
    log_p = flow.logp(x)
    subprocess.run([tool, "flow", "logp", "--model", str(tmp_path / "flow.json"), "--points", str(tmp_path / "x.csv"),
                    "--out", str(tmp_path / "logp.csv"), "-q"], check=True)
    cli = np.loadtxt(tmp_path / "logp.csv", delimiter=",", skiprows=1)
    np.testing.assert_allclose(log_p, cli if cli.ndim == 1 else cli[:, -1], rtol=1e-9, atol=1e-9)
    with pytest.raises(ValueError, match="count"):
        flow.sample()
    with pytest.raises(ValueError, match=r"points is \(4, 3\)"):
        flow.logp(np.zeros((4, 3)))


def test_conditional_flow_samples_are_the_clis_minus_z(world, tmp_path, tool):
    """A physics flow samples y = z' - z given c = [z, a]: the CLI's --data samples are
    those plus z."""
    _, test = world
    small = test.split(by="episode", test_fraction=0.2, seed=0)[1]
    hpn.write_dataset(small, tmp_path / "small.h5")
    hpn.run("flow train", data=tmp_path / "small.h5", iterations=30, hidden=[16], out=tmp_path / "physics.json",
            quiet=True)
    flow = hpn.FlowModel.load(tmp_path / "physics.json")
    assert flow.condition_dim == 14
    y = flow.sample(conditions=np.hstack([small.states, small.actions]), seed=5)
    subprocess.run([tool, "flow", "sample", "--model", str(tmp_path / "physics.json"), "--data",
                    str(tmp_path / "small.h5"), "--seed", "5", "--out", str(tmp_path / "z.csv"), "-q"], check=True)
    np.testing.assert_allclose(y + small.states, np.loadtxt(tmp_path / "z.csv", delimiter=",", skiprows=1),
                               rtol=0, atol=1e-12)
    with pytest.raises(ValueError, match="conditions"):
        flow.sample(count=3)
