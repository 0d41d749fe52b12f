"""PourEnv / ReachEnv against Gymnasium's contract: spaces, metadata, seeding,
actions of every dtype, bounds, termination, close, constructor checks, and ltldmp.sim.check_env
on both environments and both carriers."""

import inspect

import numpy as np
import pytest

import ltldmp
from ltldmp.env_checker import EnvCheckError
from ltldmp.sim import PourEnv, ReachEnv, check_env

@pytest.fixture(scope="module")
def hands(reach_scene):
    env = ReachEnv(scene=reach_scene, seed=0, carrier="floating_hands")
    yield env
    env.close()


# --- the checker --------------------------------------------------------------------------------
@pytest.mark.parametrize("carrier", ["pr2", "floating_hands"])
@pytest.mark.parametrize("kind", ["reach", "pour"])
def test_check_env_passes_on_both_envs_and_both_carriers(kind, carrier, reach_scene, small_pour):
    env_class, scene = (ReachEnv, reach_scene) if kind == "reach" else (PourEnv, small_pour)
    with env_class(scene=scene, seed=1, carrier=carrier, render_mode="rgb_array",
                   render_size=(60, 80)) as env:
        passed = check_env(env, seed=5, steps=4)
    assert passed == ["spaces", "metadata", "reset", "seeding", "step", "determinism", "render"]


def test_check_env_passes_on_the_full_pour_scene_with_the_pr2(source_dir):
    # The scene file as shipped (100 balls): about 0.7 s a reset.
    with PourEnv(scene=source_dir / "scenes" / "pour.yaml", seed=0, carrier="pr2",
                 render_mode="rgb_array", render_size=(60, 80)) as env:
        assert len(check_env(env, seed=3, steps=3)) == 7


class _Float32Observations(ReachEnv):
    def reset(self, *, seed=None, options=None):
        obs, info = super().reset(seed=seed, options=options)
        return obs.astype(np.float32), info


class _Noisy(ReachEnv):
    def step(self, action):
        obs, reward, terminated, truncated, info = super().step(action)
        return obs + 1e-9 * np.random.default_rng().normal(size=obs.shape), reward, terminated, \
            truncated, info


class _ArrayReward(ReachEnv):
    def step(self, action):
        obs, reward, terminated, truncated, info = super().step(action)
        return obs, np.array([reward]), terminated, truncated, info


class _SeedlessReset(ReachEnv):
    def reset(self, seed=None):
        return super().reset(seed=seed)


class _RenderNothing(ReachEnv):
    def render(self):
        return np.zeros((4, 4), dtype=np.float64)


@pytest.mark.parametrize("broken, rule", [
    (_Float32Observations, "reset: the observation's dtype float32 is not the space's float64"),
    (_Noisy, "determinism: the same seed and actions differ at step 1"),
    (_ArrayReward, "step: reward is array"),
    (_SeedlessReset, "reset: reset\\(\\) has no keyword argument options=None"),
    (_RenderNothing, "render: render\\(\\) gave ndarray \\(4, 4\\) float64"),
])
def test_check_env_finds_what_breaks_the_rules(broken, rule, reach_scene):
    with broken(scene=reach_scene, carrier="floating_hands", render_mode="rgb_array") as env:
        with pytest.raises(EnvCheckError, match=rule):
            check_env(env, steps=2)


# --- spaces, metadata, the Gymnasium attributes -------------------------------------------------
def test_spaces_metadata_and_gymnasium_attributes(hands):
    space = hands.action_space
    assert space.shape == (6,) and space.dtype == np.float64
    assert np.array_equal(space.low, ltldmp.sim.WORKSPACE_LOW)
    assert np.array_equal(space.high, ltldmp.sim.WORKSPACE_HIGH)
    # The box around the left arm's reach: 1.001 m around the shoulder at (0, 0.188, 0).
    assert np.allclose(space.low[:3], [-1.001, 0.188 - 1.001, -1.001])
    assert np.allclose(space.high[:3], [1.001, 0.188 + 1.001, 1.001])
    assert np.allclose(space.high[3:], 2 * np.pi)
    space.seed(3)
    first = space.sample()
    space.seed(3)
    assert np.array_equal(first, space.sample()) and space.contains(first) and first in space
    assert not space.contains(np.full(6, 5.0)) and not space.contains(np.zeros(5))
    obs_space = hands.observation_space
    assert obs_space.shape == ReachEnv.observation_shape and obs_space.dtype == np.float64
    obs, _ = hands.reset(seed=0)
    assert obs in obs_space
    assert hands.metadata["render_modes"] == ["rgb_array"]
    assert hands.metadata["render_fps"] == pytest.approx(20.0)
    assert hands.render_mode is None and hands.render() is None
    assert hands.spec is None and hands.unwrapped is hands
    assert isinstance(hands.np_random, np.random.Generator)
    if ltldmp.spaces.HAVE_GYMNASIUM:
        import gymnasium
        assert isinstance(hands, gymnasium.Env)
        assert isinstance(space, gymnasium.spaces.Box)
    else:
        assert type(space).__module__ == "ltldmp.spaces"


