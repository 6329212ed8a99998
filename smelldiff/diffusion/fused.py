"""Fused CPU sampler for V3: ``sample_loop``'s reverse diffusion (denoiser, DDPM/DDIM update, the
paper's clearance guidance, endpoint inpainting) for N samples of one request in a single numba
function over the denoiser's weights exported to float32 arrays.

Why it exists: at 1-10 samples V3's step is bound by dispatch, not by arithmetic, in every library
backend (``python -m benchmarks diffusion`` compares them; V1's fused loop was removed once the
library backends met the latency targets). V3's convolutions and GroupNorm + Mish, whose 16 x 16
matrices are too small for BLAS to pay, run as 16-lane vector code (:mod:`smelldiff.diffusion.simd`)
whenever the width is a multiple of 16 (one BLAS product per tap otherwise, one BLAS thread);
everything else is plain loops. The guidance step is the guidance's own kernel
(:func:`~smelldiff.diffusion.guidance.point_step`). Every step's block embeddings are computed once
in torch for the request, not once per sample. The noise is drawn beforehand from
the same torch generator in the same order as ``sample_loop``, so both give the same samples up
to float rounding (tested).
"""

from __future__ import annotations

import numba as nb
import numpy as np
import torch
from einops import rearrange
from numba import literally
from threadpoolctl import ThreadpoolController

from smelldiff.diffusion.blocks import ResidualTemporalBlock
from smelldiff.diffusion.guidance import ClearanceGuidance, bilinear3, point_step
from smelldiff.diffusion.models import V3
from smelldiff.diffusion.schedule import DDPMSchedule
from smelldiff.diffusion.simd import (
    EXP_CLAMP,
    EXP_LN2_HI,
    EXP_LN2_LO,
    EXP_LOG2E,
    EXP_POLY,
    LANES,
    affine_mish,
    as_float32,
    channel_moments,
    conv_rows,
)

F32 = np.float32
_BLAS = ThreadpoolController()


def _f32(t: torch.Tensor) -> np.ndarray:
    return np.ascontiguousarray(t.detach().cpu().numpy(), dtype=F32)


# ---------------------------------------------------------------------------- numba kernels
# numpy's error model: a float division is not checked for zero (Python's check would keep loops
# from vectorising); fastmath lets reductions vectorise.
_kernel = nb.njit(cache=True, fastmath=True, error_model="numpy")
_LOW, _HIGH = np.float32(EXP_CLAMP[0]), np.float32(EXP_CLAMP[1])
_LOG2E, _LN2_HI, _LN2_LO = np.float32(EXP_LOG2E), np.float32(EXP_LN2_HI), np.float32(EXP_LN2_LO)
_POLY = tuple(np.float32(c) for c in EXP_POLY)


@_kernel
def _exp(x):
    """exp(x) for x clamped to EXP_CLAMP (:data:`~smelldiff.diffusion.simd.EXP_POLY`): written out
    (no libm call) so that the loops using it vectorise."""
    xc = min(max(x, _LOW), _HIGH)
    k = np.floor(xc * _LOG2E + np.float32(0.5))
    r = xc - k * _LN2_HI - k * _LN2_LO
    p = _POLY[0] + r * (_POLY[1] + r * (_POLY[2] + r * (_POLY[3] + r * (_POLY[4] + r * (_POLY[5] + r * _POLY[6])))))
    return p * as_float32((np.int32(k) + np.int32(127)) << 23)


@_kernel
def _mish_value(v):
    """torch's Mish v tanh(softplus(v)), with tanh(log(1 + e)) = n / (n + 2), n = e (e + 2), e = exp(v);
    it rounds to v above 20, where torch's softplus is linear."""
    e = _exp(v)
    n = e * (e + np.float32(2.0))
    return v * (n / (n + np.float32(2.0)))


