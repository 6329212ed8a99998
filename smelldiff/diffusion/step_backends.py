"""Where a denoiser's sampling step runs: torch eager, ``torch.compile`` (inductor, CPU), ONNX
Runtime or OpenVINO. Each backend wraps a released denoiser and offers what
:func:`~smelldiff.diffusion.sampling.sample_loop` calls: ``condition`` (once per request: map
encoder, step-embedding tables; in torch, except that the OpenVINO backends also run a map encoder)
and ``denoise(x, t, cond)`` (every step). The compiled, ONNX and OpenVINO backends run the model's
own ``step`` (one denoising step given each block's projected step embedding), exported from the
same module, so there is one implementation of every network.

Precision: every backend computes in float32 except ``openvino_bf16``, which lets OpenVINO run the
convolutions and matrix products in bfloat16 with float32 accumulation (on AMX or AVX-512 BF16
CPUs; elsewhere OpenVINO falls back to float32, and the planner reports the precision that ran).
``auto`` (:func:`resolve_backend`) picks ``openvino_bf16`` where the CPU has bfloat16 units and
``openvino`` where it has not. Its samples differ from float32 ones by about a
centimetre (bfloat16 keeps 8 bits of mantissa), so its quality is measured in its own rows.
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

    @property
    def input_names(self) -> list[str]:
        """Names of ``forward``'s inputs, in order (for exported graphs)."""
        return ["x", *(f"projected_{i}" for i in range(self.n_blocks)), *self.keys]

    def flat_inputs(self, t: torch.Tensor, cond: dict) -> list[torch.Tensor]:
        k = int(t[0])
        return [*cond["table"][k], *(cond[key] for key in self.keys)]


def onnx_model(module: nn.Module, inputs: tuple, names: list[str], output: str) -> bytes:
    """``module`` exported to ONNX (opset 18, TorchScript exporter) with these example inputs, every
    input's leading (batch) axis dynamic on its own (one shared map has batch 1 beside N waypoint
    sets) and the output's that of the first input."""
    buffer = io.BytesIO()
    axes = {n: {0: f"{n}_batch"} for n in names} | {output: {0: f"{names[0]}_batch"}}
    with torch.no_grad():
        torch.onnx.export(module, inputs, buffer, input_names=names, output_names=[output], dynamic_axes=axes,
                          opset_version=18, dynamo=False)
    return buffer.getvalue()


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
        try:
            import onnxruntime as ort
        except ImportError:
            raise ImportError("backend 'onnx' runs on ONNX Runtime, a benchmark extra: pip install "
                              "'smelldiff[bench]' (the deployed backends are torch and openvino)") from None

        self.module = StepModule(model).eval()
        self.threads = int(threads or torch.get_num_threads())
        self.session = None
        self._ort = ort

    def _build(self, x, inputs: list[torch.Tensor]) -> None:
        names = self.module.input_names
        model = onnx_model(self.module, (x, *inputs), names, "eps")
        opts = self._ort.SessionOptions()
        opts.intra_op_num_threads = self.threads
        opts.inter_op_num_threads = 1
        opts.graph_optimization_level = self._ort.GraphOptimizationLevel.ORT_ENABLE_ALL
        self.session = self._ort.InferenceSession(model, opts, providers=["CPUExecutionProvider"])
        self.names = names

    def denoise(self, x, t, cond):
        inputs = self.module.flat_inputs(t, cond)
        if self.session is None:
            self._build(x.clone(), [i.clone() for i in inputs])
        feeds = {n: np.ascontiguousarray(v.numpy(), dtype=np.float32) for n, v in zip(self.names, [x, *inputs],
                                                                                       strict=True)}
        return torch.from_numpy(self.session.run(None, feeds)[0])


