"""Where a denoiser's sampling step runs: torch eager, ``torch.compile`` (inductor, CPU) or ONNX
Runtime. Each backend wraps a released denoiser and offers what
:func:`~smelldiff.diffusion.sampling.sample_loop` calls: ``condition`` (once per request, always in
torch: map encoder, step-embedding tables) and ``denoise(x, t, cond)`` (every step). The compiled
and ONNX backends run the model's own ``step`` (one denoising step given each block's projected
step embedding), exported from the same module, so there is one implementation of every network.
"""

from __future__ import annotations

import io

import numpy as np
import torch
from torch import nn


class StepModule(nn.Module):
    """``forward(x, *projected, *cond)`` = ``model.step(x, projected, cond)`` with flat tensor inputs:
    the n blocks' projected step embeddings, then ``model.STEP_INPUTS`` in order."""

    def __init__(self, model: nn.Module):
        super().__init__()
        self.model = model
        self.n_blocks = len(model.blocks)
        self.keys = tuple(model.STEP_INPUTS)

    def forward(self, x, *tensors):
        cond = dict(zip(self.keys, tensors[self.n_blocks:], strict=True))
        return self.model.step(x, list(tensors[: self.n_blocks]), cond)

    def flat_inputs(self, t: torch.Tensor, cond: dict) -> list[torch.Tensor]:
        k = int(t[0])
        return [table[k] for table in cond["table"]] + [cond[key] for key in self.keys]


class EagerDenoiser:
    """The denoiser itself, in torch eager mode."""

    name = "torch"

    def __init__(self, model: nn.Module, threads: int | None = None):
        self.model = model
        self.horizon = model.horizon

    def condition(self, *args, **kwargs) -> dict:
        return self.model.condition(*args, **kwargs)

    def denoise(self, x, t, cond):
        return self.model.denoise(x, t, cond)


class CompiledDenoiser(EagerDenoiser):
    """The step compiled by ``torch.compile`` (inductor; on the CPU it generates and builds C++,
    so the first call of each batch size takes seconds)."""

    name = "compile"

    def __init__(self, model: nn.Module, threads: int | None = None):
        super().__init__(model, threads)
        self.module = StepModule(model).eval()
        self.compiled = torch.compile(self.module, dynamic=False, fullgraph=True)

    def denoise(self, x, t, cond):
        return self.compiled(x, *self.module.flat_inputs(t, cond))


class OnnxDenoiser(EagerDenoiser):
    """The step exported to ONNX (opset 18, batch size dynamic) and run by ONNX Runtime with
    ``threads`` intra-op threads (torch's current count when None)."""

    name = "onnx"

    def __init__(self, model: nn.Module, threads: int | None = None):
        super().__init__(model, threads)
        import onnxruntime as ort

        self.module = StepModule(model).eval()
        self.threads = int(threads or torch.get_num_threads())
        self.session = None
        self._ort = ort

    def _build(self, x, inputs: list[torch.Tensor]) -> None:
        names = ["x"] + [f"projected_{i}" for i in range(self.module.n_blocks)] + list(self.module.keys)
        buffer = io.BytesIO()
        with torch.no_grad():
            torch.onnx.export(self.module, (x, *inputs), buffer, input_names=names, output_names=["eps"],
                              dynamic_axes={n: {0: "batch"} for n in names + ["eps"]}, opset_version=18,
                              dynamo=False)
        opts = self._ort.SessionOptions()
        opts.intra_op_num_threads = self.threads
        opts.inter_op_num_threads = 1
        opts.graph_optimization_level = self._ort.GraphOptimizationLevel.ORT_ENABLE_ALL
        self.session = self._ort.InferenceSession(buffer.getvalue(), opts, providers=["CPUExecutionProvider"])
        self.names = names

    def denoise(self, x, t, cond):
        inputs = self.module.flat_inputs(t, cond)
        if self.session is None:
            self._build(x.clone(), [i.clone() for i in inputs])
        feeds = {n: np.ascontiguousarray(v.numpy(), dtype=np.float32) for n, v in zip(self.names, [x, *inputs],
                                                                                       strict=True)}
        return torch.from_numpy(self.session.run(None, feeds)[0])


STEP_BACKENDS = {b.name: b for b in (EagerDenoiser, CompiledDenoiser, OnnxDenoiser)}