def test_layout_values_are_plain_numbers(hands):
    hands.reset(seed=2)
    layout = hands.layout
    assert type(layout["seed"]) is int and layout["seed"] == 2
    assert type(layout["bowl_radius_m"]) is float and type(layout["reach_tolerance_m"]) is float
    assert layout["red_cube"].shape == (3,)


def test_render_mode_rgb_array_renders_and_none_does_not(reach_scene):
    with ReachEnv(scene=reach_scene, carrier="floating_hands", render_mode="rgb_array",
                  render_size=(48, 64)) as env:
        env.reset()
        image = env.render()
        assert image.shape == (48, 64, 3) and image.dtype == np.uint8 and image.std() > 5


# --- seeding ------------------------------------------------------------------------------------
@pytest.mark.parametrize("seed, shown", [(3.7, r"3.7 \(float\)"), ("3", r"'3' \(str\)"),
                                         (True, r"True \(bool\)"), (-1, "-1"),
                                         (2 ** 64, "18446744073709551616"),
                                         (np.float64(2.0), r"2.0 \(float64\)")])
def test_bad_seeds_are_value_errors(seed, shown, hands, reach_scene):
    message = r"seed: expected an integer in \[0, 2\*\*64\), got " + shown
    with pytest.raises(ValueError, match=message):
        hands.reset(seed=seed)
    with pytest.raises(ValueError, match=message):
        ReachEnv(scene=reach_scene, seed=seed, carrier="floating_hands")


def test_largest_seed_and_numpy_integers_are_accepted(hands):
    _, info = hands.reset(seed=2 ** 64 - 1)
    assert info["seed"] == hands.seed == 2 ** 64 - 1
    _, info = hands.reset(seed=np.uint64(7))
    assert info["seed"] == 7 and type(info["seed"]) is int


def layouts_after(env, seed, count):
    obs, info = env.reset(seed=seed)
    seeds, observations = [info["seed"]], [obs]
    for _ in range(count):
        obs, info = env.reset()
        seeds.append(info["seed"])
        observations.append(obs)
    return seeds, observations


def test_reset_without_a_seed_draws_the_next_layout_from_the_seeded_generator(hands):
    seeds, observations = layouts_after(hands, 5, 3)
    # The first layout is seed 5 itself; the next ones are drawn from Generator(PCG64(5)).
    expected = np.random.Generator(np.random.PCG64(5))
    assert seeds == [5] + [int(expected.integers(0, 2 ** 64, dtype=np.uint64)) for _ in range(3)]
    cubes = {tuple(obs[9:12]) for obs in observations}
    assert len(cubes) == 4  # four different layouts
    again_seeds, again = layouts_after(hands, 5, 3)
    assert again_seeds == seeds and all(np.array_equal(a, b) for a, b in zip(observations, again))
    other, _ = layouts_after(hands, 6, 3)
    assert other[0] == 6 and set(other).isdisjoint(seeds)


def test_first_reset_without_a_seed_uses_the_constructors_seed(reach_scene):
    with ReachEnv(scene=reach_scene, seed=9, carrier="floating_hands") as env:
        _, info = env.reset()
        assert info["seed"] == 9
        _, info = env.reset()
        assert info["seed"] == int(np.random.Generator(np.random.PCG64(9)).integers(
            0, 2 ** 64, dtype=np.uint64))


def test_seeded_reset_reproduces_the_layout_of_run_episode(hands, reach_scene):
    hands.reset(seed=4)
    planned = ltldmp.sim.run_episode(reach_scene, None, seed=4, carrier="floating_hands")
    assert planned["seed"] == 4
    demo = ltldmp.sim.demonstration(reach_scene, seed=4)
    assert np.allclose(demo[0], hands.start_pose)  # the demonstration starts at its start pose


