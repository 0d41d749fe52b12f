"""Vectorised environments with Gymnasium's vector API (gymnasium.vector.VectorEnv's shapes and
its default "next-step" autoreset), without depending on gymnasium. Made by
ltldmp.sim.make_vec:

    with ltldmp.sim.make_vec("reach", 4, vectorization="subprocess", seed=0,
                             carrier="floating_hands") as envs:
        obs, infos = envs.reset(seed=3)              # obs (4, 18); env i has layout seed 3 + i
        obs, rewards, terminated, truncated, infos = envs.step(envs.action_space.sample())

SyncVectorEnv steps its environments one after the other in this process; SubprocVectorEnv
runs each in a worker process of its own (multiprocessing, start method "spawn"), all of them
at once.

Autoreset ("next-step", Gymnasium 1.x's default): when env i terminates or is truncated at a
step, that step returns its last observation as usual; the *next* step() ignores action i,
resets env i (without a seed: the next layout of its np_random sequence) and returns the
reset's observation with reward 0, terminated and truncated False, and the reset's info.

infos: as Gymnasium's vector envs give them: for every key some env's info has, an array of
the num_envs values (bool, int64 or float64 where every value present is one of those, else
an object array) and "_key", a bool array saying which envs' infos have it.
"""

import multiprocessing
import traceback
import weakref

import numpy as np

from .spaces import Box, Closing

__all__ = ["SyncVectorEnv", "SubprocVectorEnv", "VectorEnvError"]

AUTORESET_MODE = "next-step"


class VectorEnvError(RuntimeError):
    """A worker of SubprocVectorEnv failed in a way its exception cannot be rebuilt from, or
    died."""


def _batched(space, n):
    return Box(np.broadcast_to(space.low, (n,) + space.shape),
               np.broadcast_to(space.high, (n,) + space.shape), dtype=space.dtype)


def _seeds(seed, n):
    if seed is None:
        return [None] * n
    if isinstance(seed, (list, tuple)):
        if len(seed) != n:
            raise ValueError(f"seed: expected {n} seeds (one per env), got {len(seed)}")
        return list(seed)
    return [seed + i for i in range(n)]


def _dtype_of(values):
    kinds = {type(v) for v in values}
    if kinds <= {bool, np.bool_}:
        return np.bool_
    if kinds <= {int, np.int64} and all(-2 ** 63 <= v < 2 ** 63 for v in values):
        return np.int64
    if kinds <= {float, np.float64}:
        return np.float64
    return object


def merge_infos(infos):
    """Gymnasium's vector infos of a list of per-env info dicts: {key: array (n,), "_key":
    bool array (n,)} for every key in any of them (missing entries 0, False or None)."""
    n = len(infos)
    merged = {}
    keys = []
    for info in infos:
        keys += [key for key in info if key not in keys]
    for key in keys:
        present = np.array([key in info for info in infos])
        dtype = _dtype_of([info[key] for info in infos if key in info])
        values = np.full(n, None, dtype=object) if dtype is object else np.zeros(n, dtype)
        for i, info in enumerate(infos):
            if key in info:
                values[i] = info[key]
        merged[key] = values
        merged["_" + key] = present
    return merged


def _reset_one(env, seed, options):
    return env.reset(seed=seed, options=options)


def _step_one(env, action, autoreset):
    """One env's part of a vector step, with next-step autoreset."""
    if autoreset:
        obs, info = env.reset()
        return obs, 0.0, False, False, info
    return env.step(action)


