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
                   demonstration, the environments PourEnv / ReachEnv (Gymnasium's
                   interface) and check_env, Gymnasium's environment checker rules;
                   RecordEpisode, export_hdf5, load_hdf5: episodes as robomimic HDF5 files
    run            run(experiment_yaml, out=..., jobs=...): `ltldmp run`, returns results.csv rows
    spaces         Box, Gymnasium's box space (gymnasium.spaces.Box when it is installed)
    build_info     build_info(): version, commit, build flags and CPU, as `ltldmp --version`
    __version__    the version, as `ltldmp --version`

Every function runs the same C++ code as the `ltldmp` command line. Arrays are float64 numpy
arrays; shapes and values are checked and bad ones raise ValueError.
"""

from ._ltldmp import Evaluation, Formula, FormulaError, build_info
from . import dmp, sim, spaces, vector
from .experiments import run

__all__ = ["Evaluation", "Formula", "FormulaError", "build_info", "dmp", "run", "sim", "spaces",
           "torch", "vector", "__version__"]

_evaluate = Formula.evaluate


def _evaluate_with_signature(self, /, *, gamma=0.005, soft="mean", zeta=1.0, false_loss=1.0,
                             margin=0.0, semantics="loss", temperature=0.005, agm_scale=1.0,
                             dgmsr_eps=1e-8, dgmsr_p=2, dgmsr_weight=1.0, at=0, grad=False,
                             **arrays):
    return _evaluate(self, gamma=gamma, soft=soft, zeta=zeta, false_loss=false_loss,
                     margin=margin, semantics=semantics, temperature=temperature,
                     agm_scale=agm_scale, dgmsr_eps=dgmsr_eps, dgmsr_p=dgmsr_p,
                     dgmsr_weight=dgmsr_weight, at=at, grad=grad, **arrays)


# Formula.evaluate with its real signature (inspect.signature, help(), IDEs) in front of the
# compiled one, which takes **kwargs; the defaults are ltl::LossOptions' (learn/ltl/evaluate.h)
# and ltl::RobustnessParameters' (learn/ltl/semantics.h).
_evaluate_with_signature.__name__ = _evaluate_with_signature.__qualname__ = "evaluate"
_evaluate_with_signature.__qualname__ = "Formula.evaluate"
_evaluate_with_signature.__doc__ = _evaluate.__doc__.split("\n", 1)[1].lstrip("\n") \
    if _evaluate.__doc__.startswith("evaluate(") else _evaluate.__doc__
Formula.evaluate = _evaluate_with_signature

#: The version of the C++ library this package was built with (CMake's project VERSION), as
#: `ltldmp --version` and build_info()["version"].
__version__ = build_info()["version"]


def __getattr__(name):
    # ltldmp.torch imports PyTorch, which is optional and slow to import: only on first use.
    if name == "torch":
        import importlib

        return importlib.import_module(".torch", __name__)
    raise AttributeError(f"module 'ltldmp' has no attribute {name!r}")
