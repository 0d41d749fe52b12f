"""Vector envs: ltldmp.sim.make_vec's shapes and dtypes, seeding, next-step
autoreset, the sync and subprocess variants giving bit-identical results, worker errors raised
in the parent with the worker's traceback, close; and pickling of PourEnv / ReachEnv."""

import copy
import gc
import pickle

import numpy as np
import pytest

import ltldmp
from ltldmp.sim import PourEnv, ReachEnv, make_vec
from ltldmp.vector import SubprocVectorEnv, SyncVectorEnv, merge_infos


def hands_vec(reach_scene, n, vectorization="sync", **kwargs):
    return make_vec("reach", n, vectorization=vectorization, scene=reach_scene,
                    carrier="floating_hands", **kwargs)


def actions_of(envs, steps, seed=0):
    rng = np.random.default_rng(seed)
    start = np.array([0.5, 0.3, 0.0, 0.0, 0.0, 0.0])
    return [start + rng.uniform(-0.05, 0.05, size=(envs.num_envs, 6)) for _ in range(steps)]


# --- shapes, dtypes, seeding ---------------------------------------------------------------
def test_shapes_dtypes_and_spaces(reach_scene):
    with hands_vec(reach_scene, 3, seed=4) as envs:
        assert isinstance(envs, SyncVectorEnv) and envs.num_envs == 3
        assert envs.single_observation_space.shape == (18,)
        assert envs.single_action_space.shape == (6,)
        assert envs.observation_space.shape == (3, 18) and envs.action_space.shape == (3, 6)
        assert np.array_equal(envs.action_space.low[2], ltldmp.sim.WORKSPACE_LOW)
        assert envs.metadata["autoreset_mode"] == "next-step"
        obs, infos = envs.reset(seed=5)
        assert obs.shape == (3, 18) and obs.dtype == np.float64 and obs in envs.observation_space
        assert infos["seed"].tolist() == [5, 6, 7] and infos["seed"].dtype == np.int64
        assert infos["_seed"].tolist() == [True] * 3
        obs, rewards, terminated, truncated, infos = envs.step(envs.action_space.sample())
        assert obs.shape == (3, 18) and obs.dtype == np.float64
        assert rewards.shape == (3,) and rewards.dtype == np.float64
        assert terminated.dtype == np.bool_ and truncated.dtype == np.bool_
        assert terminated.shape == truncated.shape == (3,)
        assert infos["steps"].tolist() == [1, 1, 1] and infos["time_s"].dtype == np.float64
        assert infos["issues"].dtype == object and infos["action_clipped"].dtype == np.bool_
        assert "seed" not in infos  # only reset's info has it


def test_env_i_is_seeded_with_seed_plus_i(reach_scene):
    with hands_vec(reach_scene, 2, seed=10) as envs:
        obs, infos = envs.reset()  # the constructors' seeds: 10 and 11
        assert infos["seed"].tolist() == [10, 11]
        obs, infos = envs.reset(seed=[3, None])
        assert infos["seed"][0] == 3
        with ReachEnv(scene=reach_scene, seed=11, carrier="floating_hands") as single:
            single.reset()
            assert infos["seed"][1] == single.reset()[1]["seed"]
            assert np.array_equal(obs[0], single.reset(seed=3)[0])
        with pytest.raises(ValueError, match="expected 2 seeds"):
            envs.reset(seed=[1, 2, 3])
        with pytest.raises(ValueError, match="expected 2 actions"):
            envs.step(np.zeros((3, 6)))


def test_make_vec_checks_its_arguments(reach_scene):
    with pytest.raises(ValueError, match="task: expected 'pour' or 'reach'"):
        make_vec("stack", 2)
    with pytest.raises(ValueError, match="n: expected an integer >= 1"):
        make_vec("reach", 0)
    with pytest.raises(ValueError, match="vectorization: expected"):
        make_vec("reach", 2, vectorization="threads")
    with pytest.raises(ValueError, match="seed: expected an integer in"):
        make_vec("reach", 2, seed=-1)


