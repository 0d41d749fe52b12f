"""ltldmp.sim.PourEnv / ReachEnv: determinism, re-seeding, rendering, bad actions."""

import numpy as np
import pytest

import ltldmp


def roll_out(env, actions, seed):
    obs, info = env.reset(seed=seed)
    observations, rewards, infos = [obs], [], [info]
    for action in actions:
        obs, reward, terminated, truncated, info = env.step(action)
        assert not terminated, info["stop_reason"]
        observations.append(obs)
        rewards.append(reward)
        infos.append(info)
    return np.array(observations), np.array(rewards), infos


@pytest.fixture(scope="module")
def pour_env(source_dir):
    return ltldmp.sim.PourEnv(scene=source_dir / "scenes" / "pour.yaml", seed=4)


def test_pour_same_seed_and_actions_give_bit_identical_observations(pour_env, source_dir):
    # The first 0.6 s of the scripted (early-tipping) pour, sample by sample.
    actions = ltldmp.sim.demonstration(source_dir / "scenes" / "pour.yaml", seed=4)[1:13]
    first, rewards, infos = roll_out(pour_env, actions, seed=4)
    assert first.shape == (len(actions) + 1,) + ltldmp.sim.PourEnv.observation_shape
    assert first.dtype == np.float64
    assert infos[0]["balls_in_cup"] == infos[0]["balls_total"] > 0
    # The observation holds the tool pose, and the tool follows the targets.
    assert np.abs(first[1:, :3] - actions[:, :3]).max() < 0.03
    assert all(info["tracking_error_m"] < 0.03 for info in infos[1:])
    # The same environment again, and a second one: bit-identical.
    again, rewards_again, _ = roll_out(pour_env, actions, seed=4)
    assert np.array_equal(first, again) and np.array_equal(rewards, rewards_again)
    other = ltldmp.sim.PourEnv(scene=source_dir / "scenes" / "pour.yaml", seed=4)
    third, _, _ = roll_out(other, actions, seed=None)
    assert np.array_equal(first, third)
    # The reward adds up to the change of (in container - spilled).
    last = infos[-1]
    assert rewards.sum() == last["balls_in_container"] - last["balls_spilled"]


def test_pour_reset_with_another_seed_moves_the_layout_deterministically(pour_env):
    obs4, _ = pour_env.reset(seed=4)
    obs9, _ = pour_env.reset(seed=9)
    assert pour_env.seed == 9
    assert not np.array_equal(obs4[9:12], obs9[9:12])  # the container moved
    assert not np.array_equal(obs4[0:6], obs9[0:6])    # so did the start pose
    assert np.array_equal(pour_env.start_pose, pour_env.layout["start"])
    back, _ = pour_env.reset(seed=4)
    assert np.array_equal(obs4, back)


def test_render_gives_an_rgb_image(source_dir):
    env = ltldmp.sim.ReachEnv(scene=source_dir / "scenes" / "reach.yaml", seed=1,
                              carrier="floating_hands", render_size=(120, 160),
                              render_mode="rgb_array")
    env.reset()
    image = env.render()
    assert image.shape == (120, 160, 3) and image.dtype == np.uint8
    assert image.std() > 5  # a scene, not a blank buffer
    env.step(env.start_pose + np.array([0.05, 0, 0, 0, 0, 0]))
    moved = env.render()
    assert moved.shape == image.shape and not np.array_equal(moved, image)
    with pytest.raises(ValueError, match="unknown camera 'nowhere'.*overview"):
        env.camera = "nowhere"
    assert env.camera == "overview" and np.array_equal(env.render(), moved)


