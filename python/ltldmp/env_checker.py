"""check_env: Gymnasium's environment checker rules (gymnasium.utils.env_checker.check_env),
without gymnasium, for ltldmp.sim.PourEnv / ReachEnv or any environment of that interface.

    from ltldmp.sim import PourEnv, check_env
    with PourEnv(render_mode="rgb_array") as env:
        passed = check_env(env, seed=3, steps=5)   # the names of the rules that passed

A broken rule raises EnvCheckError (an AssertionError) naming the rule and what was found.
"""

import inspect
import numbers

import numpy as np

__all__ = ["EnvCheckError", "check_env"]


class EnvCheckError(AssertionError):
    """A rule of check_env that the environment breaks."""


def _require(condition, rule, what):
    if not condition:
        raise EnvCheckError(f"{rule}: {what}")


def _check_space(space, rule):
    for name in ("shape", "dtype", "low", "high", "sample", "contains", "seed"):
        _require(hasattr(space, name), rule, f"the space has no {name}: {space!r}")
    low, high = np.asarray(space.low), np.asarray(space.high)
    _require(low.shape == tuple(space.shape) and high.shape == tuple(space.shape), rule,
             f"low {low.shape} / high {high.shape} do not have the space's shape {space.shape}")
    _require(low.dtype == space.dtype and high.dtype == space.dtype, rule,
             f"low / high dtypes {low.dtype} / {high.dtype}, the space's {space.dtype}")
    _require(np.all(low <= high), rule, "low > high somewhere")
    space.seed(0)
    first = space.sample()
    space.seed(0)
    _require(np.array_equal(first, space.sample()), rule, "seed(0) then sample() differs")
    _require(space.contains(first), rule, f"sample() {first} is not in the space")


def _check_observation(env, obs, rule):
    space = env.observation_space
    _require(isinstance(obs, np.ndarray), rule, f"the observation is a {type(obs).__name__}, "
             "not a numpy array")
    _require(obs.dtype == space.dtype, rule,
             f"the observation's dtype {obs.dtype} is not the space's {space.dtype}")
    _require(obs.shape == tuple(space.shape), rule,
             f"the observation's shape {obs.shape} is not the space's {space.shape}")
    _require(space.contains(obs), rule, f"the observation is outside observation_space: {obs}")


def _same(a, b):
    """Gymnasium's data_equivalence: the same types, arrays bit-equal, dicts key by key."""
    if type(a) is not type(b):
        return False
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, (list, tuple)):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    if isinstance(a, np.ndarray):
        return a.shape == b.shape and a.dtype == b.dtype and np.array_equal(a, b, equal_nan=True)
    if isinstance(a, float) and np.isnan(a):
        return np.isnan(b)
    return a == b


def _roll_out(env, seed, actions):
    obs, info = env.reset(seed=seed)
    trace = [obs, info]
    for action in actions:
        result = env.step(action)
        trace.append(result)
        if result[2] or result[3]:
            break
    return trace


