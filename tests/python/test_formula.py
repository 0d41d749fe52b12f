"""ltldmp.Formula against `ltldmp check`, finite differences, batches and bad input."""

import csv
import gc
import random

import numpy as np
import pytest

import ltldmp

AVOID = "G(norm(p - o2)^2 >= 0.1)"


def read_trace(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    header, data = rows[0], np.array(rows[1:], dtype=np.float64)
    return header, data


def write_trace(path, p):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["p.0", "p.1"])
        for row in p:
            w.writerow([repr(float(v)) for v in row])


# The checks of scripts/main.sh: spec, formula, constants, trace file.
EXAMPLES = [
    (AVOID, {"o2": [0.5, 0.5]}, "avoid_demo.csv"),
    (AVOID, {"o2": [0.5, 0.5]}, "avoid_detour.csv"),
    ("F(p == o2) & F(p == o3)", {"o2": [0.252525, 0.552487], "o3": [0.747475, 0.447513]},
     "patrol_demo.csv"),
    ("G(p[1] >= 0.25 & p[1] <= 0.75)", {}, "steady_demo.csv"),
    ("G(norm(d(p)) <= 0.015)", {}, "slow_demo.csv"),
    ("G(norm(d(p)) <= 0.015)", {}, "avoid_demo.csv"),
]


@pytest.mark.parametrize("formula,constants,trace", EXAMPLES)
@pytest.mark.parametrize("soft", ["mean", "sum"])
def test_examples_agree_with_the_command_line(source_dir, check, formula, constants, trace, soft):
    path = source_dir / "experiments" / "examples" / trace
    header, data = read_trace(path)
    assert header == ["p.0", "p.1"]
    f = ltldmp.Formula(formula, signals={"p": 2}, constants={k: 2 for k in constants})
    r = f.evaluate(p=data, soft=soft, **{k: np.array(v) for k, v in constants.items()})
    lets = [f"{k}={v[0]!r},{v[1]!r}" for k, v in constants.items()]
    expected = check(formula, path, lets, soft=soft)
    assert float(r.loss) == expected["loss"]
    assert float(r.exact_loss) == expected["exact_loss"]
    assert bool(r.satisfied) == expected["satisfied"]
    assert r.loss.shape == () and r.satisfied.dtype == np.bool_


def random_term(rng):
    return rng.choice([
        "norm(p - o)", "norm(p - o)^2", "p[0]", "p[1]", "dist(p, o)", "abs(p[0] - o[1])",
        "norm(d(p))", "p[0] + p[1]", "dot(p, o)", "c",
    ])


def random_formula(rng, depth=0):
    if depth >= 3 or rng.random() < 0.3:
        op = rng.choice(["<", "<=", ">", ">=", "==", "!="])
        return f"{random_term(rng)} {op} {rng.uniform(-0.5, 1.5):.3f}"
    kind = rng.choice(["!", "G", "F", "X", "WX", "&", "|", "->", "U", "R", "W", "Gw", "Fw", "Uw"])
    a = random_formula(rng, depth + 1)
    if kind in ("!", "G", "F", "X", "WX"):
        return f"{kind}({a})"
    if kind in ("Gw", "Fw"):
        lo = rng.randrange(0, 5)
        return f"{kind[0]}[{lo},{lo + rng.randrange(0, 8)}]({a})"
    b = random_formula(rng, depth + 1)
    if kind == "Uw":
        lo = rng.randrange(0, 4)
        return f"({a}) U[{lo},{lo + rng.randrange(0, 6)}] ({b})"
    return f"({a}) {kind} ({b})"