@pytest.mark.parametrize("carrier", ["pr2", "floating_hands"])
def test_reach_determinism_reward_and_truncation(source_dir, carrier):
    scene = source_dir / "scenes" / "reach.yaml"
    env = ltldmp.sim.ReachEnv(scene=scene, seed=2, carrier=carrier, max_steps=8)
    obs, info = env.reset()
    assert obs.shape == ltldmp.sim.ReachEnv.observation_shape
    target = obs[9:12]  # the red cube
    start = env.start_pose
    actions = [np.concatenate([start[:3] + (target + [0, 0, 0.1] - start[:3]) * k / 8, start[3:]])
               for k in range(1, 9)]
    observations, rewards, infos = roll_out(env, actions[:-1], seed=2)
    again, rewards_again, _ = roll_out(env, actions[:-1], seed=2)
    assert np.array_equal(observations, again) and np.array_equal(rewards, rewards_again)
    # Moving towards the cube: the reward (minus the distance) rises.
    assert rewards[-1] > rewards[0]
    assert infos[-1]["final_target_distance_m"] < infos[1]["final_target_distance_m"]
    _, _, terminated, truncated, _ = env.step(actions[-1])
    assert truncated and not terminated


def test_bad_actions_and_options_are_value_errors(source_dir):
    reach = source_dir / "scenes" / "reach.yaml"
    env = ltldmp.sim.ReachEnv(scene=reach, seed=0, carrier="floating_hands")
    with pytest.raises(RuntimeError, match="call reset"):
        env.step(np.zeros(6))
    env.reset()
    with pytest.raises(ValueError, match=r"action: expected a tool pose of shape \(6,\).*got "
                                         r"\(3,\)"):
        env.step(np.zeros(3))
    with pytest.raises(ValueError, match=r"action: expected finite values, got NaN at index \(4,\)"):
        env.step(np.array([0.5, 0.3, 0.0, 0.0, np.nan, 0.0]))
    with pytest.raises(ValueError, match="carrier: expected 'pr2'"):
        ltldmp.sim.ReachEnv(scene=reach, carrier="wheels")
    with pytest.raises(ValueError, match="PourEnv needs a pour scene.*reach scene"):
        ltldmp.sim.PourEnv(scene=reach)
    with pytest.raises(ValueError, match="control_period_s: expected >= 0 s"):
        ltldmp.sim.ReachEnv(scene=reach, control_period_s=-0.1)
    with pytest.raises(ValueError, match="max_steps: expected an integer >= 1"):
        ltldmp.sim.ReachEnv(scene=reach, max_steps=0)


def test_stepping_the_demonstration_follows_run_episode_closely(source_dir):
    # Not bit-equal: run_episode's spline looks ahead over the whole plan, a step only plans the
    # segment to its target. The task metrics agree to a few millimetres.
    scene = source_dir / "scenes" / "reach.yaml"
    demo = ltldmp.sim.demonstration(scene, seed=3)
    planned = ltldmp.sim.run_episode(scene, demo, seed=3)
    env = ltldmp.sim.ReachEnv(scene=scene, seed=3)
    env.reset()
    for k in range(1, env.max_steps + 1):
        _, _, terminated, truncated, info = env.step(demo[min(k, len(demo) - 1)])
        assert not terminated
        assert info["tracking_error_m"] < 0.01
    assert truncated and info["steps"] == len(demo) - 1 + 20
    for key in ("final_target_distance_m", "min_bowl_distance_m", "min_green_distance_m"):
        assert abs(info[key] - planned[key]) < 0.003, key
    assert info["reached_target"] == planned["reached_target"]


def test_issues_have_one_shape_in_steps_and_episodes(source_dir):
    # An unreachable target: the PR-2's IK fails and says so, as {"sample", "what"} dicts, the
    # shape run_episode (and `ltldmp sim --json`) gives them.
    reach = source_dir / "scenes" / "reach.yaml"
    env = ltldmp.sim.ReachEnv(scene=reach, seed=0, carrier="pr2")
    env.reset()
    far = np.concatenate([env.start_pose[:3] + [3.0, 0.0, 0.0], env.start_pose[3:]])
    _, _, _, _, info = env.step(far)
    assert info["issues"], info
    for issue in info["issues"]:
        assert set(issue) == {"sample", "what"}
        assert isinstance(issue["sample"], int) and isinstance(issue["what"], str)
    poses = np.tile(far, (3, 1))
    episode = ltldmp.sim.run_episode(reach, poses, duration_s=1.0, seed=0, carrier="pr2")
    assert episode["issues"], episode
    for issue in episode["issues"]:
        assert set(issue) == {"sample", "what"}
        assert isinstance(issue["sample"], int) and isinstance(issue["what"], str)
