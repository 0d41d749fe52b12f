"""Box spaces with Gymnasium's interface, for ltldmp.sim's environments.

When gymnasium is importable, Box is gymnasium.spaces.Box itself (and the environments are
gymnasium.Env subclasses); without it, Box is the class below, which has the parts of
gymnasium.spaces.Box that the environments and ltldmp.sim.check_env use: shape, dtype, low,
high, is_bounded(), sample(), contains() (and `in`), seed(), np_random.

    space = Box(low=[-1, -1], high=[1, 1], dtype=np.float64)
    space.seed(0); x = space.sample(); assert x in space
"""

import numpy as np

try:  # pragma: no cover - gymnasium is optional
    import gymnasium as _gymnasium
except ImportError:  # pragma: no cover
    _gymnasium = None

__all__ = ["Box", "EnvBase", "Closing", "HAVE_GYMNASIUM"]

HAVE_GYMNASIUM = _gymnasium is not None


class _Box:
    """A box in R^n: every x with low <= x <= high elementwise (bounds may be +-inf).

    low, high  numbers or arrays broadcast to `shape` (shape defaults to their shape)
    dtype      the dtype of the elements (numpy.float64 or float32)
    seed       the seed of the generator sample() draws from (None: fresh entropy)

    sample(): uniform in a bounded coordinate, normal where both bounds are infinite,
    shifted exponential where one is (Gymnasium's rule), as an array of `dtype`.
    """

    def __init__(self, low, high, shape=None, dtype=np.float64, seed=None):
        self.dtype = np.dtype(dtype)
        if shape is None:
            shape = np.broadcast(np.asarray(low), np.asarray(high)).shape
        self.shape = tuple(int(n) for n in shape)
        self.low = np.broadcast_to(np.asarray(low, dtype=self.dtype), self.shape).copy()
        self.high = np.broadcast_to(np.asarray(high, dtype=self.dtype), self.shape).copy()
        if np.any(np.isnan(self.low)) or np.any(np.isnan(self.high)) or \
                np.any(self.low > self.high):
            raise ValueError(f"Box: expected low <= high, got low {self.low}, high {self.high}")
        self._np_random = None
        if seed is not None:
            self.seed(seed)

    @property
    def np_random(self):
        """The numpy Generator sample() draws from (seeded from entropy on first use)."""
        if self._np_random is None:
            self.seed()
        return self._np_random

    def seed(self, seed=None):
        """Seeds sample()'s generator, numpy.random.default_rng(seed); returns [seed]."""
        self._np_random = np.random.default_rng(seed)
        return [seed]

    def is_bounded(self, manner="both"):
        below, above = np.all(np.isfinite(self.low)), np.all(np.isfinite(self.high))
        return {"both": below and above, "below": below, "above": above}[manner]

    def sample(self):
        rng = self.np_random
        low, high = self.low.astype(np.float64), self.high.astype(np.float64)
        out = np.empty(self.shape, dtype=np.float64)
        finite_low, finite_high = np.isfinite(low), np.isfinite(high)
        both = finite_low & finite_high
        out[both] = rng.uniform(low[both], high[both])
        neither = ~finite_low & ~finite_high
        out[neither] = rng.normal(size=int(neither.sum()))
        only_low = finite_low & ~finite_high
        out[only_low] = low[only_low] + rng.exponential(size=int(only_low.sum()))
        only_high = ~finite_low & finite_high
        out[only_high] = high[only_high] - rng.exponential(size=int(only_high.sum()))
        return np.clip(out, low, high).astype(self.dtype)

    def contains(self, x):
        """True if x (an array or a sequence of numbers) has this shape, a dtype that casts
        to this one safely, and lies within [low, high]."""
        if not isinstance(x, np.ndarray):
            try:
                x = np.asarray(x, dtype=self.dtype)
            except (TypeError, ValueError):
                return False
        return bool(np.can_cast(x.dtype, self.dtype) and x.shape == self.shape and
                    np.all(x >= self.low) and np.all(x <= self.high))

    def __contains__(self, x):
        return self.contains(x)

    def __eq__(self, other):
        return (isinstance(other, _Box) and self.shape == other.shape and
                self.dtype == other.dtype and np.array_equal(self.low, other.low) and
                np.array_equal(self.high, other.high))

    def __repr__(self):
        return f"Box({self.low}, {self.high}, {self.shape}, {self.dtype})"


Box = _gymnasium.spaces.Box if HAVE_GYMNASIUM else _Box

# What ltldmp.sim's environments derive from: gymnasium.Env when gymnasium is importable.
EnvBase = _gymnasium.Env if HAVE_GYMNASIUM else object


class Closing:
    """The `with` statement of the environments and vector envs: leaving the block calls
    close()."""

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
        return False