@_kernel
def _advance(x, eps, coef, noise, fields, guide, start, goal):
    """One step in place: x0 estimate (clipped), mean = p x0 + q x, clearance guidance, scheduled
    noise, endpoint inpainting. coef = (sqrt a, sqrt(1 - a), p, q, std); guide = (scale, activation,
    2 / extent_x, 2 / extent_y), scale 0 = off; fields [D, dD/dx, dD/dy] (3, ny, nx)."""
    sqrt_a, sqrt_1m_a, p, q, std = coef[0], coef[1], coef[2], coef[3], coef[4]
    b, h = x.shape[0], x.shape[1]
    for i in range(b):
        for k in range(h):
            for d in range(2):
                x0 = min(max((x[i, k, d] - sqrt_1m_a * eps[i, k, d]) / sqrt_a, -1.0), 1.0)
                x[i, k, d] = p * x0 + q * x[i, k, d]
            if guide[0] != 0.0:  # the paper's form: the waypoint's own capped step
                sx, sy, _ = point_step(fields, x[i, k, 0], x[i, k, 1], guide[0], guide[1])
                x[i, k, 0] += sx * guide[2]
                x[i, k, 1] += sy * guide[3]
            if std != 0.0:
                for d in range(2):
                    x[i, k, d] += std * noise[i, k, d]
        for d in range(2):
            x[i, 0, d] = start[d]
            x[i, h - 1, d] = goal[d]


# V3 keeps its activations channels-last in a padded layout: sample i owns rows
# [i S, (i + 1) S) of a (B S, C) array, S = H + 2 P (P = kernel // 2), with its H waypoints in
# the middle and zero rows around them, which supply the convolutions' zero padding. The window
# of ``kernel`` rows around a waypoint is then one contiguous run of kernel C values, and a
# convolution is one product with the taps stacked as (kernel C_in, C_out).
_CONV_ROWS = 8  # output rows per vector block: 8 accumulators hide the multiply-add latency


@_kernel
def _conv1d(z, taps, bias, b, h, product, out):
    """Conv1d (zero padding) of the padded z (B S, C_in) with taps (kernel C_in, C_out) (row
    j C_in + i: input channel i at tap j) plus bias, into the waypoint rows of ``out`` (B S, C_out),
    whose padding rows are zero and stay zero. With C_out a multiple of 16, vector blocks
    (:func:`~smelldiff.diffusion.simd.conv_rows`); otherwise one BLAS product per tap, out[P:R-P] +=
    Z[j:j+R-2P] W_j, on contiguous row ranges with ``product`` (B S - 2 P, C_out) as scratch."""
    rows, c_out = out.shape
    c_in = z.shape[1]
    kernel = taps.shape[0] // c_in
    pad = kernel // 2
    size = h + 2 * pad
    if c_out % LANES == 0:
        for i in range(b):
            for col in range(0, c_out, LANES):
                t = 0
                while t + _CONV_ROWS <= h:
                    conv_rows(z, taps, bias, out, i * size + pad + t, pad, col, _CONV_ROWS)
                    t += _CONV_ROWS
                while t < h:
                    conv_rows(z, taps, bias, out, i * size + pad + t, pad, col, 1)
                    t += 1
        return
    inner = rows - 2 * pad
    target = out.ravel()[pad * c_out:(rows - pad) * c_out]
    source = product.ravel()
    target[:] = 0.0
    for j in range(kernel):
        np.dot(z[j:j + inner], taps[j * c_in:(j + 1) * c_in], product)
        for q in range(inner * c_out):
            target[q] += source[q]
    for i in range(b):
        for r in range(i * size, (i + 1) * size):
            if i * size + pad <= r < i * size + pad + h:
                for c in range(c_out):
                    out[r, c] += bias[c]
            else:
                for c in range(c_out):
                    out[r, c] = 0.0


