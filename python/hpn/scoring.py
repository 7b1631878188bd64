"""Reverse scoring from Python: hpn's scorer on hpn models (``score``), and hpn's
posterior analysis of log-likelihoods computed with any model (``posterior_metrics``).

Both return a report as a dict with the keys and nesting of ``hpn score``'s JSON report
(docs/method.md): ``r["mass_gt"]["correct_habit"]``, ``r["mass_lift"]``,
``r["habit_specific_lift"]``, ``r["win_rate"]``, ``r["win_matrix"]``, ``r["top1"]``, ...
"""
import inspect
import os
import warnings

import numpy as np

from . import _hpn


def _load(value, kind):
    """A dataset or model given as an object or a path, and the path for the report."""
    if isinstance(value, (str, os.PathLike)):
        loader = {"data": _hpn.read_dataset, "dynamics": _hpn.DynamicsModel.load,
                  "habits": _hpn.HabitModel.load}[kind]
        return loader(value), os.fspath(value)
    return value, "<memory>"


def score(data, dynamics, habits, *, pooled_habits=None, state_prior=None, seeds=(0,), quiet=False, **options):
    """Scores candidate pasts of ``data``'s transitions with f and g, as ``hpn score``.

    data, dynamics, habits and pooled_habits are hpn objects (Dataset, DynamicsModel,
    HabitModel) or paths to their files; state_prior is the path of a state prior file
    (``hpn train state-prior``), or None for a uniform one. ``options`` are hpn score's scoring
    options, from the table its flags come from (dashes as underscores; ``lam`` is
    ``--lambda``), with their defaults and checks: candidates, generators (a comma list or
    a sequence of names), trials, lam, ambiguity_scale, ... (this function's signature
    lists every one with its default; ``--physics flow``: use ``hpn.run("score", ...)``).
    An unknown keyword or a value of the wrong type is a TypeError, a value the checks
    refuse a ValueError.
    Returns the report (kind "score") as a dict; a progress bar on stderr unless quiet.
    """
    data, data_path = _load(data, "data")
    dynamics, dynamics_path = _load(dynamics, "dynamics")
    habits, habits_path = _load(habits, "habits")
    pooled_path = ""
    if pooled_habits is not None:
        pooled_habits, pooled_path = _load(pooled_habits, "habits")
    sources = {"data": data_path, "dynamics": dynamics_path, "habits": habits_path,
               "pooled_habits": pooled_path, "state_prior": "" if state_prior is None else os.fspath(state_prior)}
    report = _hpn._score(data, dynamics, habits, pooled_habits, sources, list(seeds), options, quiet)
    for text in report.get("warnings", []):
        warnings.warn(f"hpn.score: {text}", RuntimeWarning, stacklevel=2)  # the calibration guard
    return report


def draw_candidates(data, dynamics, *, pooled_habits=None, seed=0, **options):
    """The candidate pasts ``hpn score`` draws for one seed, as arrays, for scoring them
    with any model (then hpn.posterior_metrics). Options as score's (candidates,
    generators, trials, ambiguity_scale, ...); the feasible generator solves inverse
    dynamics with ``dynamics``, the map generator needs ``pooled_habits``.

    Returns a dict: states (T, M, dim z) and actions (T, M, dim a) of every candidate,
    true_index (T,), generator (T, M) labels ("truth" at the truth), target (T,) (the
    trial's row in ``data``), next_states (T, dim z), commands (T, dim u), operator
    (T,), episode (T,). hpn's own models scored on these sets give hpn score's figures
    for that seed.
    """
    data, _ = _load(data, "data")
    dynamics, _ = _load(dynamics, "dynamics")
    if pooled_habits is not None:
        pooled_habits, _ = _load(pooled_habits, "habits")
    drawn = _hpn._draw_candidates(data, dynamics, pooled_habits, seed, options)
    target = drawn["target"]
    drawn.update(next_states=data.next_states[target], commands=data.commands[target],
                 operator=data.operator[target], episode=data.episode[target])
    return drawn


def _indices(values, name, count=None):
    """An integer array (T,), refused unless its entries are integers that fit int32."""
    array = np.asarray(values)
    if array.ndim != 1 or (count is not None and array.shape[0] != count):
        raise ValueError(f"posterior_metrics: {name} is {array.shape}, but must be "
                         f"({count if count is not None else 'T'},): one per trial")
    if array.size and not np.issubdtype(array.dtype, np.integer):
        raise ValueError(f"posterior_metrics: {name} must hold integers, not {array.dtype}")
    if array.size and (array.min() < -2**31 or array.max() >= 2**31):
        raise ValueError(f"posterior_metrics: {name} has {array.max() if array.max() >= 2**31 else array.min()}, "
                         "beyond the int32 range of an index")
    return array.astype(np.int64)


