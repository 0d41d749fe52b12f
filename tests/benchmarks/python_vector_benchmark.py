"""Throughput of ltldmp.sim's vector envs: environment steps per second (summed over the envs)
for 1, 2 and 4 envs, sync and subprocess, PourEnv and ReachEnv with the PR-2; and whether
step, reset, render and run_episode release the GIL (two threads against one after the
other, and how far a pure-Python thread gets while one call runs).

    PYTHONPATH=build/python python3 tests/benchmarks/python_vector_benchmark.py \
        [--steps 20] [--envs 1 2 4]

Each env follows its layout's scripted demonstration sample by sample. Wall time of the
steps only (the resets and the workers' start are outside the timing). Look at `uptime`
before and after: other load on the cores changes every figure.
"""

import argparse
import os
import threading
import time

import numpy as np

import ltldmp

SCENES = {"pour": "scenes/pour.yaml", "reach": "scenes/reach.yaml"}


def steps_per_second(task, n, vectorization, steps, carrier="pr2"):
    sim = ltldmp.sim
    with sim.make_vec(task, n, vectorization=vectorization, seed=3, carrier=carrier) as envs:
        envs.reset(seed=3)
        plans = [sim.demonstration(SCENES[task], seed=3 + i) for i in range(n)]
        actions = [np.stack([plan[min(k, len(plan) - 1)] for plan in plans])
                   for k in range(steps)]
        start = time.perf_counter()
        for action in actions:
            envs.step(action)
        return n * steps / (time.perf_counter() - start)


def _counter(stop, count):
    while not stop.is_set():
        count[0] += 1


def python_progress(call):
    """Iterations a pure-Python thread makes per second while call() runs, over those it makes
    while this thread sleeps as long: about 1 when call() releases the GIL, about 0 when it
    holds it."""
    def rate(during):
        stop, count = threading.Event(), [0]
        thread = threading.Thread(target=_counter, args=(stop, count))
        thread.start()
        time.sleep(0.02)
        begin_count, begin = count[0], time.perf_counter()
        elapsed = during()
        got = count[0] - begin_count
        seconds = time.perf_counter() - begin
        stop.set()
        thread.join()
        return got / seconds, elapsed

    timed = rate(lambda: _timed(call))
    idle = rate(lambda: time.sleep(timed[1]) or timed[1])
    return timed[0] / idle[0]


def _timed(call):
    start = time.perf_counter()
    call()
    return time.perf_counter() - start


def two_threads(make_call):
    """(two calls one after the other, the same two calls in two threads), in s."""
    calls = [make_call(), make_call()]
    series = _timed(lambda: [c() for c in calls])
    calls = [make_call(), make_call()]
    threads = [threading.Thread(target=c) for c in calls]
    start = time.perf_counter()
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return series, time.perf_counter() - start


def gil_report():
    sim = ltldmp.sim
    envs = [sim.PourEnv(seed=3, render_mode="rgb_array") for _ in range(2)]
    for env in envs:
        env.reset()
    plan = sim.demonstration(SCENES["pour"], seed=3)
    reach = sim.ReachEnv(seed=0)
    rows = []

    def steps_of(env):
        return lambda: [env.step(plan[k]) for k in range(5)]

    pool = iter(envs * 2)
    rows.append(("PourEnv.step x5", two_threads(lambda: steps_of(next(pool))),
                 python_progress(steps_of(envs[0]))))
    pool = iter(envs * 2)
    rows.append(("PourEnv.reset", two_threads(lambda: next(pool).reset),
                 python_progress(envs[0].reset)))
    pool = iter(envs * 2)
    rows.append(("PourEnv.render 480x640 x5",
                 two_threads(lambda: (lambda env: lambda: [env.render() for _ in range(5)])(
                     next(pool))),
                 python_progress(lambda: [envs[0].render() for _ in range(5)])))
    reach_plan = sim.demonstration(SCENES["reach"], seed=0)
    rows.append(("run_episode reach (pr2)",
                 two_threads(lambda: lambda: sim.run_episode(SCENES["reach"], reach_plan)),
                 python_progress(lambda: sim.run_episode(SCENES["reach"], reach_plan))))
    data = list(np.random.default_rng(0).random(2_000_000))
    rows.append(("control: sorted() of 2M floats (C code holding the GIL)",
                 two_threads(lambda: lambda: sorted(data)), python_progress(lambda: sorted(data))))
    reach.close()
    for env in envs:
        env.close()
    print("| call | 2 in series (s) | 2 in 2 threads (s) | threads / series | Python thread's progress during the call |")
    print("|---|---|---|---|---|")
    for name, (series, threaded), progress in rows:
        print(f"| {name} | {series:.3f} | {threaded:.3f} | {threaded / series:.2f} | "
              f"{progress:.2f} |")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=20, help="vector steps (pour)")
    parser.add_argument("--reach-steps", type=int, default=100, help="vector steps (reach)")
    parser.add_argument("--envs", type=int, nargs="+", default=[1, 2, 4])
    parser.add_argument("--no-gil", action="store_true", help="skip the GIL measurements")
    args = parser.parse_args()
    print(f"load before: {os.getloadavg()[0]:.2f} {os.getloadavg()[1]:.2f} "
          f"{os.getloadavg()[2]:.2f} ({os.cpu_count()} cores)")
    if not args.no_gil:
        gil_report()
        print()
    print("| env | vectorization | " + " | ".join(f"{n} envs" for n in args.envs) + " |")
    print("|---|---|" + "---|" * len(args.envs))
    for task, steps in (("pour", args.steps), ("reach", args.reach_steps)):
        for vectorization in ("sync", "subprocess"):
            rates = [steps_per_second(task, n, vectorization, steps) for n in args.envs]
            name = {"pour": "PourEnv (PR-2)", "reach": "ReachEnv (PR-2)"}[task]
            print(f"| {name} | {vectorization} | " +
                  " | ".join(f"{r:.1f} steps/s" for r in rates) + " |", flush=True)
    print(f"load after: {os.getloadavg()[0]:.2f} {os.getloadavg()[1]:.2f} "
          f"{os.getloadavg()[2]:.2f}")


if __name__ == "__main__":
    main()