@_kernel
def _group_norm_mish(z, affine, b, h, groups, shift_after, moments, scale_shift, out, accumulate):
    """GroupNorm of the padded z (B S, C) over (C / groups channels x H waypoints) per sample (eps
    1e-5; per-channel sums over the H waypoints in float32, the group statistics in
    float64), the per-channel affine (2, C), Mish, plus ``shift_after`` (C,) (the block's step
    embedding, zeros for none), into the waypoint rows of ``out`` (B S, C; may be z), or added to
    them when ``accumulate`` (a literal bool: the residual sum). Padding rows are not touched.
    ``moments`` and ``scale_shift`` (2, C) float32 are scratch."""
    literally(accumulate)
    c = z.shape[1]
    c_per = c // groups
    pad = (z.shape[0] // b - h) // 2
    n = h * c
    flat, target = z.ravel(), out.ravel()
    total, square = moments[0], moments[1]
    scale, shift = scale_shift[0], scale_shift[1]
    for i in range(b):
        begin = (i * (h + 2 * pad) + pad) * c
        if c % LANES == 0:
            channel_moments(flat, begin, h, moments)
        else:
            block = flat[begin:begin + n]  # the H waypoint rows (a slice: the sums below vectorise over it)
            total[:] = 0.0
            square[:] = 0.0
            for t in range(h):
                for ch in range(c):
                    v = block[t * c + ch]
                    total[ch] += v
                    square[ch] += v * v
        for g in range(groups):
            s1, s2 = 0.0, 0.0  # float64 from here on
            for ch in range(g * c_per, (g + 1) * c_per):
                s1 += total[ch]
                s2 += square[ch]
            mean = s1 / (c_per * h)
            inv = 1.0 / np.sqrt(max(s2 / (c_per * h) - mean * mean, 0.0) + 1e-5)
            for ch in range(g * c_per, (g + 1) * c_per):
                scale[ch] = inv * affine[0, ch]
                shift[ch] = affine[1, ch] - mean * inv * affine[0, ch]
        if c % LANES == 0:
            for t in range(h):
                for col in range(0, c, LANES):
                    affine_mish(flat, begin + t * c + col, scale, shift, shift_after, col, target, accumulate)
            continue
        for t in range(h):
            for ch in range(c):
                j = begin + t * c + ch
                value = _mish_value(flat[j] * scale[ch] + shift[ch]) + shift_after[ch]
                target[j] = target[j] + value if accumulate else value


@_kernel
def _v3_workspace(b, h, c, kernel):
    """Buffers for :func:`_v3_eps`: activations z / u / v (padded rows, zeros), the
    per-tap product of the BLAS convolution and the GroupNorm scratch."""
    rows = b * (h + 2 * (kernel // 2))
    f32 = np.float32
    return (np.zeros((rows, c), f32), np.zeros((rows - 2 * (kernel // 2), c), f32),
            np.zeros((rows, c), f32), np.zeros((rows, c), f32), np.zeros((2, c), f32), np.zeros((2, c), f32))


@_kernel
def _v3_eps(x, k, maps, ends, w_in, b_in, conv1, cb1, gn1, conv2, cb2, gn2, tables, w_out, b_out,
            kernel, groups, work):
    """V3's noise prediction at step index k for x (B, H, 2) -> (B, H, 2); maps (3, my, mx);
    w_in (9, C), conv taps (blocks, kernel C, C), w_out (C, 2); ``work`` from :func:`_v3_workspace`."""
    z, product, u, v, moments, scale_shift = work
    b, h = x.shape[0], x.shape[1]
    c = z.shape[1]
    pad = kernel // 2
    size = h + 2 * pad
    constant = b_in.copy()  # bias plus the share of the start/goal features, the same at every waypoint
    for e in range(4):
        constant += ends[e] * w_in[5 + e]
    zf = z.ravel()
    for i in range(b):
        for t in range(h):
            r = i * size + pad + t  # flat indices, not row views: a view per waypoint costs more than the work
            f0, f1, f2 = bilinear3(maps, x[i, t, 0], x[i, t, 1])
            for ch in range(c):
                zf[r * c + ch] = (constant[ch] + f0 * w_in[0, ch] + f1 * w_in[1, ch] + f2 * w_in[2, ch]
                                  + x[i, t, 0] * w_in[3, ch] + x[i, t, 1] * w_in[4, ch])
    none = np.zeros(c, dtype=x.dtype)
    for j in range(tables.shape[0]):
        _conv1d(z, conv1[j], cb1[j], b, h, product, u)
        _group_norm_mish(u, gn1[j], b, h, groups, tables[j, k], moments, scale_shift, u, False)
        _conv1d(u, conv2[j], cb2[j], b, h, product, v)
        _group_norm_mish(v, gn2[j], b, h, groups, none, moments, scale_shift, z, True)  # z += block(z)
    eps = np.empty_like(x)
    for i in range(b):
        for t in range(h):
            r = i * size + pad + t
            for d in range(2):
                total = b_out[d]
                for ch in range(c):
                    total += zf[r * c + ch] * w_out[ch, d]
                eps[i, t, d] = total
    return eps


@_kernel
def _sample_v3(x, noise, coefs, step_index, fields, guide, start, goal, maps, ends,
               w_in, b_in, conv1, cb1, gn1, conv2, cb2, gn2, tables, w_out, b_out, kernel, groups):
    """The whole loop for V3; x (B, H, 2) is x_T after inpainting and is overwritten with x_0."""
    work = _v3_workspace(x.shape[0], x.shape[1], w_in.shape[1], kernel)
    for s in range(coefs.shape[0]):
        eps = _v3_eps(x, step_index[s], maps, ends, w_in, b_in, conv1, cb1, gn1, conv2, cb2, gn2, tables,
                      w_out, b_out, kernel, groups, work)
        _advance(x, eps, coefs[s], noise[s], fields, guide, start, goal)
    return x


# ---------------------------------------------------------------------------- weights
def _v3_weights(net: V3) -> dict:
    blocks: list[ResidualTemporalBlock] = list(net.blocks)
    if any(not isinstance(b.skip, torch.nn.Identity) for b in blocks):
        raise ValueError("the fused V3 sampler needs equal input and output channels in every block")
    if any(not (isinstance(b.emb[0], torch.nn.Mish) and isinstance(b.emb[1], torch.nn.Linear)) for b in blocks):
        raise ValueError("the fused V3 sampler expects Mish -> Linear step projections")

    def conv(i):  # (C_out, C_in, kernel) -> (kernel C_in, C_out): the (C_in, C_out) matrices of the taps stacked
        return _f32(torch.stack([rearrange(getattr(b, f"block{i}")[0].weight, "o i k -> (k i) o") for b in blocks]))

    def norm(i):
        return _f32(torch.stack([torch.stack([getattr(b, f"block{i}")[1].weight, getattr(b, f"block{i}")[1].bias])
                                 for b in blocks]))

    return {
        "w_in": _f32(net.inp.weight[:, :, 0].T), "b_in": _f32(net.inp.bias),
        "conv1": conv(1), "cb1": _f32(torch.stack([b.block1[0].bias for b in blocks])), "gn1": norm(1),
        "conv2": conv(2), "cb2": _f32(torch.stack([b.block2[0].bias for b in blocks])), "gn2": norm(2),
        "w_out": _f32(net.out.weight[:, :, 0].T), "b_out": _f32(net.out.bias),
        "kernel": int(blocks[0].block1[0].kernel_size[0]), "groups": int(blocks[0].block1[1].num_groups),
    }


def guidance_arrays(guidance: ClearanceGuidance | None) -> tuple[np.ndarray, np.ndarray]:
    """The kernels' form of a guidance: fields [D, dD/dx, dD/dy] (3, ny, nx) and (scale, activation
    m, 2 / extent_x, 2 / extent_y); scale 0 (or no guidance) switches it off."""
    if guidance is None or guidance.scale == 0.0:
        return np.zeros((3, 1, 1), dtype=F32), np.zeros(4)
    return guidance.fields, np.array([guidance.scale, guidance.activation, *guidance.to_normalised.tolist()])


class FusedSampler:
    """The fused loop for a V3 denoiser in eval mode (weights copied at construction, step
    embeddings cached: the denoiser must not change afterwards)."""

    ARCHITECTURES = ("v3",)

    def __init__(self, net: torch.nn.Module):
        if not isinstance(net, V3):
            raise TypeError(f"the fused sampler supports V3 denoisers, got {type(net).__name__}")
        self.weights = _v3_weights(net)
        self.net = net
        self._time: dict[int, torch.Tensor] = {}
        # the blocks' step projections stacked: (blocks C, E) and (blocks C,)
        self._projection = (torch.cat([b.emb[1].weight for b in net.blocks]).detach(),
                            torch.cat([b.emb[1].bias for b in net.blocks]).detach())

    @torch.inference_mode()
    def _v3_tables(self, start: torch.Tensor, goal: torch.Tensor, n_steps: int) -> np.ndarray:
        """V3.condition's per-step block embeddings (blocks, T, C) for one request, with the step
        embedding of every step computed once per sampler and the blocks' Mish -> Linear
        projections as one stacked product (about 0.1 ms a request instead of 0.65 ms)."""
        net = self.net
        if n_steps not in self._time:
            self._time[n_steps] = net.time(torch.arange(n_steps))
        e = self._time[n_steps] + net.goal(torch.cat([start.reshape(2), goal.reshape(2)]))  # (T, E)
        table = torch.nn.functional.linear(torch.nn.functional.mish(e), *self._projection)  # (T, blocks C)
        return _f32(table.reshape(n_steps, len(net.blocks), -1).transpose(0, 1))

    @torch.inference_mode()
    def _request(self, start: torch.Tensor, goal: torch.Tensor, maps: torch.Tensor, n_steps: int) -> tuple:
        """The request's arrays for the kernels after x and the step data: the maps, endpoints,
        weights and step table."""
        w = self.weights
        tables = self._v3_tables(start, goal, n_steps)
        ends = np.concatenate([_f32(start.reshape(2)), _f32(goal.reshape(2))])
        return (_f32(maps), ends, w["w_in"], w["b_in"], w["conv1"], w["cb1"], w["gn1"], w["conv2"], w["cb2"],
                w["gn2"], tables, w["w_out"], w["b_out"], w["kernel"], w["groups"])

    def denoise(self, x: np.ndarray, k: int, start: torch.Tensor, goal: torch.Tensor, maps: torch.Tensor,
                n_steps: int = 64) -> np.ndarray:
        """One noise prediction (B, H, 2) at step index ``k`` for waypoints x (B, H, 2), float32."""
        x = np.ascontiguousarray(x, dtype=F32)
        request = self._request(start, goal, maps, n_steps)
        with _BLAS.limit(limits=1, user_api="blas"):
            return _v3_eps(x, k, *request, _v3_workspace(x.shape[0], x.shape[1], request[2].shape[1], request[-2]))

    @torch.inference_mode()
    def sample(self, schedule: DDPMSchedule, start: torch.Tensor, goal: torch.Tensor, maps: torch.Tensor, n: int,
               horizon: int, generator: torch.Generator, steps: list[int], coefficients,
               guidance: ClearanceGuidance | None = None) -> torch.Tensor:
        """``n`` samples (n, horizon, 2) in the normalised frame for one request: start/goal (2,),
        maps (3, h, w); ``coefficients(schedule, t, t_prev)`` gives a step's (sqrt a, sqrt(1 - a),
        p, q, std) (:func:`~smelldiff.diffusion.sampling.ddpm_coefficients` or a DDIM one)."""
        coefs = np.array([coefficients(schedule, t, steps[i + 1] if i + 1 < len(steps) else -1)
                          for i, t in enumerate(steps)], dtype=np.float64)
        x = torch.randn((n, horizon, 2), generator=generator, dtype=torch.float32).numpy().copy()
        noise = np.zeros((len(steps), n, horizon, 2), dtype=F32)
        for i, std in enumerate(coefs[:, 4]):
            if std != 0.0:  # drawn in sample_loop's order: x_T, then one draw per noisy step
                noise[i] = torch.randn((n, horizon, 2), generator=generator, dtype=torch.float32).numpy()
        s, g = _f32(start.reshape(2)), _f32(goal.reshape(2))
        x[:, 0], x[:, -1] = s, g
        fields, guide = guidance_arrays(guidance)
        request = self._request(start, goal, maps, schedule.n_steps)
        with _BLAS.limit(limits=1, user_api="blas"):
            _sample_v3(x, noise, coefs, np.asarray(steps, dtype=np.int64), fields, guide, s, g, *request)
        return torch.from_numpy(x)