def test_random_formulas_agree_with_the_command_line(tmp_path, check):
    rng = random.Random(2024)
    nprng = np.random.default_rng(2024)
    cases = 500
    for case in range(cases):
        text = random_formula(rng)
        T = int(nprng.integers(1, 12))
        p = nprng.uniform(-0.2, 1.2, size=(T, 2))
        o = nprng.uniform(0, 1, size=2)
        c = float(nprng.uniform(0, 1))
        soft = "mean" if case % 2 == 0 else "sum"
        gamma = [0.005, 0.05, 0.0][case % 3]
        f = ltldmp.Formula(text, signals={"p": 2}, constants={"o": 2, "c": 1})
        r = f.evaluate(p=p, o=o, c=np.array([c]), soft=soft, gamma=gamma)
        trace = tmp_path / "trace.csv"
        write_trace(trace, p)
        expected = check(text, trace, [f"o={o[0]!r},{o[1]!r}", f"c={c!r}"], soft=soft, gamma=gamma)
        context = f"case {case}: {text} T={T} soft={soft} gamma={gamma}"
        assert float(r.loss) == expected["loss"], context
        assert float(r.exact_loss) == expected["exact_loss"], context
        assert bool(r.satisfied) == expected["satisfied"], context
        assert (float(r.exact_loss) == 0.0) == bool(r.satisfied), context


def numeric_gradient(f, arrays, name, h=1e-6, **options):
    base = {k: v.copy() for k, v in arrays.items()}
    grad = np.zeros_like(base[name])
    for index in np.ndindex(base[name].shape):
        plus = {k: v.copy() for k, v in base.items()}
        minus = {k: v.copy() for k, v in base.items()}
        plus[name][index] += h
        minus[name][index] -= h
        grad[index] = (float(f.evaluate(**plus, **options).loss) -
                       float(f.evaluate(**minus, **options).loss)) / (2 * h)
    return grad


def test_gradients_match_central_differences():
    rng = random.Random(7)
    nprng = np.random.default_rng(7)
    checked = 0
    for case in range(60):
        text = random_formula(rng)
        f = ltldmp.Formula(text, signals={"p": 2}, constants={"o": 2, "c": 1})
        T = int(nprng.integers(2, 8))
        arrays = {"p": nprng.uniform(-0.2, 1.2, size=(T, 2)), "o": nprng.uniform(0, 1, size=2),
                  "c": nprng.uniform(0, 1, size=1)}
        options = {"gamma": 0.05, "soft": "mean" if case % 2 else "sum"}
        r = f.evaluate(**arrays, grad=True, **options)
        for name in arrays:
            assert r.grad[name].shape == arrays[name].shape
            numeric = numeric_gradient(f, arrays, name, **options)
            # Kinks (max(x, 0) at 0, the zeta jump of < at equality) are where differences fail;
            # random inputs avoid them almost surely.
            np.testing.assert_allclose(r.grad[name], numeric, rtol=1e-4, atol=1e-6,
                                       err_msg=f"case {case}: {text}, d/d{name}")
            checked += 1
    assert checked == 180


def test_batches_equal_one_by_one():
    nprng = np.random.default_rng(3)
    f = ltldmp.Formula(AVOID, signals={"p": 2}, constants={"o2": 2})
    B, T = 16, 50
    p = nprng.uniform(0, 1, size=(B, T, 2))
    o2 = nprng.uniform(0, 1, size=(B, 2))
    r = f.evaluate(p=p, o2=o2, grad=True)
    assert r.loss.shape == (B,) and r.exact_loss.shape == (B,) and r.satisfied.shape == (B,)
    assert r.grad["p"].shape == (B, T, 2) and r.grad["o2"].shape == (B, 2)
    for b in range(B):
        one = f.evaluate(p=p[b], o2=o2[b], grad=True)
        assert float(one.loss) == r.loss[b]
        assert float(one.exact_loss) == r.exact_loss[b]
        assert bool(one.satisfied) == r.satisfied[b]
        assert np.array_equal(one.grad["p"], r.grad["p"][b])
        assert np.array_equal(one.grad["o2"], r.grad["o2"][b])
    # An unbatched constant is shared by every trace of the batch.
    shared = f.evaluate(p=p, o2=o2[0], grad=True)
    for b in range(B):
        one = f.evaluate(p=p[b], o2=o2[0], grad=True)
        assert float(one.loss) == shared.loss[b]
        assert np.array_equal(one.grad["o2"], shared.grad["o2"][b])


