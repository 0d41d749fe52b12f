"""A scripted policy through ltldmp.sim.PourEnv: pour balls from a cup into a container.

    PYTHONPATH=build/python python3 examples/python/pour_env.py [--seed 3] [--style careful]
        [--carrier pr2|floating_hands] [--frame pour.png]

The policy is closed-loop in form only: at every 20 Hz step it sends the next pose of the
scene's scripted demonstration ("tip_early" tips the cup before it is over the container, the
paper's failure case; "careful" tips only over it), then holds the last pose for 1 s while the
balls land (the environment truncates the episode after max_steps). A real policy
would compute the target from the observation (tool pose and velocity, container position,
ball fractions). Prints the ball counts as the pour goes and the spill count at the end; with
--frame writes the last rendered image as a PNG (needs matplotlib).
"""

import argparse
import time

import numpy as np

import ltldmp


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=3)
    parser.add_argument("--style", choices=["tip_early", "careful"], default="tip_early")
    parser.add_argument("--carrier", choices=["pr2", "floating_hands"], default="pr2")
    parser.add_argument("--frame", help="write the final state as a PNG (needs matplotlib)")
    args = parser.parse_args()

    env = ltldmp.sim.PourEnv(scene="scenes/pour.yaml", seed=args.seed, carrier=args.carrier,
                             render_mode="rgb_array" if args.frame else None)
    plan = ltldmp.sim.demonstration("scenes/pour.yaml", seed=args.seed, style=args.style)
    start = time.perf_counter()
    obs, info = env.reset(seed=args.seed)
    print(f"{args.style} pour, seed {args.seed}, {args.carrier}: {info['balls_total']} balls, "
          f"control period {env.control_period_s:.3f} s, at most {env.max_steps} steps")
    ret = 0.0
    for step in range(1, env.max_steps + 1):
        target = plan[min(step, len(plan) - 1)]  # after the plan: hold its last pose
        obs, reward, terminated, truncated, info = env.step(target)
        ret += reward
        if step % 20 == 0:
            print(f"  t = {info['time_s']:4.2f} s: {info['balls_in_cup']:3d} in the cup, "
                  f"{info['balls_in_container']:3d} in the container, "
                  f"{info['balls_spilled']:3d} out (spilled or in the air)")
        if terminated or truncated:
            break
    seconds = time.perf_counter() - start
    print(f"balls spilled: {info['balls_spilled']} of {info['balls_total']} "
          f"({info['balls_in_container']} in the container, {info['balls_in_cup']} left in the "
          f"cup); return {ret:+.0f}; {info['steps']} steps, {info['time_s']:.2f} s simulated in "
          f"{seconds:.1f} s")
    if terminated:
        print("ended:", info["termination_reason"])
    if args.frame:
        try:
            import matplotlib
            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
        except ImportError:
            print("matplotlib is not installed: no frame written")
            return
        plt.imsave(args.frame, env.render())
        print("wrote", args.frame)
    env.close()


if __name__ == "__main__":
    main()