# --- actions ------------------------------------------------------------------------------------
def test_actions_of_every_dtype_give_the_float64_result(hands):
    torch = pytest.importorskip("torch")
    hands.reset(seed=1)
    start = hands.start_pose
    # Values that float32 holds exactly, so every dtype means the same target.
    target = (start + [0.04, -0.03, 0.02, 0, 0, 0]).astype(np.float32).astype(np.float64)
    integers = np.array([1, 0, 0, 0, 0, 0])

    def after(action):
        hands.reset(seed=1)
        return hands.step(action)[0]

    reference, reference_int = after(target), after(integers.astype(np.float64))
    for action in (target.astype(np.float32), list(target), torch.tensor(target),
                   torch.tensor(target, dtype=torch.float32),
                   torch.tensor(target, dtype=torch.float32, requires_grad=True)):
        assert np.array_equal(after(action), reference), type(action)
    for action in (integers.astype(np.int32), integers.astype(np.int64),
                   integers.astype(np.uint8), torch.tensor(integers), [1, 0, 0, 0, 0, 0]):
        assert np.array_equal(after(action), reference_int), type(action)
    hands.reset(seed=1)
    for bad, message in ((np.ones(6, dtype=bool), "expected numbers .*dtype bool"),
                         (np.zeros(3), r"expected a tool pose of shape \(6,\).*got \(3,\)"),
                         (np.array([0, 0, 0, np.nan, 0, 0]), r"expected finite values, got NaN at index"
                                                             r" \(3,\)")):
        with pytest.raises(ValueError, match="action: " + message):
            hands.step(bad)


def test_out_of_space_actions_are_clipped_or_refused(reach_scene):
    far = np.array([1e6, 1e6, 1e6, 0, 0, 0])
    clipped = np.clip(far, ltldmp.sim.WORKSPACE_LOW, ltldmp.sim.WORKSPACE_HIGH)
    with ReachEnv(scene=reach_scene, carrier="floating_hands") as env:
        env.reset(seed=0)
        obs_far, _, _, _, info = env.step(far)
        assert info["action_clipped"]
        env.reset(seed=0)
        obs_clipped, _, _, _, info = env.step(clipped)
        assert not info["action_clipped"] and np.array_equal(obs_far, obs_clipped)
    with ReachEnv(scene=reach_scene, carrier="floating_hands", out_of_bounds="raise") as env:
        env.reset(seed=0)
        with pytest.raises(ValueError, match=r"action: 1000000.0 at index \(0,\) is outside the "
                                             r"action space \[-1.001, 1.001\]"):
            env.step(far)
        assert env.step(clipped)[4]["steps"] == 1  # the refused action changed nothing


def test_relative_actions_move_the_target_by_a_bounded_delta(reach_scene):
    with ReachEnv(scene=reach_scene, carrier="floating_hands", action_mode="relative",
                  max_delta_m=0.02) as relative, \
            ReachEnv(scene=reach_scene, carrier="floating_hands") as absolute:
        assert np.array_equal(relative.action_space.high, [0.02] * 3 + [0.25] * 3)
        relative.reset(seed=3)
        absolute.reset(seed=3)
        start = relative.start_pose
        obs_rel, _, _, _, info = relative.step([1.0, 0, 0, 0, 0, 0])  # clipped to 0.02 m
        assert info["action_clipped"]
        obs_abs = absolute.step(start + [0.02, 0, 0, 0, 0, 0])[0]
        assert np.array_equal(obs_rel, obs_abs)
        # The next delta adds to the last target, not to where the tool is.
        obs_rel = relative.step([0, 0.01, 0, 0, 0, 0])[0]
        obs_abs = absolute.step(start + [0.02, 0.01, 0, 0, 0, 0])[0]
        assert np.array_equal(obs_rel, obs_abs)


# --- termination, truncation ---------------------------------------------------------------------
def test_terminate_on_failure_ends_the_episode_at_an_ik_failure(reach_scene):
    # Inside the workspace box but 1.6 m from the shoulder: out of the arm's reach.
    unreachable = np.array([0.9, 1.1, 0.9, 0, 0, 0])
    with ReachEnv(scene=reach_scene, carrier="pr2") as env:
        env.reset(seed=0)
        _, _, terminated, _, info = env.step(unreachable)
        assert not terminated and not info["ik_converged"] and info["issues"]
        assert info["termination_reason"] is None
    with ReachEnv(scene=reach_scene, carrier="pr2", terminate_on_failure=True) as env:
        env.reset(seed=0)
        _, _, terminated, truncated, info = env.step(env.start_pose)
        assert not terminated and info["ik_converged"]
        _, _, terminated, truncated, info = env.step(unreachable)
        assert terminated and not truncated
        assert info["termination_reason"].startswith("IK failure: ")
        with pytest.raises(RuntimeError, match=r"step\(\) after the episode ended \(terminated: "
                                               r"IK failure"):
            env.step(env.start_pose)
        env.reset()  # a new episode steps again
        assert not env.step(env.start_pose)[2]


def test_step_after_truncation_raises(hands):
    hands.max_steps = 3
    try:
        hands.reset(seed=0)
        flags = [hands.step(hands.start_pose)[2:4] for _ in range(3)]
        assert flags == [(False, False), (False, False), (False, True)]
        with pytest.raises(RuntimeError, match=r"after the episode ended \(truncated after "
                                               r"max_steps=3 steps\)"):
            hands.step(hands.start_pose)
    finally:
        hands.max_steps = 119