def test_strided_and_list_inputs_give_the_same_numbers():
    nprng = np.random.default_rng(5)
    f = ltldmp.Formula(AVOID, signals={"p": 2}, constants={"o2": 2})
    p = nprng.uniform(0, 1, size=(20, 2))
    wide = np.zeros((20, 4))
    wide[:, ::2] = p
    a = f.evaluate(p=p, o2=[0.5, 0.5], grad=True)
    b = f.evaluate(p=wide[:, ::2], o2=(0.5, 0.5), grad=True)
    c = f.evaluate(p=np.asfortranarray(p), o2=np.array([0.5, 0.5]), grad=True)
    assert float(a.loss) == float(b.loss) == float(c.loss)
    assert np.array_equal(a.grad["p"], b.grad["p"]) and np.array_equal(a.grad["p"], c.grad["p"])


def test_results_outlive_the_formula_and_the_inputs():
    p = np.random.default_rng(1).uniform(0, 1, size=(4, 10, 2))
    f = ltldmp.Formula(AVOID, signals={"p": 2}, constants={"o2": 2})
    r = f.evaluate(p=p, o2=[0.5, 0.5], grad=True)
    expected = f.evaluate(p=p.copy(), o2=[0.5, 0.5])
    expected_exact = expected.exact_loss.copy()
    grad = r.grad["p"]
    del f
    p[:] = 100.0  # the result holds its own copy of the inputs
    gc.collect()
    assert np.array_equal(r.exact_loss, expected_exact)
    assert grad.flags.owndata, "the gradient is numpy's own memory, not a view of C++ memory"
    grad += 0  # writable, and no view into freed C++ memory
    assert np.array_equal(r.loss, expected.loss)


def test_properties_and_help():
    f = ltldmp.Formula("!(F(p[0] > c))", signals={"p": 2}, constants={"c": 1})
    assert f.text == "!(F(p[0] > c))"
    assert f.nnf == "G(p[0] <= c)"
    assert f.signals == {"p": 2} and f.constants == {"c": 1}
    assert "Formula(" in repr(f)
    assert "evaluate" in ltldmp.Formula.__doc__ or "evaluate" in ltldmp.Formula.evaluate.__doc__
    assert "gamma" in ltldmp.Formula.evaluate.__doc__


def expect_value_error(match, call):
    with pytest.raises(ValueError, match=match):
        call()


def test_bad_formulas_raise_formula_error_with_the_column():
    with pytest.raises(ltldmp.FormulaError) as error:
        ltldmp.Formula("G(p <= ", signals={"p": 2})
    assert error.value.column == 8
    assert "^" in str(error.value) and "column 8" in str(error.value)
    assert isinstance(error.value, ValueError)
    with pytest.raises(ltldmp.FormulaError) as error:
        ltldmp.Formula("G(q <= 1)", signals={"p": 2})
    assert error.value.column == 3
    assert "q" in error.value.reason
    with pytest.raises(ltldmp.FormulaError):
        ltldmp.Formula("G(p <= [1, 2, 3])", signals={"p": 2})