def posterior_metrics(log_physics, log_habit, true_index, operator, *, log_pooled=None,
                      mahalanobis2=None, generator=None, episode=None, lam=None, state_dim=None,
                      feasible_probability=None, bootstrap=None, interval_level=None):
    """hpn's posterior metrics of candidate pasts scored by any model.

    T trials, each a candidate set of M pasts with the truth at ``true_index[t]``:

      log_physics   (T, M)     l_phys = log p(z' | z_m, a_m) of each candidate
      log_habit     (T, M, K)  l_hab = log p(a_m | z_m, u, operator k), every operator k
      true_index    (T,)       the truth's slot
      operator      (T,)       the true operator, in 0..K-1
      log_pooled    (T, M)     a pooled prior's l_hab (gives habit_specific_lift)
      mahalanobis2  (T, M)     f's squared Mahalanobis distances |(f(z, a) - z') / sigma|^2
                               (gives gt_feasible and effective_chance; needs state_dim)
      generator     (T, M)     each slot's generator label (str or int; the truth's slot
                               is ignored): gives by_generator, each generator's
                               candidates scored with the truth
      episode       (T,)       each trial's episode: gives operator identification
                               (argmax_k of the summed l_hab(m*; k) over an episode's
                               trials) and bootstrap intervals over episodes (without it
                               each trial is resampled alone)

    p_P(m) = softmax_m (l_phys + lam * l_hab) per prior P, as hpn's scorer. lam (1),
    feasible_probability (0.99, the coverage of F), bootstrap (1000 resamples) and
    interval_level (0.95) default to hpn score's. Returns the report (kind
    "posterior_metrics") as a dict with hpn score's keys and nesting. Operator
    identification sums over the trials given (hpn score's over every transition of a
    test episode), so the two differ where trials do not cover the episodes.
    Raises ValueError naming the trial and candidate for NaN, Inf or sizes that disagree.
    """
    log_physics = np.asarray(log_physics, dtype=np.float64)
    count = log_physics.shape[0] if log_physics.ndim == 2 else None
    true_index = _indices(true_index, "true_index", count)
    operator = _indices(operator, "operator", count)
    if episode is not None:
        episode = np.asarray(episode)
        if episode.ndim != 1 or not np.issubdtype(episode.dtype, np.integer):
            raise ValueError("posterior_metrics: episode must be (T,) integers: one per trial")
    codes, names = None, []
    if generator is not None:
        labels = np.asarray(generator)
        if labels.shape != log_physics.shape:
            raise ValueError(f"posterior_metrics: generator is {labels.shape}, but must be "
                             f"{log_physics.shape} like log_physics")
        if true_index.size and (true_index.min() < 0 or true_index.max() >= labels.shape[1]):
            raise ValueError(f"posterior_metrics: true_index must be in 0..{labels.shape[1] - 1} (a candidate slot)")
        # Generators in order of first appearance; the truth's slot belongs to none.
        truth = np.zeros(labels.shape, dtype=bool)
        truth[np.arange(labels.shape[0]), true_index] = True
        codes = np.full(labels.shape, -1, dtype=np.int64)
        for label in labels[~truth]:
            if str(label) not in names:
                names.append(str(label))
        index = {name: i for i, name in enumerate(names)}
        for (t, m), label in np.ndenumerate(labels):
            if not truth[t, m]:
                codes[t, m] = index[str(label)]
    return _hpn._posterior_metrics(log_physics, log_habit, true_index, operator, log_pooled,
                                   mahalanobis2, codes, names, episode, lam, state_dim,
                                   feasible_probability, bootstrap, interval_level)


def _with_scoring_keywords(function):
    """The function's signature with the scoring table's keywords and defaults in place of
    **options, so help() and editors show them."""
    signature = inspect.signature(function)
    fixed = [p for p in signature.parameters.values() if p.kind != inspect.Parameter.VAR_KEYWORD]
    scoring = [inspect.Parameter(name, inspect.Parameter.KEYWORD_ONLY, default=default)
               for name, default, _ in _hpn._scoring_keywords()]
    function.__signature__ = signature.replace(parameters=fixed + scoring)
    return function


score = _with_scoring_keywords(score)
draw_candidates = _with_scoring_keywords(draw_candidates)
