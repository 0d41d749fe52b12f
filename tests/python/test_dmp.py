"""ltldmp.dmp.Dmp: rollouts, batches, gradients and fits."""

import numpy as np
import pytest

import ltldmp


def test_rollout_starts_at_y0_and_fit_reproduces_a_demonstration():
    d = ltldmp.dmp.Dmp(basis=30, form="modified")
    t = np.linspace(0, 1, 100)
    demo = np.stack([t, np.sin(np.pi * t) * 0.3], axis=1)
    w = d.fit(demo)
    assert w.shape == (30, 2)
    y = d.rollout(demo[0], demo[-1], w, T=100)
    assert y.shape == (100, 2)
    np.testing.assert_array_equal(y[0], demo[0])
    assert np.max(np.abs(y - demo)) < 0.01
    lwr = d.fit(demo, method="locally_weighted")
    assert lwr.shape == (30, 2)


@pytest.mark.parametrize("form", ["modified", "ijspeert"])
def test_batches_equal_one_by_one(form):
    d = ltldmp.dmp.Dmp(basis=10, form=form)
    rng = np.random.default_rng(4)
    B, D, T = 5, 3, 40
    y0, g, w = rng.normal(size=(B, D)), rng.normal(size=(B, D)), rng.normal(size=(B, 10, D))
    y = d.rollout(y0, g, w, T=T)
    assert y.shape == (B, T, D)
    grads = d.rollout_grad(y0, g, w, np.ones((B, T, D)), T=T)
    for b in range(B):
        assert np.array_equal(y[b], d.rollout(y0[b], g[b], w[b], T=T))
        one = d.rollout_grad(y0[b], g[b], w[b], np.ones((T, D)), T=T)
        for key in ("weights", "y0", "goal"):
            assert np.array_equal(one[key], grads[key][b])


@pytest.mark.parametrize("form", ["modified", "ijspeert"])
def test_rollout_grad_matches_central_differences(form):
    d = ltldmp.dmp.Dmp(basis=6, form=form)
    rng = np.random.default_rng(9)
    D, T = 2, 30
    y0, g, w = rng.normal(size=D), rng.normal(size=D), rng.normal(size=(6, D))
    target = rng.normal(size=(T, D))

    def loss(y0_, g_, w_):
        return 0.5 * np.sum((d.rollout(y0_, g_, w_, T=T) - target) ** 2)

    dl = d.rollout(y0, g, w, T=T) - target
    grads = d.rollout_grad(y0, g, w, dl, T=T)
    h = 1e-6
    for key, value in (("y0", y0), ("goal", g), ("weights", w)):
        numeric = np.zeros_like(value)
        for index in np.ndindex(value.shape):
            plus, minus = value.copy(), value.copy()
            plus[index] += h
            minus[index] -= h
            args_plus = {"y0": y0, "goal": g, "weights": w, key: plus}
            args_minus = {"y0": y0, "goal": g, "weights": w, key: minus}
            numeric[index] = (loss(args_plus["y0"], args_plus["goal"], args_plus["weights"]) -
                              loss(args_minus["y0"], args_minus["goal"], args_minus["weights"])) / (2 * h)
        np.testing.assert_allclose(grads[key], numeric, rtol=1e-5, atol=1e-7, err_msg=key)


def test_bad_input_raises_value_errors():
    d = ltldmp.dmp.Dmp(basis=10)
    with pytest.raises(ValueError, match=r"weights: expected shape \(10, 2\)"):
        d.rollout(np.zeros(2), np.zeros(2), np.zeros((9, 2)))
    with pytest.raises(ValueError, match=r"goal: expected shape"):
        d.rollout(np.zeros(2), np.zeros(3), np.zeros((10, 2)))
    with pytest.raises(ValueError, match=r"all be batched or all unbatched"):
        d.rollout(np.zeros((4, 2)), np.zeros((4, 2)), np.zeros((10, 2)))
    with pytest.raises(ValueError, match=r"y0: expected finite values"):
        d.rollout(np.array([np.nan, 0.0]), np.zeros(2), np.zeros((10, 2)))
    with pytest.raises(ValueError, match=r"float64"):
        d.rollout(np.zeros(2, dtype=np.float32), np.zeros(2), np.zeros((10, 2)))
    with pytest.raises(ValueError, match=r"T: expected at least 2"):
        d.rollout(np.zeros(2), np.zeros(2), np.zeros((10, 2)), T=1)
    with pytest.raises(ValueError, match=r"form: expected 'modified'"):
        ltldmp.dmp.Dmp(form="other")
    with pytest.raises(ValueError, match=r"basis"):
        ltldmp.dmp.Dmp(basis=0)
    with pytest.raises(ValueError, match=r"method: expected"):
        d.fit(np.zeros((10, 2)), method="magic")
    assert "rollout" in ltldmp.dmp.Dmp.__doc__