def test_bad_arrays_raise_value_errors_that_say_what_was_wrong():
    f = ltldmp.Formula(AVOID, signals={"p": 2}, constants={"o2": 2})
    p = np.zeros((10, 2))
    o2 = np.array([0.5, 0.5])
    expect_value_error(r"p: expected shape \(T, 2\) or \(B, T, 2\), got \(10, 3\)",
                       lambda: f.evaluate(p=np.zeros((10, 3)), o2=o2))
    expect_value_error(r"o2: expected shape \(2,\) or \(B, 2\), got \(3,\)",
                       lambda: f.evaluate(p=p, o2=np.zeros(3)))
    expect_value_error(r"p: expected a float64 array, got dtype float32",
                       lambda: f.evaluate(p=p.astype(np.float32), o2=o2))
    expect_value_error(r"p: expected a float64 array, got dtype int64",
                       lambda: f.evaluate(p=np.zeros((10, 2), dtype=np.int64), o2=o2))
    expect_value_error(r"p: expected finite values, got NaN at index \(3, 1\)",
                       lambda: f.evaluate(p=np.where(np.arange(20).reshape(10, 2) == 7, np.nan, p),
                                          o2=o2))
    expect_value_error(r"o2: expected finite values, got Inf",
                       lambda: f.evaluate(p=p, o2=np.array([np.inf, 0.0])))
    expect_value_error(r"unknown argument 'q'", lambda: f.evaluate(p=p, o2=o2, q=p))
    expect_value_error(r"missing array 'o2'", lambda: f.evaluate(p=p))
    expect_value_error(r"batch sizes differ", lambda: f.evaluate(p=np.zeros((3, 10, 2)),
                                                                 o2=np.zeros((4, 2))))
    expect_value_error(r"soft: expected 'mean'", lambda: f.evaluate(p=p, o2=o2, soft="max"))
    expect_value_error(r"gamma", lambda: f.evaluate(p=p, o2=o2, gamma=-1.0))
    expect_value_error(r"at: expected a sample index from 0 to 9, got 10",
                       lambda: f.evaluate(p=p, o2=o2, at=10))
    expect_value_error(r"expected at least one sample", lambda: f.evaluate(p=np.zeros((0, 2)),
                                                                           o2=o2))
    expect_value_error(r"p: expected numbers", lambda: f.evaluate(p=[["a", "b"]], o2=o2))
    expect_value_error(r"signals\['p'\]: expected a dimension",
                       lambda: ltldmp.Formula(AVOID, signals={"p": "2"}))
    expect_value_error(r"at least one signal", lambda: ltldmp.Formula("true", signals={}))


def test_version_and_evaluate_signature():
    import inspect
    import re

    assert ltldmp.__version__ == ltldmp.build_info()["version"]
    assert re.fullmatch(r"\d+\.\d+\.\d+", ltldmp.__version__)
    parameters = inspect.signature(ltldmp.Formula.evaluate).parameters
    assert list(parameters) == ["self", "gamma", "soft", "zeta", "false_loss", "margin",
                                "semantics", "temperature", "agm_scale", "dgmsr_eps", "dgmsr_p",
                                "dgmsr_weight", "at", "grad", "arrays"]
    assert parameters["gamma"].default == 0.005 and parameters["soft"].default == "mean"
    assert "Evaluates the formula at sample" in ltldmp.Formula.evaluate.__doc__
    # The defaults are the compiled evaluate's: the same numbers as leaving them out there.
    f = ltldmp.Formula("G(norm(p - o2)^2 >= 0.1)", signals={"p": 2}, constants={"o2": 2})
    p = np.random.default_rng(0).random((8, 2))
    ours = f.evaluate(p=p, o2=np.array([0.5, 0.5]), grad=True)
    compiled = ltldmp._evaluate(f, p=p, o2=np.array([0.5, 0.5]), grad=True)
    assert ours.loss == compiled.loss and np.array_equal(ours.grad["p"], compiled.grad["p"])


SIGNED = ["classical", "lse", "agm", "dgmsr", "cumulative"]
SEMANTICS_OPTIONS = {"lse": {"temperature": 0.02}, "agm": {"agm_scale": 0.5},
                     "dgmsr": {"dgmsr_eps": 1e-6, "dgmsr_p": 3, "dgmsr_weight": 2.0}}
SEMANTICS_FLAGS = {"lse": ["--temperature", "0.02"], "agm": ["--agm-scale", "0.5"],
                   "dgmsr": ["--dgmsr-eps", "1e-06", "--dgmsr-p", "3", "--dgmsr-weight", "2"]}


