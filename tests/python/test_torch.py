"""ltldmp.torch.ltl_loss: gradcheck and training a PyTorch network on the avoid task."""

import numpy as np
import pytest

torch = pytest.importorskip("torch")

import ltldmp  # noqa: E402
from ltldmp.torch import ltl_loss  # noqa: E402

AVOID = "G(norm(p - o2)^2 >= 0.1)"


def test_gradcheck_in_float64():
    f = ltldmp.Formula(AVOID, signals={"p": 2}, constants={"o2": 2})
    gen = torch.Generator().manual_seed(0)
    p = torch.rand((3, 8, 2), dtype=torch.float64, generator=gen, requires_grad=True)
    o2 = torch.rand((3, 2), dtype=torch.float64, generator=gen, requires_grad=True)
    assert torch.autograd.gradcheck(lambda p_, o_: ltl_loss(f, p=p_, o2=o_, gamma=0.05),
                                    (p, o2), eps=1e-6, atol=1e-6)
    # A constant shared by the batch gets the gradient summed over the batch.
    shared = torch.rand(2, dtype=torch.float64, generator=gen, requires_grad=True)
    assert torch.autograd.gradcheck(lambda p_, o_: ltl_loss(f, p=p_, o2=o_, gamma=0.05),
                                    (p, shared), eps=1e-6, atol=1e-6)


def test_float32_tensors_are_accepted_and_match_float64():
    f = ltldmp.Formula(AVOID, signals={"p": 2}, constants={"o2": 2})
    p = torch.rand((4, 10, 2), generator=torch.Generator().manual_seed(1))
    loss32 = ltl_loss(f, p=p, o2=torch.tensor([0.5, 0.5]))
    loss64 = ltl_loss(f, p=p.double(), o2=torch.tensor([0.5, 0.5], dtype=torch.float64))
    assert loss32.dtype == torch.float32 and loss32.shape == (4,)
    torch.testing.assert_close(loss32, loss64.float())


def test_a_torch_network_learns_to_avoid_the_obstacle():
    # The paper's avoid task in miniature: a network maps the obstacle position to a straight
    # path's midpoint offset; the constraint loss of G(norm(p - o2)^2 >= 0.1) falls as it learns.
    torch.manual_seed(0)
    f = ltldmp.Formula(AVOID, signals={"p": 2}, constants={"o2": 2})
    T = 50
    s = torch.linspace(0, 1, T, dtype=torch.float64)
    start, goal = torch.tensor([0.0, 0.0], dtype=torch.float64), torch.tensor([1.0, 1.0], dtype=torch.float64)
    line = start + s[:, None] * (goal - start)
    bump = torch.sin(torch.pi * s)[:, None]
    net = torch.nn.Sequential(torch.nn.Linear(2, 32), torch.nn.Tanh(), torch.nn.Linear(32, 2)).double()
    optimiser = torch.optim.Adam(net.parameters(), lr=0.01)
    gen = torch.Generator().manual_seed(3)
    obstacles = 0.4 + 0.2 * torch.rand((32, 2), dtype=torch.float64, generator=gen)

    def constraint():
        paths = line[None] + bump[None] * net(obstacles)[:, None, :]
        return ltl_loss(f, p=paths, o2=obstacles, gamma=0.005).mean()

    first = constraint().item()
    for _ in range(200):
        optimiser.zero_grad()
        loss = constraint()
        loss.backward()
        optimiser.step()
    last = constraint().item()
    assert first > 0.01
    assert last <= first / 10, (first, last)


class _CountingFormula:
    """A Formula that records the grad= of every evaluate() call."""

    def __init__(self, formula):
        self.formula, self.grads = formula, []

    def evaluate(self, **kwargs):
        self.grads.append(kwargs["grad"])
        return self.formula.evaluate(**kwargs)


def test_no_adjoint_pass_when_nothing_requires_grad():
    f = _CountingFormula(ltldmp.Formula(AVOID, signals={"p": 2}, constants={"o2": 2}))
    p = torch.rand((3, 8, 2), dtype=torch.float64, generator=torch.Generator().manual_seed(2))
    o2 = torch.tensor([0.5, 0.5], dtype=torch.float64)
    with_grad = ltl_loss(f, p=p.clone().requires_grad_(), o2=o2, gamma=0.05)
    assert f.grads == [True] and with_grad.grad_fn is not None
    plain = ltl_loss(f, p=p, o2=o2, gamma=0.05)  # no input requires grad
    with torch.no_grad():
        under_no_grad = ltl_loss(f, p=p.clone().requires_grad_(), o2=o2, gamma=0.05)
    assert f.grads == [True, False, False]
    assert plain.grad_fn is None and under_no_grad.grad_fn is None
    assert torch.equal(plain, with_grad.detach()) and torch.equal(under_no_grad, plain)
    assert plain.dtype == torch.float64 and plain.shape == (3,)


def test_signed_semantics_gradcheck_in_float64():
    f = ltldmp.Formula("G(norm(p - o2)^2 >= 0.1)", signals={"p": 2}, constants={"o2": 2})
    generator = torch.Generator().manual_seed(3)
    p = torch.rand(2, 12, 2, dtype=torch.float64, generator=generator, requires_grad=True)
    o2 = torch.tensor([0.5, 0.5], dtype=torch.float64)
    for semantics in ("classical", "lse", "agm", "dgmsr", "cumulative"):
        assert torch.autograd.gradcheck(
            lambda x: ltl_loss(f, p=x, o2=o2, semantics=semantics, margin=2.0), (p,))
