"""The temporal-logic loss as a PyTorch function, with backward through ltldmp's adjoint.

    import torch, ltldmp
    from ltldmp.torch import ltl_loss
    f = ltldmp.Formula("G(norm(p - o2)^2 >= 0.1)", signals={"p": 2}, constants={"o2": 2})
    loss = ltl_loss(f, p=trajectories, o2=centres, gamma=0.005, soft="mean")  # (B,)
    loss.mean().backward()

Tensors may be float32 or float64 and on the CPU; the loss is computed in float64 by the C++
evaluator and returned in the dtype of the first tensor argument.
"""

import numpy as _np
import torch as _torch

__all__ = ["ltl_loss"]

_OPTIONS = ("gamma", "soft", "zeta", "false_loss", "margin", "semantics", "temperature",
            "agm_scale", "dgmsr_eps", "dgmsr_p", "dgmsr_weight", "at")


def _loss_tensor(result, first):
    """The evaluation's loss as a tensor of the first argument's float dtype and device."""
    return _torch.from_numpy(_np.asarray(result.loss, dtype=_np.float64).copy()).to(
        dtype=first.dtype if first.is_floating_point() else _torch.float64,
        device=first.device,
    )


class _LtlLoss(_torch.autograd.Function):
    @staticmethod
    def forward(ctx, formula, options, names, *tensors):
        arrays = {
            name: tensor.detach().to(device="cpu", dtype=_torch.float64).numpy()
            for name, tensor in zip(names, tensors)
        }
        result = formula.evaluate(grad=True, **options, **arrays)
        ctx.names = names
        ctx.grads = [_torch.from_numpy(_np.ascontiguousarray(result.grad[n])) for n in names]
        ctx.meta = [(t.dtype, t.device, t.shape) for t in tensors]
        return _loss_tensor(result, tensors[0])

    @staticmethod
    def backward(ctx, grad_loss):
        grad_loss = grad_loss.detach().to(device="cpu", dtype=_torch.float64)
        out = []
        for g, (dtype, device, shape) in zip(ctx.grads, ctx.meta):
            if grad_loss.dim() == 0:
                total = g * grad_loss
            else:
                # d loss_b / d x_b for every trace b of the batch.
                total = g * grad_loss.reshape((-1,) + (1,) * (g.dim() - 1))
            if total.shape != shape:
                # An input shared by the whole batch: its gradient is the sum over the batch.
                total = total.sum(dim=0)
            out.append(total.to(dtype=dtype, device=device))
        return (None, None, None, *out)


def ltl_loss(formula, **kwargs):
    """The soft loss of `formula` on tensors named as its signals and constants.

    Options as for Formula.evaluate (gamma, soft, zeta, false_loss, margin, semantics and its
    parameters, at). Returns the
    loss, shape (B,) for a batch or () for one trace, differentiable with respect to every
    tensor argument that requires grad (through ltldmp's adjoint pass). When no argument
    requires grad, or under torch.no_grad(), only the loss is computed (no adjoint pass) and
    the result has no grad_fn.
    """
    options = {k: kwargs.pop(k) for k in list(kwargs) if k in _OPTIONS}
    names = tuple(kwargs)
    tensors = []
    for name in names:
        value = kwargs[name]
        if not isinstance(value, _torch.Tensor):
            value = _torch.as_tensor(_np.asarray(value, dtype=_np.float64))
        tensors.append(value)
    if not tensors:
        raise ValueError("ltl_loss: expected the formula's signals and constants as tensors")
    if not (_torch.is_grad_enabled() and any(t.requires_grad for t in tensors)):
        # Nothing to differentiate (torch.no_grad(), or no input requires grad): the loss
        # alone, without the adjoint pass.
        arrays = {name: t.detach().to(device="cpu", dtype=_torch.float64).numpy()
                  for name, t in zip(names, tensors)}
        return _loss_tensor(formula.evaluate(grad=False, **options, **arrays), tensors[0])
    return _LtlLoss.apply(formula, options, names, *tensors)