@pytest.mark.parametrize("style", ["careful", "tip_early"])
def test_pour_terminates_once_no_ball_is_in_the_cup_or_in_flight(style, small_pour):
    demo = ltldmp.sim.demonstration(small_pour, seed=0, style=style)
    with PourEnv(scene=small_pour, seed=0, carrier="floating_hands") as env:
        _, info = env.reset()
        assert not info["pour_over"] and not info["is_success"] and info["balls_in_cup"] == 12
        infos = []
        for step in range(1, env.max_steps + 1):
            _, _, terminated, truncated, info = env.step(demo[min(step, len(demo) - 1)])
            infos.append(info)
            if terminated or truncated:
                break
    assert terminated and not truncated, info
    assert info["pour_over"] and info["balls_in_cup"] == 0 and info["balls_in_flight"] == 0
    assert info["balls_in_container"] + info["balls_spilled"] == 12
    # Until then some ball was in the cup or in the air.
    assert all(not i["pour_over"] and i["termination_reason"] is None for i in infos[:-1])
    if style == "careful":  # every ball into the container
        assert info["is_success"] and info["balls_in_container"] == 12
        assert info["termination_reason"] == ("success: no ball is left in the cup or in flight "
                                              "(12 in the container, 0 spilled)")
    else:  # tipped before it is over the container: balls spill
        assert not info["is_success"] and info["balls_spilled"] > 0
        assert info["termination_reason"].startswith("pour over: no ball is left in the cup")


# --- close, context manager ---------------------------------------------------------------------
def test_close_releases_the_env_and_use_after_it_raises(reach_scene):
    with ReachEnv(scene=reach_scene, carrier="floating_hands", render_mode="rgb_array",
                  render_size=(24, 32)) as env:
        env.reset()
        env.render()
        inside = env
    assert inside._episode is None  # the scene, the simulation and the renderer are gone
    for call in (lambda: inside.reset(), lambda: inside.step(np.zeros(6)), inside.render,
                 lambda: inside.seed):
        with pytest.raises(RuntimeError, match="ReachEnv is closed"):
            call()
    inside.close()  # again: nothing
    assert "closed" in repr(inside)


# --- constructor checks -------------------------------------------------------------------------
@pytest.mark.parametrize("options, message", [
    ({"render_size": (960, 1280)},
     r"render_size: \(960, 1280\) is larger than the scene's offscreen buffer \(480, 640\)"),
    ({"render_size": (0, 10)}, r"render_size: expected two integers >= 1, got \(0, 10\)"),
    ({"camera": "head"}, "camera: unknown camera 'head'; the scene's cameras are: .*overview"),
    ({"camera": "head_camera", "carrier": "floating_hands"}, "unknown camera 'head_camera'"),
    ({"control_period_s": 0.001}, r"control_period_s: expected a whole multiple of the scene's "
                                  r"physics step \(timestep_s 0.002 s\), got 0.001 s"),
    ({"control_period_s": 0.031}, r"nearest: 0.03 or 0.032 s"),
    ({"render_mode": "human"}, "render_mode: expected 'rgb_array' or None, got 'human'"),
    ({"action_mode": "delta"}, "action_mode: expected 'absolute' or 'relative'"),
    ({"out_of_bounds": "wrap"}, "out_of_bounds: expected 'clip' or 'raise'"),
    ({"max_delta_m": 0}, "max_delta_m: expected a number > 0, got 0"),
    ({"max_steps": 2.5}, "max_steps: expected an integer >= 1, got 2.5"),
])
def test_configuration_is_checked_in_the_constructor(options, message, reach_scene):
    with pytest.raises(ValueError, match=message):
        ReachEnv(scene=reach_scene, **{"carrier": "pr2", **options})


def test_control_period_multiple_is_kept_exactly(reach_scene):
    with ReachEnv(scene=reach_scene, carrier="floating_hands", control_period_s=0.03) as env:
        assert env.control_period_s == pytest.approx(0.03, abs=1e-15)
        assert env.metadata["render_fps"] == pytest.approx(1 / 0.03)


def test_constructors_have_real_signatures():
    for env_class in (PourEnv, ReachEnv):
        parameters = inspect.signature(env_class).parameters
        assert list(parameters) == [
            "scene", "seed", "carrier", "max_steps", "control_period_s", "settle_s",
            "render_size", "camera", "render_mode", "action_mode", "out_of_bounds",
            "max_delta_m", "max_delta_rad", "terminate_on_failure"]
        for name in ("render_mode", "terminate_on_failure", "out_of_bounds", "action_mode"):
            assert name in env_class.__doc__
