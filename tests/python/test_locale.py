"""The package under a decimal-comma locale: the same numbers as under "C".

A notebook or program that calls locale.setlocale(locale.LC_ALL, "") with, say, LANG=de_DE.UTF-8
switches the C library's number formatting (printf, strtod) to a decimal comma for the whole
process, the extension included. Each test here makes the same calls in the C locale and under
de_DE.UTF-8 and compares the results, value for value. Machines without that locale skip them
(`localedef -i de_DE -f UTF-8 de_DE.UTF-8` generates it).
"""

import contextlib
import locale

import numpy as np
import pytest

import ltldmp

COMMA = "de_DE.UTF-8"
WALL_CLOCK_KEYS = {"wall_seconds", "realtime_factor"}


@contextlib.contextmanager
def decimal_comma():
    saved = locale.setlocale(locale.LC_ALL)
    try:
        locale.setlocale(locale.LC_ALL, COMMA)
    except locale.Error:
        pytest.skip(f"no {COMMA} locale on this machine "
                    f"(localedef -i de_DE -f UTF-8 {COMMA} generates it)")
    try:
        assert locale.format_string("%.1f", 0.5) == "0,5", "the locale should write a comma"
        yield
    finally:
        locale.setlocale(locale.LC_ALL, saved)


def in_c_and_comma(call):
    """(call() in the C locale, call() under de_DE.UTF-8)."""
    assert locale.setlocale(locale.LC_NUMERIC) in ("C", "POSIX")
    plain = call()
    with decimal_comma():
        comma = call()
    return plain, comma


def assert_same(plain, comma, skip=()):
    """Equal values, arrays bit for bit, dicts key by key (except `skip`)."""
    if isinstance(plain, dict):
        assert list(plain) == list(comma)
        for key in plain:
            if key not in skip:
                assert_same(plain[key], comma[key], skip)
    elif isinstance(plain, (list, tuple)):
        assert len(plain) == len(comma)
        for a, b in zip(plain, comma):
            assert_same(a, b, skip)
    elif isinstance(plain, np.ndarray):
        assert plain.dtype == comma.dtype and np.array_equal(plain, comma)
    else:
        assert type(plain) is type(comma) and plain == comma, (plain, comma)


def test_run_episode(source_dir):
    reach = source_dir / "scenes" / "reach.yaml"
    pour = source_dir / "scenes" / "pour.yaml"
    reach_demo = ltldmp.sim.demonstration(reach, seed=5)[:21]
    pour_demo = ltldmp.sim.demonstration(pour, seed=5)[:21]
    for call in (lambda: ltldmp.sim.run_episode(reach, reach_demo, duration_s=1.0, seed=5,
                                                hold_s=0.25),
                 lambda: ltldmp.sim.run_episode(pour, pour_demo, duration_s=1.0, seed=5,
                                                carrier="floating_hands", hold_s=0)):
        plain, comma = in_c_and_comma(call)
        assert isinstance(plain["min_bowl_distance_m" if "min_bowl_distance_m" in plain
                                else "max_tracking_error_m"], float)
        assert_same(plain, comma, skip=WALL_CLOCK_KEYS)


def test_trajectory_csv_round_trip(tmp_path, source_dir):
    demo = ltldmp.sim.demonstration(source_dir / "scenes" / "reach.yaml", seed=2)

    def write_and_read():
        path = tmp_path / f"demo-{locale.setlocale(locale.LC_NUMERIC)}.csv"
        ltldmp.sim.write_trajectory_csv(path, demo, duration_s=4.95)
        return path.read_text(), ltldmp.sim.read_trajectory_csv(path)

    plain, comma = in_c_and_comma(write_and_read)
    assert_same(plain, comma)
    assert np.array_equal(plain[1][0], demo) and plain[1][1] == 4.95


def roll_out(env, actions, seed):
    obs, info = env.reset(seed=seed)
    steps = [(obs, info)]
    for action in actions:
        steps.append(env.step(action))
    return steps


def test_environments_reset_and_step(source_dir):
    pour = source_dir / "scenes" / "pour.yaml"
    reach = source_dir / "scenes" / "reach.yaml"
    pour_actions = ltldmp.sim.demonstration(pour, seed=4)[1:5]
    reach_actions = ltldmp.sim.demonstration(reach, seed=3)[1:9]
    # The environments are built (their MJCF generated and compiled) inside each call.
    plain, comma = in_c_and_comma(lambda: (
        roll_out(ltldmp.sim.PourEnv(scene=pour, seed=4), pour_actions, seed=4),
        roll_out(ltldmp.sim.ReachEnv(scene=reach, seed=3), reach_actions, seed=3),
        roll_out(ltldmp.sim.ReachEnv(scene=reach, seed=3, carrier="floating_hands"),
                 reach_actions, seed=3)))
    assert_same(plain, comma)


def test_formula_evaluate_and_text():
    formula_text = "G(norm(p - o2)^2 >= 0.1) & F(p[0] > 0.75)"
    rng = np.random.default_rng(7)
    p = rng.uniform(0, 1, size=(3, 40, 2))
    o2 = rng.uniform(0.25, 0.75, size=(3, 2))

    def evaluate():
        f = ltldmp.Formula(formula_text, signals={"p": 2}, constants={"o2": 2})
        r = f.evaluate(p=p, o2=o2, gamma=0.005, soft="sum", grad=True)
        with pytest.raises(ValueError) as bad:
            f.evaluate(p=p, o2=o2, gamma=-0.25)
        return (f.nnf, repr(f), r.loss, r.exact_loss, r.satisfied, r.grad, str(bad.value))

    plain, comma = in_c_and_comma(evaluate)
    assert "0.1" in plain[0] and "-0.25" in plain[-1]
    assert_same(plain, comma)


def test_run_experiment(tmp_path, capsys, source_dir):
    # Two of quick_one_shot's 24 runs (--shard 1/12), into a fresh folder each time; the file is
    # named from the checkout, as ltldmp.run reads paths relative to the working folder.
    experiment = source_dir / "experiments" / "paper" / "quick_one_shot.yaml"

    def run():
        out = tmp_path / f"quick-{locale.setlocale(locale.LC_NUMERIC)}"
        return ltldmp.run(str(experiment), out=out, shard="1/12")

    plain, comma = in_c_and_comma(run)
    capsys.readouterr()
    assert len(plain) == 2 and all(row["status"] == "ok" for row in plain)
    assert isinstance(plain[0]["train_constraint_soft"], float)
    wall_clock = {key for key in plain[0] if "seconds" in key}
    assert_same(plain, comma, skip=wall_clock)