class OpenVinoDenoiser(EagerDenoiser):
    """The step (and a convolutional map encoder, the model's ``encoder`` where it has one) converted
    by OpenVINO and run by its CPU plugin with ``threads`` inference threads (torch's current count
    when None), in float32 (``PRECISION = "f32"``). The inputs that stay fixed over a request's steps
    (encoded maps, endpoints) are bound to the inference request once per request, without a copy,
    so a step passes only x and the step's embeddings."""

    name = "openvino"
    PRECISION = "f32"

    def __init__(self, model: nn.Module, threads: int | None = None):
        super().__init__(model, threads)
        import openvino

        self._ov = openvino
        self.module = StepModule(model).eval()
        self.threads = int(threads or torch.get_num_threads())
        self._core = openvino.Core()
        capabilities = self._core.get_property("CPU", "OPTIMIZATION_CAPABILITIES")
        precision = self.PRECISION if self.PRECISION.upper() in capabilities else "f32"
        self.config = {"INFERENCE_NUM_THREADS": self.threads, "INFERENCE_PRECISION_HINT": precision,
                       "PERFORMANCE_HINT": "LATENCY", "NUM_STREAMS": 1}
        self.request = None
        self.encoder = None
        self._bound: tuple | None = None

    @property
    def precision(self) -> str:
        """What the CPU plugin computes in: ``f32``, or ``bf16`` where requested and the CPU has it."""
        return self.config["INFERENCE_PRECISION_HINT"]

    def _compile(self, module: nn.Module, inputs: tuple, names: list[str], output: str):
        """``module`` through its ONNX export (:func:`onnx_model`; OpenVINO's ONNX reader keeps Mish and
        GroupNorm as single kernels, which its direct PyTorch conversion does not) onto the CPU plugin."""
        core = self._core
        return core.compile_model(core.read_model(onnx_model(module, inputs, names, output)), "CPU", self.config)

    def _encode(self, maps: torch.Tensor) -> torch.Tensor:
        if self.encoder is None:
            self.encoder = self._compile(self.model.encoder.eval(), (maps.detach().clone(),), ["maps"],
                                         "features").create_infer_request()
        self.encoder.infer([np.ascontiguousarray(maps.detach().numpy(), dtype=np.float32)])
        return torch.from_numpy(self.encoder.get_output_tensor(0).data.copy())

    def condition(self, *args, **kwargs) -> dict:
        if hasattr(self.model, "encoder"):
            kwargs["encode"] = self._encode
        return self.model.condition(*args, **kwargs)

    def _bind(self, cond: dict) -> None:
        """Bind ``cond``'s fixed step inputs to the request (compiling the step on first use)."""
        fixed = [np.ascontiguousarray(cond[key].numpy(), dtype=np.float32) for key in self.module.keys]
        if self.request is None:
            projected = next(iter(cond["table"].values()))
            x = torch.zeros(projected[0].shape[0], self.horizon, 2)
            inputs = (x, *(p.clone() for p in projected), *map(torch.from_numpy, fixed))
            self.request = self._compile(self.module, inputs, self.module.input_names, "eps").create_infer_request()
        first = 1 + self.module.n_blocks
        for i, array in enumerate(fixed):
            self.request.set_input_tensor(first + i, self._ov.Tensor(array, shared_memory=True))
        self._bound = (cond, fixed)  # the request reads these arrays: keep them alive

    def denoise(self, x, t, cond):
        if "table" not in cond:
            return self.model.denoise(x, t, cond)
        if self._bound is None or self._bound[0] is not cond:
            self._bind(cond)
        arrays = [np.ascontiguousarray(x.numpy(), dtype=np.float32)]
        arrays += [np.ascontiguousarray(p.numpy(), dtype=np.float32) for p in cond["table"][int(t[0])]]
        for i, array in enumerate(arrays):
            self.request.set_input_tensor(i, self._ov.Tensor(array, shared_memory=True))
        self.request.infer()
        return torch.from_numpy(self.request.get_output_tensor(0).data.copy())


class OpenVinoBf16Denoiser(OpenVinoDenoiser):
    """:class:`OpenVinoDenoiser` with bfloat16 convolutions and matrix products (float32 accumulation),
    on CPUs that list BF16 among their OpenVINO capabilities (elsewhere float32)."""

    name = "openvino_bf16"
    PRECISION = "bf16"


STEP_BACKENDS = {b.name: b for b in (EagerDenoiser, CompiledDenoiser, OnnxDenoiser, OpenVinoDenoiser,
                                      OpenVinoBf16Denoiser)}
AUTO = "auto"


def has_bf16_units() -> bool:
    """Whether OpenVINO's CPU plugin lists bfloat16 among its capabilities here (AMX or AVX-512 BF16,
    and not masked by ``ONEDNN_MAX_CPU_ISA``)."""
    import openvino

    return "BF16" in openvino.Core().get_property("CPU", "OPTIMIZATION_CAPABILITIES")


def resolve_backend(name: str) -> str:
    """The backend that runs for ``name``: ``auto`` is ``openvino_bf16`` on a CPU with bfloat16
    units and ``openvino`` (float32, the fastest of the others on a CPU without them,
    results/benchmarks/diffusion.md) elsewhere; any other name is itself."""
    if name != AUTO:
        return name
    return OpenVinoBf16Denoiser.name if has_bf16_units() else OpenVinoDenoiser.name


def precision_of(stepper) -> str:
    """What a built backend computes in: ``bf16`` or ``f32``."""
    return getattr(stepper, "precision", "f32")