class _VectorEnv(Closing):
    """What SyncVectorEnv and SubprocVectorEnv share: the spaces, the batching of results and
    the autoreset bookkeeping."""

    metadata = {"autoreset_mode": AUTORESET_MODE}

    def _set_spaces(self, n, observation_space, action_space):
        self.num_envs = n
        self.single_observation_space = observation_space
        self.single_action_space = action_space
        self.observation_space = _batched(observation_space, n)
        self.action_space = _batched(action_space, n)
        self._autoreset = np.zeros(n, dtype=bool)
        self.closed = False

    def reset(self, *, seed=None, options=None):
        """Resets every env: (obs (num_envs, ...), infos). seed: None, an int s (env i gets
        s + i, as Gymnasium) or a list of num_envs seeds (or Nones)."""
        self._check_open()
        results = self._call_all("reset", [(s, options) for s in _seeds(seed, self.num_envs)])
        self._autoreset[:] = False
        return (np.stack([obs for obs, _ in results]), merge_infos([i for _, i in results]))

    def step(self, actions):
        """One step of every env: (obs (n, ...), rewards (n,) float64, terminated (n,) bool,
        truncated (n,) bool, infos), with next-step autoreset (the module docstring)."""
        self._check_open()
        if len(actions) != self.num_envs:
            raise ValueError(f"actions: expected {self.num_envs} actions (one per env), got "
                             f"{len(actions)}")
        results = self._call_all("step", [(actions[i], bool(self._autoreset[i]))
                                          for i in range(self.num_envs)])
        obs, rewards, terminated, truncated, infos = zip(*results)
        terminated = np.array(terminated, dtype=bool)
        truncated = np.array(truncated, dtype=bool)
        self._autoreset = terminated | truncated
        return (np.stack(obs), np.array(rewards, dtype=np.float64), terminated, truncated,
                merge_infos(list(infos)))

    def _check_open(self):
        if self.closed:
            raise RuntimeError(f"{type(self).__name__} is closed: make a new one")

    def __repr__(self):
        return f"<{type(self).__name__} of {self.num_envs} envs{', closed' if self.closed else ''}>"


class SyncVectorEnv(_VectorEnv):
    """num_envs environments stepped one after the other in this process (see the module
    docstring). env_fns: callables that make the environments."""

    def __init__(self, env_fns):
        self.envs = []
        self.closed = True
        try:
            for make in env_fns:
                self.envs.append(make())
        except BaseException:
            for env in self.envs:
                env.close()
            raise
        if not self.envs:
            raise ValueError("env_fns: expected at least one environment")
        first = self.envs[0]
        self._set_spaces(len(self.envs), first.observation_space, first.action_space)

    def _call_all(self, name, arguments):
        call = _reset_one if name == "reset" else _step_one
        return [call(env, *args) for env, args in zip(self.envs, arguments)]

    def render(self):
        """Every env's render(), as a tuple."""
        self._check_open()
        return tuple(env.render() for env in self.envs)

    def close(self):
        if not self.closed:
            for env in self.envs:
                env.close()
        self.closed = True


def _worker(index, pipe, make):
    """A SubprocVectorEnv worker: makes its env, then answers the parent's commands until
    "close" or the pipe closes. Every answer is ("ok", result) or ("error", (exception,
    traceback text))."""
    env = None
    try:
        env = make()
        pipe.send(("ok", (env.observation_space, env.action_space)))
        while True:
            try:
                command, arguments = pipe.recv()
            except EOFError:
                break
            if command == "close":
                pipe.send(("ok", None))
                break
            try:
                if command == "reset":
                    result = _reset_one(env, *arguments)
                elif command == "step":
                    result = _step_one(env, *arguments)
                elif command == "render":
                    result = env.render()
                else:
                    raise ValueError(f"unknown command {command!r}")
                pipe.send(("ok", result))
            except Exception as e:  # noqa: BLE001 - every error goes to the parent
                pipe.send(("error", (_picklable(e), traceback.format_exc())))
    except Exception as e:  # noqa: BLE001 - the env's constructor failed
        pipe.send(("error", (_picklable(e), traceback.format_exc())))
    finally:
        if env is not None:
            env.close()
        pipe.close()


def _picklable(exception):
    import pickle
    try:
        pickle.loads(pickle.dumps(exception))
        return exception
    except Exception:  # noqa: BLE001
        return None


