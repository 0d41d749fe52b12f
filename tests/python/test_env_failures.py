"""PourEnv / ReachEnv when a reset fails: every call afterwards works on the state of before the
failed call, or raises a Python exception that says why; the interpreter never goes down.

The failure is a natural one: a scene file whose start-pose jitter is so wide that for some
seeds the PR-2's left arm cannot reach the start pose. The scene parses and builds for every
seed; the reset of such a seed fails late, in Scene::MakeInitialState's IK.
"""

import numpy as np
import pytest

import ltldmp

# Start positions up to 0.6 m (x, y) and 0.3 m (z) away from the scene's: some inside the arm's
# reach, some far outside it.
REACH_YAML = """\
task: reach
reach:
  start_jitter: {lo: [-0.6, -0.6, -0.3], hi: [0.6, 0.6, 0.3]}
"""

POUR_YAML = """\
task: pour
pour:
  ball_count: 5
  settle_s: 0.2
  left_start_jitter: {lo: [-0.6, -0.6, -0.3], hi: [0.6, 0.6, 0.3]}
"""

UNREACHABLE = r"cannot reach the start pose: IK did not converge"


def good_and_bad_seeds(env_class, scene, seeds=range(20)):
    """The first seed whose reset works and the first whose reset fails (searched, so the
    test does not depend on which seeds the IK happens to reach)."""
    good = bad = None
    for seed in seeds:
        env = env_class(scene=scene, seed=seed, carrier="pr2")
        try:
            env.reset()
            good = seed if good is None else good
        except RuntimeError as e:
            assert f"reset(seed={seed})" in str(e) and "cannot reach the start pose" in str(e)
            bad = seed if bad is None else bad
        if good is not None and bad is not None:
            return good, bad
    pytest.fail(f"among seeds {list(seeds)}: good {good}, bad {bad}; expected one of each")


def snapshot(env):
    """Everything the environment tells about its state, through its public interface."""
    episode = env._episode
    return {
        "seed": env.seed, "carrier": env.carrier, "start": env.start_pose,
        "layout": env.layout, "control_period_s": env.control_period_s,
        "tool": episode.tool_pose(), "time_s": episode.time_s, "steps": episode.steps,
        "stopped": episode.stopped, "metrics": episode.metrics(),
        "physics_steps_per_step": episode.physics_steps_per_step,
        "episode_samples": episode.episode_samples, "task": episode.task,
        "generator": env.np_random.bit_generator.state,
    }


def assert_same(a, b):
    assert a.keys() == b.keys()
    for key in a:
        if isinstance(a[key], dict):
            assert_same(a[key], b[key])
        elif isinstance(a[key], np.ndarray):
            assert np.array_equal(a[key], b[key]), key
        else:
            assert a[key] == b[key], key


def step_towards(env, k):
    return env.start_pose + np.array([0.01 * k, 0, 0.005 * k, 0, 0, 0])


def check_failed_reset_changes_nothing(env_class, scene):
    good, bad = good_and_bad_seeds(env_class, scene)
    env = env_class(scene=scene, seed=good, carrier="pr2", render_size=(60, 80),
                    render_mode="rgb_array")
    twin = env_class(scene=scene, seed=good, carrier="pr2", render_size=(60, 80),
                     render_mode="rgb_array")
    for e in (env, twin):
        e.reset()
        for k in range(1, 4):
            e.step(step_towards(e, k))
    before = snapshot(env)
    image_before = env.render()

    message = (rf"reset\(seed={bad}\): scene {env._task}: left arm {UNREACHABLE}.*"
               rf"the environment is unchanged \(still seed {good}\)")
    with pytest.raises(RuntimeError, match=message):
        env.reset(seed=bad)
    # Every accessor: the state of before the call.
    assert_same(snapshot(env), before)
    assert np.array_equal(env.render(), image_before)
    # The same again (a second failure changes nothing either).
    with pytest.raises(RuntimeError, match=message):
        env.reset(seed=bad)
    assert_same(snapshot(env), before)
    # The episode goes on as if the failed calls had not happened: bit-equal to the twin's.
    for k in range(4, 6):
        obs, reward, terminated, truncated, info = env.step(step_towards(env, k))
        obs_t, reward_t, terminated_t, truncated_t, info_t = twin.step(step_towards(twin, k))
        assert np.array_equal(obs, obs_t) and reward == reward_t
        assert (terminated, truncated) == (terminated_t, truncated_t) == (False, False)
        assert_same(info, info_t)
        assert info["steps"] == k
    assert_same(snapshot(env), snapshot(twin))
    assert np.array_equal(env.render(), twin.render())
    # The failed resets left the layout generator as it was (snapshot: "generator"), and a
    # seeded reset gives the twin's episode.
    obs, info = env.reset(seed=good)
    obs_t, info_t = twin.reset(seed=good)
    assert np.array_equal(obs, obs_t) and info["steps"] == 0 and env.seed == good


def test_reach_env_failed_reset_with_a_new_seed_changes_nothing(tmp_path):
    scene = tmp_path / "wide_start.yaml"
    scene.write_text(REACH_YAML)
    check_failed_reset_changes_nothing(ltldmp.sim.ReachEnv, scene)


def test_pour_env_failed_reset_with_a_new_seed_changes_nothing(tmp_path):
    scene = tmp_path / "wide_start.yaml"
    scene.write_text(POUR_YAML)
    check_failed_reset_changes_nothing(ltldmp.sim.PourEnv, scene)


def test_env_whose_first_reset_fails_raises_until_a_reset_works(tmp_path):
    scene = tmp_path / "wide_start.yaml"
    scene.write_text(REACH_YAML)
    good, bad = good_and_bad_seeds(ltldmp.sim.ReachEnv, scene)
    env = ltldmp.sim.ReachEnv(scene=scene, seed=bad, carrier="pr2", render_size=(60, 80),
                              render_mode="rgb_array")
    message = rf"reset\(seed={bad}\): .*{UNREACHABLE}.*unchanged \(still seed {bad}\)"
    with pytest.raises(RuntimeError, match=message):
        env.reset()
    with pytest.raises(RuntimeError, match=message):
        env.reset(seed=bad)
    # What needs a state says so; what describes the environment works.
    with pytest.raises(RuntimeError, match=r"step\(\) before reset\(\): call reset\(\) first"):
        env.step(env.start_pose)
    with pytest.raises(RuntimeError, match=r"call reset\(\) first"):
        env.render()
    episode = env._episode
    for read in (episode.tool_pose, episode.metrics, lambda: episode.time_s,
                 lambda: episode.step(env.start_pose),
                 lambda: episode.render("overview", 80, 60)):
        with pytest.raises(RuntimeError, match=r"no state yet: call reset\(\) first"):
            read()
    assert episode.steps == 0 and not episode.stopped and env.seed == bad
    assert env.control_period_s == pytest.approx(0.05)
    assert episode.physics_steps_per_step == 25
    assert env.layout["start"].shape == (6,)
    # A seed that works: a normal episode.
    obs, info = env.reset(seed=good)
    assert env.seed == good and info["steps"] == 0
    obs, _, terminated, _, info = env.step(step_towards(env, 1))
    assert not terminated and info["steps"] == 1
    assert env.render().shape == (60, 80, 3)
