"""ltldmp from Python: the temporal-logic loss, DMPs, the simulator and the experiment runner of
the C++ library.

    import numpy as np, ltldmp
    f = ltldmp.Formula("G(norm(p - o2)^2 >= 0.1)", signals={"p": 2}, constants={"o2": 2})
    r = f.evaluate(p=traces, o2=centres, gamma=0.005, soft="mean", grad=True)
    r.loss, r.exact_loss, r.satisfied, r.grad["p"]

Contents:
    Formula        a formula compiled for named signals and constants; .evaluate, .nnf
    Evaluation     what Formula.evaluate returns
    FormulaError   a bad formula (a ValueError with .column and a caret message)
    dmp.Dmp        DMP rollouts (batched), their gradients, fits to demonstrations
    torch          ltl_loss: the loss as a torch.autograd.Function (needs PyTorch)
    sim            the MuJoCo pour and reach scenes: run_episode, render_episode,
                   demonstration, and the environments PourEnv / ReachEnv
    run            run(experiment_yaml, out=..., jobs=...): `ltldmp run`, returns results.csv rows
    build_info     build_info(): version, commit, build flags and CPU, as `ltldmp --version`

Every function runs the same C++ code as the `ltldmp` command line. Arrays are float64 numpy
arrays; shapes and values are checked and bad ones raise ValueError.
"""

from ._ltldmp import Evaluation, Formula, FormulaError, build_info
from . import dmp, sim
from .experiments import run

__all__ = ["Evaluation", "Formula", "FormulaError", "build_info", "dmp", "run", "sim", "torch"]


def __getattr__(name):
    # ltldmp.torch imports PyTorch, which is optional and slow to import: only on first use.
    if name == "torch":
        import importlib

        return importlib.import_module(".torch", __name__)
    raise AttributeError(f"module 'ltldmp' has no attribute {name!r}")