def test_merge_infos_gives_gymnasium_s_arrays_and_masks():
    merged = merge_infos([{"a": 1, "b": 0.5, "c": None}, {"a": 2, "d": True}])
    assert merged["a"].tolist() == [1, 2] and merged["a"].dtype == np.int64
    assert merged["b"].tolist() == [0.5, 0.0] and merged["_b"].tolist() == [True, False]
    assert merged["c"].dtype == object and merged["d"].tolist() == [False, True]
    assert merge_infos([{"seed": 2 ** 64 - 1}])["seed"].dtype == object  # beyond int64


# --- autoreset ----------------------------------------------------------------------------
def test_next_step_autoreset(reach_scene):
    with hands_vec(reach_scene, 2, seed=0, max_steps=3) as envs, \
            ReachEnv(scene=reach_scene, seed=1, carrier="floating_hands", max_steps=3) as single:
        envs.reset(seed=7)
        single.reset(seed=8)
        actions = actions_of(envs, 5)
        for k in range(3):
            obs, rewards, terminated, truncated, infos = envs.step(actions[k])
            expected = single.step(actions[k][1])
            assert np.array_equal(obs[1], expected[0]) and rewards[1] == expected[1]
        assert truncated.tolist() == [True, True] and not terminated.any()
        # The next step resets both (the next layout of each sequence), ignoring the actions.
        obs, rewards, terminated, truncated, infos = envs.step(actions[3])
        reset_obs, reset_info = single.reset()
        assert np.array_equal(obs[1], reset_obs) and infos["seed"][1] == reset_info["seed"]
        assert rewards.tolist() == [0.0, 0.0] and not (terminated | truncated).any()
        assert infos["steps"].tolist() == [0, 0] and infos["_seed"].all()
        # And then they step again.
        obs, rewards, terminated, truncated, infos = envs.step(actions[4])
        assert np.array_equal(obs[1], single.step(actions[4][1])[0])
        assert infos["steps"].tolist() == [1, 1]


# --- sync against subprocess ----------------------------------------------------------------
def rollout(envs, actions, seed):
    out = [envs.reset(seed=seed)[0]]
    for action in actions:
        obs, rewards, terminated, truncated, infos = envs.step(action)
        out += [obs, rewards, terminated, truncated, infos["time_s"], infos["steps"]]
    return out


@pytest.mark.parametrize("kind", ["reach", "pour"])
def test_sync_and_subprocess_are_bit_identical(kind, reach_scene, small_pour):
    kwargs = dict(scene=reach_scene if kind == "reach" else small_pour, carrier="floating_hands",
                  max_steps=4)
    results = []
    for vectorization, context in (("sync", "spawn"), ("subprocess", "spawn"),
                                   ("subprocess", "forkserver")):
        with make_vec(kind, 2, vectorization=vectorization, seed=1, context=context,
                      **kwargs) as envs:
            results.append(rollout(envs, actions_of(envs, 9), seed=3))
    assert [len(r) for r in results] == [1 + 6 * 9] * 3
    for other in results[1:]:
        for a, b in zip(results[0], other):
            assert a.dtype == b.dtype and np.array_equal(a, b)
    assert results[0][0][0].tolist() != results[0][0][1].tolist()  # the envs differ


# --- the subprocess variant: errors, close ----------------------------------------------------
@pytest.fixture(scope="module")
def subproc(reach_scene):
    envs = hands_vec(reach_scene, 2, "subprocess", seed=0)
    yield envs
    envs.close()


