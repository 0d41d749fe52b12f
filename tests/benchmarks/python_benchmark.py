"""Timings of the Python package against the C++ benchmark and plain PyTorch.

    PYTHONPATH=build/python python3 tests/benchmarks/python_benchmark.py \
        [--cpp build/tests/benchmarks/ltl_benchmark]

Prints, for the avoid spec G(norm(p - o2)^2 >= 0.1) with gradient, B = 32, T = 100:
ltldmp.Formula.evaluate per call and per trajectory, the fixed cost of one call (B = 1, T = 1),
the C++ batch benchmark's figure (when --cpp names ltl_benchmark), and the same loss written in
plain PyTorch (forward + backward), when torch imports. Times are the minimum over repeats.
"""

import argparse
import json
import subprocess
import time

import numpy as np

import ltldmp

AVOID = "G(norm(p - o2)^2 >= 0.1)"
GAMMA = 0.005


def best_seconds(call, repeats=200, inner=10):
    best = float("inf")
    for _ in range(repeats):
        start = time.perf_counter()
        for _ in range(inner):
            call()
        best = min(best, (time.perf_counter() - start) / inner)
    return best


def cpp_per_trajectory_us(binary):
    name = "LossAndGradient/avoid/T:100/batch:32"
    out = subprocess.run([binary, f"--benchmark_filter=^{name}$", "--benchmark_format=json",
                          "--benchmark_repetitions=5", "--benchmark_report_aggregates_only=true"],
                         capture_output=True, text=True, check=True).stdout
    runs = json.loads(out)["benchmarks"]
    # The benchmark reports the time of one batch of 32 (see ltl_benchmark.cc).
    median = [r for r in runs if r.get("aggregate_name") == "median"][0]
    scale = {"ns": 1e-3, "us": 1.0, "ms": 1e3}[median["time_unit"]]
    return median["cpu_time"] * scale / 32


def torch_avoid(torch):
    def loss(p, o2):
        atom = torch.clamp(0.1 - ((p - o2[:, None, :]) ** 2).sum(-1), min=0)  # (B, T)
        # Soft maximum over t with the mean normalisation (the authors' code).
        n = atom.shape[1]
        return GAMMA * (torch.logsumexp(atom / GAMMA, dim=1) - np.log(n))

    return loss


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cpp", help="path of build/tests/benchmarks/ltl_benchmark")
    args = parser.parse_args()
    rng = np.random.default_rng(0)
    B, T = 32, 100
    p = rng.uniform(0, 1, size=(B, T, 2))
    o2 = rng.uniform(0.3, 0.7, size=(B, 2))
    f = ltldmp.Formula(AVOID, signals={"p": 2}, constants={"o2": 2})
    batch = best_seconds(lambda: f.evaluate(p=p, o2=o2, gamma=GAMMA, grad=True))
    tiny_p, tiny_o = p[0, :1], o2[0]
    overhead = best_seconds(lambda: f.evaluate(p=tiny_p, o2=tiny_o, gamma=GAMMA, grad=True))
    rows = [("ltldmp (Python), evaluate(grad=True), B = 32, T = 100",
             f"{batch * 1e6:.1f} us per call, {batch * 1e6 / B:.2f} us per trajectory"),
            ("ltldmp (Python), one call, B = 1, T = 1 (fixed cost)", f"{overhead * 1e6:.1f} us")]
    if args.cpp:
        cpp = cpp_per_trajectory_us(args.cpp)
        rows.append(("C++ ltl_benchmark LossAndGradient/avoid/T:100/batch:32",
                     f"{cpp:.2f} us per trajectory"))
        rows.append(("Python / C++ per trajectory, after the fixed cost",
                     f"{(batch - overhead) * 1e6 / B / cpp:.2f}x"))
    try:
        import torch
    except ImportError:
        torch = None
    if torch is not None:
        torch.set_num_threads(1)
        loss = torch_avoid(torch)
        pt = torch.tensor(p, requires_grad=True)
        ot = torch.tensor(o2, requires_grad=True)
        ours = f.evaluate(p=p, o2=o2, gamma=GAMMA).loss
        assert np.allclose(loss(pt, ot).detach().numpy(), ours, rtol=1e-9, atol=1e-12), \
            "the PyTorch version computes a different loss"

        def step():
            pt.grad = None
            ot.grad = None
            loss(pt, ot).sum().backward()

        plain = best_seconds(step)
        rows.append(("plain PyTorch (1 thread), forward + backward, B = 32, T = 100",
                     f"{plain * 1e6:.1f} us per call, {plain * 1e6 / B:.2f} us per trajectory"))
    width = max(len(r[0]) for r in rows)
    for label, value in rows:
        print(f"{label:<{width}}  {value}")


if __name__ == "__main__":
    main()