def _raised(index, exception, text):
    """The worker's exception, rebuilt in the parent with the worker's traceback in its
    message (its type when that can be made from one message, else VectorEnvError)."""
    message = f"in worker {index}: {exception}\n\nThe worker's traceback:\n{text}"
    try:
        return type(exception)(message)
    except Exception:  # noqa: BLE001
        return VectorEnvError(message)


def _shut_down(processes, pipes):
    """Stops the workers: "close" to each, then join, terminate what is still running."""
    for pipe in pipes:
        try:
            pipe.send(("close", None))
        except (BrokenPipeError, EOFError, OSError):
            pass
    for pipe in pipes:
        try:
            if pipe.poll(5):
                pipe.recv()
        except (BrokenPipeError, EOFError, OSError):
            pass
        pipe.close()
    for process in processes:
        process.join(5)
        if process.is_alive():
            process.terminate()
            process.join(1)


class SubprocVectorEnv(_VectorEnv):
    """num_envs environments, each in a worker process of its own, stepped all at once (see
    the module docstring). env_fns: picklable callables that make the environments (made in
    the workers).

    The workers are started with multiprocessing's "spawn" method (context: or "forkserver"):
    a fresh interpreter each, inheriting no MuJoCo, OSMesa or thread state of this process
    (fork after those are initialised may deadlock or crash the child; spawn is also what
    macOS and Windows use, so it behaves the same everywhere). Starting one takes about a
    second (importing numpy and ltldmp). One pipe per worker. An exception in a worker is
    raised here with the same type (VectorEnvError when it cannot be rebuilt) and the worker's
    traceback in its message; the worker and its env live on. close(), leaving a `with`
    block or the object's garbage collection stop the workers. As with every spawned process,
    a script that makes one must do so under `if __name__ == "__main__":` (each worker imports
    the script's main module)."""

    def __init__(self, env_fns, context="spawn"):
        if context not in ("spawn", "forkserver"):
            raise ValueError(f"context: expected 'spawn' or 'forkserver', got {context!r}")
        ctx = multiprocessing.get_context(context)
        self.closed = True
        self._processes, self._pipes = [], []
        self._finalizer = weakref.finalize(self, _shut_down, self._processes, self._pipes)
        for index, make in enumerate(env_fns):
            parent, child = ctx.Pipe()
            process = ctx.Process(target=_worker, args=(index, child, make),
                                  name=f"ltldmp-vector-worker-{index}", daemon=True)
            process.start()
            child.close()
            self._processes.append(process)
            self._pipes.append(parent)
        if not self._pipes:
            raise ValueError("env_fns: expected at least one environment")
        try:
            spaces = self._receive_all()
        except BaseException:
            self._finalizer()
            raise
        self._set_spaces(len(self._pipes), *spaces[0])

    def _receive_all(self):
        results, error = [], None
        for index, pipe in enumerate(self._pipes):
            try:
                status, payload = pipe.recv()
            except (EOFError, OSError):
                status, payload = "died", None
            if status == "ok":
                results.append(payload)
                continue
            results.append(None)
            if error is None:
                if status == "died":
                    code = self._processes[index].exitcode
                    error = VectorEnvError(f"worker {index} died (exit code {code})")
                else:
                    exception, text = payload
                    error = _raised(index, exception, text) if exception is not None else \
                        VectorEnvError(f"in worker {index}:\n{text}")
        if error is not None:
            raise error
        return results

    def _call_all(self, name, arguments):
        for pipe, args in zip(self._pipes, arguments):
            pipe.send((name, args))
        return self._receive_all()

    def render(self):
        """Every env's render(), as a tuple."""
        self._check_open()
        return tuple(self._call_all("render", [()] * self.num_envs))

    def close(self):
        """Stops the workers (closing their envs); closing again does nothing."""
        self._finalizer()
        self.closed = True