def test_a_worker_s_error_is_raised_with_its_traceback(subproc):
    assert isinstance(subproc, SubprocVectorEnv)
    subproc.reset(seed=0)
    actions = np.full((2, 6), 0.3)
    actions[1, 2] = np.nan
    with pytest.raises(ValueError) as raised:
        subproc.step(actions)
    message = str(raised.value)
    assert "in worker 1: action: expected finite values, got NaN at index (2,)" in message
    assert "The worker's traceback:\nTraceback (most recent call last):" in message
    assert "in _as_pose" in message
    # The workers live on and keep answering.
    obs, *_ = subproc.step(np.full((2, 6), 0.3))
    assert obs.shape == (2, 18)


def test_a_worker_s_constructor_error_is_raised(reach_scene):
    with pytest.raises(ValueError, match="(?s)in worker 0: scene: ReachEnv needs a reach scene"
                                         ".*The worker's traceback"):
        make_vec("reach", 1, vectorization="subprocess", scene=reach_scene.parent / "pour.yaml")


def test_render_gives_each_env_s_image(reach_scene):
    for vectorization in ("sync", "subprocess"):
        with hands_vec(reach_scene, 2, vectorization, render_mode="rgb_array",
                       render_size=(30, 40)) as envs:
            envs.reset(seed=0)
            images = envs.render()
            assert len(images) == 2 and images[1].shape == (30, 40, 3)
            assert images[0].dtype == np.uint8 and not np.array_equal(images[0], images[1])


def test_close_stops_the_workers_and_so_does_garbage_collection(reach_scene):
    envs = hands_vec(reach_scene, 2, "subprocess")
    processes = list(envs._processes)
    assert all(p.is_alive() for p in processes)
    envs.close()
    assert not any(p.is_alive() for p in processes) and envs.closed
    envs.close()  # again: nothing
    with pytest.raises(RuntimeError, match="SubprocVectorEnv is closed"):
        envs.reset()
    envs = hands_vec(reach_scene, 1, "subprocess")
    processes = list(envs._processes)
    del envs
    gc.collect()
    assert not any(p.is_alive() for p in processes)
    with hands_vec(reach_scene, 1, "sync") as envs:
        pass
    with pytest.raises(RuntimeError, match="SyncVectorEnv is closed"):
        envs.step(np.zeros((1, 6)))


# --- pickling -----------------------------------------------------------------------------
@pytest.mark.parametrize("make_copy", [lambda env: pickle.loads(pickle.dumps(env)),
                                       copy.deepcopy], ids=["pickle", "deepcopy"])
def test_a_copy_continues_the_same_seed_sequence(make_copy, reach_scene):
    with ReachEnv(scene=reach_scene, seed=4, carrier="floating_hands", max_steps=9,
                  action_mode="relative", render_mode="rgb_array", camera="free") as env:
        fresh = make_copy(env)  # before any reset: the constructor's seed comes first
        assert fresh.reset()[1]["seed"] == 4 == env.reset()[1]["seed"]
        env.reset(seed=12)
        env.reset()
        env.step(np.full(6, 0.01))
        twin = make_copy(env)
        assert type(twin) is ReachEnv and twin.seed == env.seed and twin.max_steps == 9
        assert twin.action_mode == "relative" and twin.camera == "free"
        assert twin.render_mode == "rgb_array"
        with pytest.raises(RuntimeError, match="step\\(\\) before reset\\(\\)"):
            twin.step(np.zeros(6))  # the episode under way is not carried
        for _ in range(3):
            (a, a_info), (b, b_info) = env.reset(), twin.reset()
            assert a_info["seed"] == b_info["seed"] and np.array_equal(a, b)
            assert np.array_equal(env.step(np.full(6, 0.02))[0], twin.step(np.full(6, 0.02))[0])
        twin.close()
        env.close()
        with pytest.raises(RuntimeError, match="is closed"):
            pickle.dumps(env)


def test_pour_env_pickles(small_pour):
    with PourEnv(scene=small_pour, seed=2, carrier="floating_hands") as env:
        env.reset()
        with pickle.loads(pickle.dumps(env)) as twin:
            assert isinstance(twin, PourEnv) and twin.seed == 2
            assert np.array_equal(twin.reset()[0], env.reset()[0])