def check_env(env, seed=0, steps=5):
    """Checks `env` against Gymnasium's rules and returns the names of the rules that passed:

    spaces       observation_space and action_space are Boxes: shape, dtype, low <= high,
                 seed() makes sample() reproducible, sample() is contained
    metadata     metadata["render_modes"] lists the modes, render_fps > 0, render_mode is one
                 of them or None; spec and unwrapped exist
    reset        reset takes keyword arguments seed and options, returns (obs, info dict),
                 obs in observation_space with its dtype and shape
    seeding      reset(seed=s) twice gives the same observation and np_random state; another
                 seed gives another np_random state; reset() without a seed does not re-seed
    step         step(action_space.sample()) returns (obs, reward, terminated, truncated,
                 info): obs in the space, reward a real number, the flags bool, info a dict
    determinism  the same seed and actions give the same observations, rewards, flags and
                 infos over `steps` steps
    render       render_mode "rgb_array": render() is a (H, W, 3) uint8 array; None: None

    Raises EnvCheckError for the first rule broken. Leaves the environment open, after some
    resets and steps.
    """
    passed = []

    _check_space(env.observation_space, "spaces")
    _check_space(env.action_space, "spaces")
    passed.append("spaces")

    metadata = getattr(env, "metadata", None)
    _require(isinstance(metadata, dict), "metadata", f"metadata is {metadata!r}, not a dict")
    modes = metadata.get("render_modes")
    _require(isinstance(modes, (list, tuple)), "metadata",
             f"metadata['render_modes'] is {modes!r}, not a list")
    fps = metadata.get("render_fps")
    _require(isinstance(fps, numbers.Real) and fps > 0, "metadata",
             f"metadata['render_fps'] is {fps!r}")
    _require(env.render_mode is None or env.render_mode in modes, "metadata",
             f"render_mode {env.render_mode!r} is not in {modes}")
    _require(hasattr(env, "spec") and env.unwrapped is not None, "metadata",
             "spec or unwrapped is missing")
    passed.append("metadata")

    parameters = inspect.signature(env.reset).parameters
    for name in ("seed", "options"):
        _require(name in parameters and parameters[name].default is None, "reset",
                 f"reset() has no keyword argument {name}=None: {list(parameters)}")
    result = env.reset(seed=seed)
    _require(isinstance(result, tuple) and len(result) == 2, "reset",
             f"reset() returned {type(result).__name__}, not (obs, info)")
    obs, info = result
    _check_observation(env, obs, "reset")
    _require(isinstance(info, dict), "reset", f"info is a {type(info).__name__}, not a dict")
    passed.append("reset")

    state = env.np_random.bit_generator.state
    again, _ = env.reset(seed=seed)
    _require(_same(obs, again), "seeding", f"reset(seed={seed}) twice: different observations")
    _require(env.np_random.bit_generator.state == state, "seeding",
             f"reset(seed={seed}) twice: different np_random states")
    env.reset(seed=seed + 1)
    _require(env.np_random.bit_generator.state != state, "seeding",
             f"reset(seed={seed + 1}) gives the np_random state of seed {seed}")
    env.reset(seed=seed)
    env.reset()
    _require(env.np_random.bit_generator.state != state, "seeding",
             "reset() without a seed re-seeded np_random")
    passed.append("seeding")

    env.action_space.seed(seed)
    actions = [env.action_space.sample() for _ in range(steps)]
    env.reset(seed=seed)
    result = env.step(actions[0])
    _require(isinstance(result, tuple) and len(result) == 5, "step",
             f"step() returned {type(result).__name__} of length {len(result)}, expected "
             "(obs, reward, terminated, truncated, info)")
    obs, reward, terminated, truncated, info = result
    _check_observation(env, obs, "step")
    _require(isinstance(reward, numbers.Real) and not isinstance(reward, bool), "step",
             f"reward is {reward!r}, not a real number")
    for name, flag in (("terminated", terminated), ("truncated", truncated)):
        _require(isinstance(flag, (bool, np.bool_)), "step", f"{name} is {flag!r}, not a bool")
    _require(isinstance(info, dict), "step", f"info is a {type(info).__name__}, not a dict")
    passed.append("step")

    first = _roll_out(env, seed, actions)
    second = _roll_out(env, seed, actions)
    _require(len(first) == len(second), "determinism",
             f"the same seed and actions: {len(first) - 2} then {len(second) - 2} steps")
    for k, (a, b) in enumerate(zip(first, second)):
        _require(_same(a, b), "determinism",
                 f"the same seed and actions differ at {'reset' if k < 2 else f'step {k - 1}'}")
    for step_result in first[2:]:
        _check_observation(env, step_result[0], "determinism")
    passed.append("determinism")

    image = env.render()
    if env.render_mode == "rgb_array":
        _require(isinstance(image, np.ndarray) and image.dtype == np.uint8 and
                 image.ndim == 3 and image.shape[2] == 3, "render",
                 f"render() gave {type(image).__name__} "
                 f"{getattr(image, 'shape', '')} {getattr(image, 'dtype', '')}, expected a "
                 "(H, W, 3) uint8 array")
    elif env.render_mode is None:
        _require(image is None, "render", f"render_mode None but render() gave {type(image)}")
    passed.append("render")
    return passed
