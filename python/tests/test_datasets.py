"""hpn's datasets from Python: drawn, written, read, built from arrays, and refused."""
import numpy as np
import pytest

import hpn


@pytest.fixture(scope="module")
def arm7():
    return hpn.generate("arm7", seed=3, operators=3, tasks=2, episodes=2, steps=20)


def test_fields_are_rows_per_transition(arm7):
    n = 3 * 2 * 2 * 20
    assert len(arm7) == n
    assert arm7.states.shape == (n, 7) and arm7.actions.shape == (n, 7) and arm7.next_states.shape == (n, 7)
    assert arm7.operator.shape == (n,) and set(arm7.operator) == {0, 1, 2}
    assert arm7.num_episodes == 12 and arm7.num_operators == 3 and arm7.world == "arm7"
    # Within an episode, z' of step t is z of step t + 1.
    same_episode = arm7.episode[1:] == arm7.episode[:-1]
    np.testing.assert_array_equal(arm7.next_states[:-1][same_episode], arm7.states[1:][same_episode])
    with pytest.raises(ValueError):
        arm7.states[0, 0] = 1.0  # read-only views


def test_same_seed_same_data_and_the_stack_world():
    a = hpn.generate("arm7", seed=5, operators=2, tasks=1, episodes=1, steps=10)
    b = hpn.generate("arm7", seed=5, operators=2, tasks=1, episodes=1, steps=10)
    np.testing.assert_array_equal(a.actions, b.actions)
    s = hpn.generate("stack", seed=1, operators=2, tasks=1, episodes=1, steps=15)
    assert s.world == "stack" and len(s) == 2 * 15
    with pytest.raises(ValueError, match="world"):
        hpn.generate("moon")


@pytest.mark.parametrize("suffix", [".h5", ".csv"])
def test_write_then_read_is_the_same_dataset(arm7, tmp_path, suffix):
    path = tmp_path / ("d" + suffix)
    hpn.write_dataset(arm7, path)
    back = hpn.read_dataset(path)
    for field in ("states", "actions", "next_states", "commands", "operator", "episode", "task"):
        np.testing.assert_array_equal(getattr(back, field), getattr(arm7, field), err_msg=field)
    assert back.operator_names == arm7.operator_names


def test_from_arrays_builds_episodes_from_runs_of_one_id(tmp_path):
    rng = np.random.default_rng(0)
    z = rng.normal(size=(6, 2))
    d = hpn.Dataset.from_arrays(z, rng.normal(size=(6, 2)), z + 0.1, np.zeros((6, 1)),
                                operator=[0, 0, 0, 1, 1, 1], episode=[7, 7, 7, 9, 9, 9])
    assert d.num_episodes == 2 and d.num_operators == 2
    np.testing.assert_array_equal(d.states, z)
    hpn.write_dataset(d, tmp_path / "mine.h5")
    np.testing.assert_array_equal(hpn.read_dataset(tmp_path / "mine.h5").next_states, z + 0.1)


def test_bad_input_raises_with_what_and_where(tmp_path):
    (tmp_path / "not.h5").write_text("hello")
    with pytest.raises(hpn.DatasetError) as error:
        hpn.read_dataset(tmp_path / "not.h5")
    assert "not.h5" in str(error.value) and isinstance(error.value, ValueError)
    z = np.zeros((3, 2))
    with pytest.raises(ValueError, match="operator"):
        hpn.Dataset.from_arrays(z, z, z, z, operator=[0, 0], episode=[0, 0, 0])
    z[1, 0] = np.nan
    with pytest.raises(hpn.DatasetError, match="states"):
        hpn.Dataset.from_arrays(z, z, z, z, operator=[0, 0, 0], episode=[0, 0, 0])
    # An id is not a size: 10**9 operators are refused at once, not allocated.
    z = np.zeros((3, 2))
    with pytest.raises(ValueError, match="operator id 1000000000 is not below the number of rows"):
        hpn.Dataset.from_arrays(z, z, z, z, operator=[0, 10**9, 0], episode=[0, 1, 2])
    # Episodes that share an id (0, 1, 0) do not read back: refused when written.
    z = np.zeros((3, 2))
    twice = hpn.Dataset.from_arrays(z, z, z, z, operator=[0, 0, 0], episode=[0, 1, 0])
    for name in ("twice.csv", "twice.h5"):
        with pytest.raises(hpn.DatasetError, match="two episodes have this id"):
            hpn.write_dataset(twice, tmp_path / name)
        assert not (tmp_path / name).exists()


def test_split_keeps_whole_groups_and_depends_on_the_seed_alone(arm7):
    train, test, held_out = arm7.split(by="operator", test_fraction=0.34, seed=4)
    assert len(held_out) == 1 and set(test.operator) == set(held_out)
    assert not set(train.operator) & set(held_out) and len(train) + len(test) == len(arm7)
    again = arm7.split(by="operator", test_fraction=0.34, seed=4)
    assert again[2] == held_out
    train_e, test_e, episodes = arm7.split(by="episode", test_fraction=0.25, seed=1)
    assert set(test_e.episode) == set(episodes) and len(episodes) == 3
    with pytest.raises(ValueError, match="by"):
        arm7.split(by="camera")


def test_generate_takes_arm7_difficulty_and_records_it():
    subtle = hpn.generate("arm7", seed=1, operators=2, tasks=1, episodes=1, steps=10, habit_preset="subtle")
    assert subtle.world_config["habit_preset"] == "subtle"
    droid = hpn.generate("arm7", seed=1, operators=2, tasks=1, episodes=1, steps=10, preset="droid-like")
    assert droid.world_config["preset"] == "droid-like"
    assert droid.world_config["state_noise"] > 0
    custom = hpn.generate("arm7", seed=1, operators=2, tasks=1, episodes=1, steps=10, habit_spread=0.5)
    assert custom.world_config["habit_preset"] == "custom"
    with pytest.raises(ValueError, match="habit_spread"):
        hpn.generate("arm7", seed=1, operators=2, tasks=1, episodes=1, steps=10, habit_spread=2.0)
    with pytest.raises(ValueError, match="arm7"):
        hpn.generate("stack", seed=1, operators=2, tasks=1, episodes=1, steps=10, habit_preset="subtle")
