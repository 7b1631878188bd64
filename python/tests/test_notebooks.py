"""The Python notebooks (notebooks_py/) run end to end in --quick mode and write their
reports. They need PyTorch: without it pytest says they were skipped and why."""
import json
import os
import subprocess
import sys

import pytest

from conftest import SOURCE_DIR

pytest.importorskip("torch", reason="PyTorch is not installed (scripts/install_deps.sh --with-torch)")


def test_torch_models_notebook_quick(tmp_path):
    env = dict(os.environ)
    subprocess.run([sys.executable, str(SOURCE_DIR / "notebooks_py" / "torch_models.py"), "--quick",
                    "--out", str(tmp_path)], check=True, env=env, capture_output=True)
    report = json.loads((tmp_path / "report.json").read_text())
    run = report["runs"][0]
    assert run["conversion"]["max_abs_torch_vs_hpn"] < 1e-6 and run["conversion"]["max_abs_round_trip"] < 1e-6
    for family in ("torch", "hpn"):
        assert run[family]["hpn_format"] == "hpn.report.posterior_metrics"
        assert 0.0 <= run[family]["win_rate"] <= 1.0
    assert "| win_rate |" in (tmp_path / "report.md").read_text()