@pytest.mark.parametrize("formula,constants,trace", EXAMPLES)
@pytest.mark.parametrize("semantics", SIGNED)
def test_signed_semantics_agree_with_the_command_line(source_dir, check, formula, constants,
                                                      trace, semantics):
    path = source_dir / "experiments" / "examples" / trace
    _, data = read_trace(path)
    f = ltldmp.Formula(formula, signals={"p": 2}, constants={k: 2 for k in constants})
    arrays = {k: np.array(v) for k, v in constants.items()}
    r = f.evaluate(p=data, semantics=semantics, margin=0.01, **SEMANTICS_OPTIONS.get(semantics, {}),
                   **arrays)
    lets = [f"{k}={v[0]!r},{v[1]!r}" for k, v in constants.items()]
    expected = check(formula, path, lets,
                     extra=["--semantics", semantics, "--margin", "0.01",
                            *SEMANTICS_FLAGS.get(semantics, [])])
    assert float(r.robustness) == expected["robustness"]
    assert float(r.loss) == expected["loss"] == max(0.0, 0.01 - expected["robustness"])
    assert float(r.exact_loss) == expected["exact_loss"]
    assert bool(r.satisfied) == expected["satisfied"]
    if semantics == "cumulative":
        assert float(r.robustness_positive) == expected["robustness_positive"] >= 0
        assert float(r.robustness_negative) == expected["robustness_negative"] <= 0
    else:
        assert r.robustness_positive is None and "robustness_positive" not in expected
    # A sound semantics' sign is the verdict where no atom is 0. Patrol's F(p == o2) is met
    # exactly, at an atom of robustness 0 (an equality is never met by a positive margin), so
    # classical gives 0 there and cumulative, whose rho+ stays 0, reads rho- < 0.
    if semantics != "lse" and "==" not in formula:
        assert (float(r.robustness) > 0) == bool(r.satisfied)


@pytest.mark.parametrize("semantics", SIGNED)
def test_signed_semantics_gradient_matches_central_differences(semantics):
    f = ltldmp.Formula("G(norm(p - o2) >= 0.3) & F(p[0] >= 0.8)", signals={"p": 2},
                       constants={"o2": 2})
    rng = np.random.default_rng(7)
    p = np.cumsum(rng.uniform(0.0, 0.05, size=(20, 2)), axis=0)
    o2 = np.array([0.3, 0.35])
    options = dict(semantics=semantics, margin=5.0, **SEMANTICS_OPTIONS.get(semantics, {}))
    r = f.evaluate(p=p, o2=o2, grad=True, **options)
    h = 1e-6
    for t, c in [(0, 0), (5, 1), (12, 0), (19, 0), (19, 1)]:
        up, down = p.copy(), p.copy()
        up[t, c] += h
        down[t, c] -= h
        numeric = (float(f.evaluate(p=up, o2=o2, **options).loss) -
                   float(f.evaluate(p=down, o2=o2, **options).loss)) / (2 * h)
        assert r.grad["p"][t, c] == pytest.approx(numeric, rel=1e-4, abs=1e-6), (t, c)


def test_loss_semantics_has_no_robustness_and_bad_semantics_are_refused():
    f = ltldmp.Formula("G(p[0] <= 1)", signals={"p": 2})
    p = np.zeros((3, 2))
    assert f.evaluate(p=p).robustness is None
    assert float(f.evaluate(p=p, semantics="classical").robustness) == 1.0
    with pytest.raises(ValueError, match="semantics: expected 'loss', 'classical'"):
        f.evaluate(p=p, semantics="smooth")
    with pytest.raises(ValueError, match="temperature: expected a finite number > 0"):
        f.evaluate(p=p, semantics="lse", temperature=0.0)
    with pytest.raises(ValueError, match=r"dgmsr_p: expected an integer in \[1, 64\], got 1.5"):
        f.evaluate(p=p, semantics="dgmsr", dgmsr_p=1.5)
    for big in (65, 2**70):
        with pytest.raises(ValueError, match=rf"dgmsr_p: expected an integer in \[1, 64\], got {big}$"):
            f.evaluate(p=p, semantics="dgmsr", dgmsr_p=big)
    # A batch: one robustness per trace, as the one-by-one calls give.
    batch = np.stack([np.full((3, 2), v) for v in (0.0, 0.5, 2.0)])
    r = f.evaluate(p=batch, semantics="agm")
    assert list(r.robustness) == [float(f.evaluate(p=b, semantics="agm").robustness) for b in batch]
