"""Train a PyTorch network with ltldmp's temporal-logic loss: the paper's avoid task, small.

    PYTHONPATH=build/python python3 examples/python/torch_avoid.py [--steps 200] [--figure out.png]

A network maps an obstacle's position to how far a straight path from (0, 0) to (1, 1) bends
(a sine bump, one offset per axis); the loss is the soft loss of G(norm(p - o2)^2 >= 0.1),
"always keep a squared distance of 0.1 from the obstacle", evaluated by ltldmp with its
gradient flowing back into the network through ltldmp.torch.ltl_loss. Prints the constraint
loss and the share of paths that satisfy the formula as training goes; with --figure (and
matplotlib installed) also draws a few paths and their obstacles.
"""

import argparse

import numpy as np
import torch

import ltldmp
from ltldmp.torch import ltl_loss

AVOID = "G(norm(p - o2)^2 >= 0.1)"


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=200)
    parser.add_argument("--figure", help="write a figure of the learned paths (needs matplotlib)")
    args = parser.parse_args()

    torch.manual_seed(0)
    formula = ltldmp.Formula(AVOID, signals={"p": 2}, constants={"o2": 2})
    T = 50
    s = torch.linspace(0, 1, T, dtype=torch.float64)
    line = s[:, None] * torch.tensor([1.0, 1.0], dtype=torch.float64)  # (0,0) -> (1,1)
    bump = torch.sin(torch.pi * s)[:, None]
    net = torch.nn.Sequential(torch.nn.Linear(2, 32), torch.nn.Tanh(),
                              torch.nn.Linear(32, 2)).double()
    optimiser = torch.optim.Adam(net.parameters(), lr=0.01)
    generator = torch.Generator().manual_seed(3)
    obstacles = 0.4 + 0.2 * torch.rand((64, 2), dtype=torch.float64, generator=generator)

    def paths():
        return line[None] + bump[None] * net(obstacles)[:, None, :]

    def report(step):
        with torch.no_grad():
            p = paths()
        result = formula.evaluate(p=p.numpy(), o2=obstacles.numpy(), gamma=0.005)
        print(f"step {step:4d}  constraint loss {float(np.mean(result.loss)):.6f}  "
              f"satisfied {int(np.sum(result.satisfied))}/{len(result.satisfied)}")
        return float(np.mean(result.loss))

    first = report(0)
    for step in range(1, args.steps + 1):
        optimiser.zero_grad()
        loss = ltl_loss(formula, p=paths(), o2=obstacles, gamma=0.005).mean()
        loss.backward()
        optimiser.step()
        if step % 40 == 0 or step == args.steps:
            last = report(step)
    factor = f"{first / last:.1f}x lower" if last > 0 else "zero: every path satisfies the formula"
    print(f"constraint loss fell from {first:.6f} to {last:.6g} ({factor})")

    if args.figure:
        try:
            import matplotlib

            matplotlib.use("Agg")
            import matplotlib.pyplot as plt
        except ImportError:
            print("matplotlib is not installed: no figure (apt-get install python3-matplotlib)")
            return
        with torch.no_grad():
            p = paths().numpy()
        figure, axes = plt.subplots(figsize=(4, 4))
        for k in range(6):
            axes.plot(p[k, :, 0], p[k, :, 1], color=f"C{k}")
            axes.add_patch(plt.Circle(obstacles[k].numpy(), np.sqrt(0.1), color=f"C{k}",
                                      alpha=0.15))
        axes.set_aspect("equal")
        axes.set_title("learned paths around their obstacles")
        figure.savefig(args.figure, dpi=150)
        print(f"wrote {args.figure}")


if __name__ == "__main__":
    main()
