"""Timings of ltldmp.sim from Python: environment steps, resets and renders, and run_episode
against the `ltldmp sim` program on the same episode.

    PYTHONPATH=build/python python3 tests/benchmarks/python_sim_benchmark.py \
        [--cli build/experiments/ltldmp] [--repeats 3]

Each figure is the minimum over the repeats (wall time, one thread).
"""

import argparse
import json
import subprocess
import tempfile
import time

import ltldmp


def best(function, repeats):
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return min(times)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cli", help="the ltldmp program, to time `ltldmp sim` beside")
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--steps", type=int, default=40)
    args = parser.parse_args()
    sim = ltldmp.sim

    print("| environment | reset | step (mean of %d) | render 480x640 | render 240x320 |" % args.steps)
    print("|---|---|---|---|---|")
    for cls, scene in ((sim.PourEnv, "scenes/pour.yaml"), (sim.ReachEnv, "scenes/reach.yaml")):
        for carrier in ("pr2", "floating_hands"):
            plan = sim.demonstration(scene, seed=3)
            env = cls(scene=scene, seed=3, carrier=carrier, render_mode="rgb_array")
            reset = best(lambda: env.reset(seed=3), args.repeats)  # the layout of the plan

            def steps():
                env.reset(seed=3)
                start = time.perf_counter()
                for k in range(1, args.steps + 1):
                    env.step(plan[k])
                return time.perf_counter() - start

            step = min(steps() for _ in range(args.repeats)) / args.steps
            env.render()  # the renderer is built on first use
            big = best(env.render, args.repeats)
            small_env = cls(scene=scene, seed=3, carrier=carrier, render_size=(240, 320),
                            render_mode="rgb_array")
            small_env.reset()
            small_env.render()
            small = best(small_env.render, args.repeats)
            print(f"| {cls.__name__} {carrier} | {reset * 1e3:.0f} ms | {step * 1e3:.2f} ms | "
                  f"{big * 1e3:.1f} ms | {small * 1e3:.1f} ms |")

    print()
    print("| episode (scripted demonstration, seed 3, PR-2) | run_episode | its wall_seconds | "
          "ltldmp sim (process) | its wall_seconds |")
    print("|---|---|---|---|---|")
    for scene in ("scenes/pour.yaml", "scenes/reach.yaml"):
        plan = sim.demonstration(scene, seed=3)
        results = []
        python = best(lambda: results.append(sim.run_episode(scene, plan, seed=3)), args.repeats)
        inner = min(r["wall_seconds"] for r in results)
        cli = cli_inner = float("nan")
        if args.cli:
            with tempfile.TemporaryDirectory() as folder:
                csv = folder + "/demo.csv"
                sim.write_trajectory_csv(csv, plan, sim.scene_info(scene)["episode_duration_s"])
                runs = []
                command = [args.cli, "sim", "--scene", sim._scene_path(scene), "--seed", "3",
                           "--trajectory", csv, "--json"]
                cli = best(lambda: runs.append(json.loads(subprocess.run(
                    command, capture_output=True, text=True, check=True).stdout)), args.repeats)
                cli_inner = min(r["wall_seconds"] for r in runs)
        print(f"| {scene} | {python:.3f} s | {inner:.3f} s | {cli:.3f} s | {cli_inner:.3f} s |")


if __name__ == "__main__":
    main()
