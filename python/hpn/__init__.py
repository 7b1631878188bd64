"""hpn from Python: reverse scoring for robot world models (habit, physics, nuisance).

Datasets, models and scoring, numpy-first: arrays are (N, D), one row per sample.

    import hpn
    ds = hpn.generate("arm7", seed=0, episodes=2)          # as `hpn generate`
    train, test, _ = ds.split(by="episode", test_fraction=0.25, seed=0)
    f = hpn.train_dynamics(train, seed=0)                   # as `hpn train dynamics`
    g = hpn.train_habit(train, seed=0)                      # per operator
    report = hpn.score(test, f, g, candidates=16, trials=200)   # `hpn score`'s report
    report["mass_lift"], report["win_rate"]

    # Any model's log-likelihoods of candidate pasts get hpn's posterior analysis:
    r = hpn.posterior_metrics(log_physics, log_habit, true_index, operator)

    f.predict(states, actions); g.log_likelihood(states, commands, actions)   # (N, K)
    f.save("f.json"); hpn.DynamicsModel.load("f.json")
    hpn.models.from_torch(net, kind="residual", ...); hpn.models.to_torch(f)
    demos = hpn.import_robomimic("low_dim.hdf5", state=["obs/robot0_joint_pos"])

    flow = hpn.FlowModel.load("flow.json")                  # hpn flow train's model
    x = flow.sample(count=1000, seed=0); flow.logp(x)

    # Every study of the CLI (the hpn executable, hpn.tool()), its report as a dict:
    hpn.run("intervene", data="test.h5", dynamics="f.json")["ratios"]["shuffle"]

hpn.set_threads(1) caps the threads hpn uses (HPN_NUM_THREADS at import does the same);
no result depends on the count. Fields of a Dataset are read-only views. Errors in files are hpn.DatasetError (a
ValueError) with the message the CLI prints; bad arguments are ValueError. Long calls
release the GIL and show a progress bar on stderr unless quiet=True.
"""
from ._hpn import (Dataset, DatasetError, DynamicsModel, FlowModel, HabitModel, generate, import_robomimic,
                   read_dataset, set_threads, threads, train_dynamics, train_habit, write_dataset)
from . import models
from .commands import run, tool
from .scoring import draw_candidates, posterior_metrics, score

__all__ = ["Dataset", "DatasetError", "DynamicsModel", "FlowModel", "HabitModel", "draw_candidates", "generate", "import_robomimic", "models",
           "posterior_metrics", "read_dataset", "run", "score", "set_threads", "threads", "tool", "train_dynamics", "train_habit",
           "write_dataset"]
