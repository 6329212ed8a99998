"""Explicit-vector building blocks for the fused sampler's numba kernels, written as numba
intrinsics (LLVM IR), where numba's auto-vectoriser falls short (each was measured against the
plain numba loop or the BLAS product it replaces, in the whole sampler).

- :func:`as_float32`: an int32 bit pattern read as a float32 (``2^k`` from its exponent bits),
  so that a written-out exponential stays one vectorisable expression.
- :func:`conv_rows`: ``rows`` output rows of a 1-D convolution over a channels-last layout, 16
  output channels at a time, held in vector registers for the whole reduction (one broadcast
  multiply-add per input value and row). LLVM's own vectoriser keeps such accumulators in memory
  or vectorises the reduction axis with gathers; one BLAS product per tap (16 x 16 matrices) took
  about 1.6-1.7 times as long in the same runs.
- :func:`affine_mish`: GroupNorm's per-channel affine, Mish, the step embedding and (optionally)
  the residual sum for 16 consecutive values (the auto-vectorised loop ran 8 lanes and checked
  aliasing again every 16 values).
- :func:`channel_moments`: per-channel sums and sums of squares over a run of rows (GroupNorm's
  statistics), 16 channels in registers.

``<16 x float>`` is lowered to one AVX-512 register, two AVX2 ones or four SSE ones, whichever the
CPU has. Every running sum, and every multiply that feeds an add, is an explicit ``llvm.fma``:
with a plain ``fadd`` running sum in :func:`channel_moments`, the kernel compiled in the running
process and the same kernel loaded from numba's cache differed by a rounding (so the first run
after a compile gave other results than every later one); the fma form is the same in both, and
the other multiply-add pairs were written the same way so that nothing is left for the compiler
to fuse one way or the other. numba's on-disk cache keys a kernel on its own source file, not on
the intrinsics it inlines; the package therefore keeps that cache in a folder keyed by the content
of every numba module (``smelldiff/__init__.py``), so editing this file starts a fresh cache.
"""

from __future__ import annotations

from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic

LANES = 16
"""Channels per vector in the intrinsics; layers whose width is a multiple of it use them."""

EXP_CLAMP = (-80.0, 20.0)
EXP_LOG2E, EXP_LN2_HI, EXP_LN2_LO = 1.4426950408889634, 0.693359375, -2.12194440e-4
EXP_POLY = (1.0, 1.0, 0.5, 1.6666666e-1, 4.1666667e-2, 8.333e-3, 1.3888e-3)
"""exp(x) = p(r) 2^k with k = floor(x log2 e + 1/2), r = x - k ln 2 (ln 2 split in two for
precision), p the degree-6 polynomial with these coefficients (degree 0 first); relative error
about 3e-7 for x in EXP_CLAMP."""

_VEC = ir.VectorType(ir.FloatType(), LANES)
_I32 = ir.IntType(32)


def _float32_arrays(*arrays, ndim: int | None = None) -> bool:
    return all(isinstance(a, types.Array) and a.dtype == types.float32 and (ndim is None or a.ndim == ndim)
               for a in arrays)


def _integers(*values) -> bool:
    return all(isinstance(v, types.Integer) for v in values)


def _unpack(context, builder, sig, args) -> list:
    """The intrinsic's arguments in LLVM terms: arrays as numba array structs, integers as intp."""
    out = []
    for t, v in zip(sig.args, args, strict=True):
        if isinstance(t, types.Array):
            out.append(context.make_array(t)(context, builder, v))
        elif isinstance(t, types.Integer):
            out.append(context.cast(builder, v, t, types.intp))
        else:
            out.append(None)
    return out


def _at(builder, data, index):
    """Pointer to the 16-float vector of ``data`` starting at element ``index``."""
    return builder.bitcast(builder.gep(data, [index]), _VEC.as_pointer())


def _llvm(builder, name: str, *args):
    """Call the LLVM vector intrinsic ``llvm.<name>.v16f32``."""
    fn = cgutils.get_or_insert_function(builder.module, ir.FunctionType(_VEC, [_VEC] * len(args)),
                                        f"llvm.{name}.v{LANES}f32")
    return builder.call(fn, args)


def _splat(value: float):
    return ir.Constant(_VEC, [float(value)] * LANES)


@intrinsic
def as_float32(typingctx, bits):
    """The float32 whose IEEE bit pattern is the low 32 bits of the integer ``bits``."""
    if not isinstance(bits, types.Integer):
        return None

    def codegen(context, builder, signature, args):
        value = args[0]
        if bits.bitwidth > 32:
            value = builder.trunc(value, ir.IntType(32))
        elif bits.bitwidth < 32:
            value = builder.sext(value, ir.IntType(32)) if bits.signed else builder.zext(value, ir.IntType(32))
        return builder.bitcast(value, ir.FloatType())

    return types.float32(bits), codegen


@intrinsic
def conv_rows(typingctx, z, taps, bias, out, row, pad, col, rows):
    """One block of a zero-padded 1-D convolution over a channels-last layout, in place:

    ``out[row + i, col:col + 16] = bias[col:col + 16]
    + sum_q z.flat[(row + i - pad) C_in + q] * taps[q, col:col + 16]``

    for ``i < rows`` (a literal int) and ``q < taps.shape[0]`` (= kernel C_in: the window of
    ``kernel`` consecutive rows of z is contiguous). z (R, C_in), taps (kernel C_in, C_out),
    bias (C_out,), out (R, C_out): float32, C-contiguous; ``col + 16 <= C_out``. No bounds checks:
    the caller keeps ``row - pad`` to ``row + rows - 1 + pad`` inside z.
    """
    if not (_float32_arrays(z, taps, bias, out) and all(a.layout == "C" for a in (z, taps, bias, out))
            and isinstance(rows, types.IntegerLiteral) and _integers(row, pad, col)):
        return None
    n_rows = rows.literal_value

    def codegen(context, builder, sig, args):
        za, ta, ba, oa, first, padding, column, _ = _unpack(context, builder, sig, args)
        intp = context.get_value_type(types.intp)
        c_in = cgutils.unpack_tuple(builder, za.shape)[1]
        n_q = cgutils.unpack_tuple(builder, ta.shape)[0]
        c_out = cgutils.unpack_tuple(builder, oa.shape)[1]
        lane0_everywhere = ir.Constant(ir.VectorType(_I32, LANES), [0] * LANES)
        start = builder.load(_at(builder, ba.data, column), align=4)
        accumulators = []
        for _ in range(n_rows):  # allocas of whole vectors: promoted to registers by LLVM
            slot = cgutils.alloca_once(builder, _VEC)
            builder.store(start, slot)
            accumulators.append(slot)
        window = builder.mul(builder.sub(first, padding), c_in)  # flat index of row 0's window in z
        with cgutils.for_range(builder, n_q) as loop:
            q = loop.index
            weights = builder.load(_at(builder, ta.data, builder.add(builder.mul(q, c_out), column)), align=4)
            for i, slot in enumerate(accumulators):
                index = builder.add(builder.add(window, builder.mul(ir.Constant(intp, i), c_in)), q)
                scalar = builder.load(builder.gep(za.data, [index]))
                value = builder.insert_element(ir.Constant(_VEC, ir.Undefined), scalar, ir.Constant(_I32, 0))
                broadcast = builder.shuffle_vector(value, ir.Constant(_VEC, ir.Undefined), lane0_everywhere)
                builder.store(_llvm(builder, "fma", broadcast, weights, builder.load(slot)), slot)
        for i, slot in enumerate(accumulators):
            target = builder.add(builder.mul(builder.add(first, ir.Constant(intp, i)), c_out), column)
            builder.store(builder.load(slot), _at(builder, oa.data, target), align=4)
        return context.get_dummy_value()

    return types.void(z, taps, bias, out, row, pad, col, rows), codegen


def _vector_mish_add(builder, y, added):
    """IR for Mish over the 16-float vector y plus ``added``, the scalar kernels' arithmetic
    (:data:`EXP_POLY` exponential; tanh(softplus(y)) = n / (n + 2) with n = e (e + 2))."""
    clamped = _llvm(builder, "minnum", _llvm(builder, "maxnum", y, _splat(EXP_CLAMP[0])), _splat(EXP_CLAMP[1]))
    k = _llvm(builder, "floor", _llvm(builder, "fma", clamped, _splat(EXP_LOG2E), _splat(0.5)))
    r = _llvm(builder, "fma", k, _splat(-EXP_LN2_LO), _llvm(builder, "fma", k, _splat(-EXP_LN2_HI), clamped))
    p = _splat(EXP_POLY[-1])
    for coefficient in EXP_POLY[-2::-1]:
        p = _llvm(builder, "fma", p, r, _splat(coefficient))
    ints = ir.VectorType(_I32, LANES)
    exponent = builder.bitcast(builder.shl(builder.add(builder.fptosi(k, ints), ir.Constant(ints, [127] * LANES)),
                                           ir.Constant(ints, [23] * LANES)), _VEC)
    e = builder.fmul(p, exponent)
    e_plus_2 = _llvm(builder, "fma", p, exponent, _splat(2.0))
    n = builder.fmul(e, e_plus_2)
    ratio = builder.fdiv(n, _llvm(builder, "fma", e, e_plus_2, _splat(2.0)))
    ratio.flags.append("fast")  # as in the fastmath scalar kernels: a reciprocal estimate and a Newton step
    return _llvm(builder, "fma", y, ratio, added)


@intrinsic
def affine_mish(typingctx, z, index, scale, shift, after, col, out, accumulate):
    """16 consecutive values of the 1-D z from ``index``:
    ``value = mish(z * scale[col:col+16] + shift[col:col+16]) + after[col:col+16]``, stored at the
    same place of the 1-D ``out`` (which may be z), or added to it when ``accumulate`` (a literal
    bool) is true; float32, contiguous, no bounds checks."""
    if not (_float32_arrays(z, scale, shift, after, out, ndim=1) and _integers(index, col)
            and isinstance(accumulate, types.BooleanLiteral)):
        return None
    add_to_out = accumulate.literal_value

    def codegen(context, builder, sig, args):
        za, start, sa, ha, aa, column, oa, _ = _unpack(context, builder, sig, args)
        value, factor, offset, added = (builder.load(_at(builder, a.data, at), align=4)
                                        for a, at in ((za, start), (sa, column), (ha, column), (aa, column)))
        result = _vector_mish_add(builder, _llvm(builder, "fma", value, factor, offset), added)
        target = _at(builder, oa.data, start)
        if add_to_out:
            result = builder.fadd(builder.load(target, align=4), result)
        builder.store(result, target, align=4)
        return context.get_dummy_value()

    return types.void(z, index, scale, shift, after, col, out, accumulate), codegen


@intrinsic
def channel_moments(typingctx, z, begin, rows, moments):
    """Per-channel sum and sum of squares of the ``rows`` rows of C values that start at flat index
    ``begin`` of the 1-D z (C = moments.shape[1], a multiple of 16) into ``moments`` (2, C):
    float32 accumulation over the rows (a few tens here), no bounds checks."""
    if not (_float32_arrays(z, ndim=1) and _float32_arrays(moments, ndim=2) and moments.layout == "C"
            and _integers(begin, rows)):
        return None

    def codegen(context, builder, sig, args):
        za, first, n_rows, ma = _unpack(context, builder, sig, args)
        intp = context.get_value_type(types.intp)
        c = cgutils.unpack_tuple(builder, ma.shape)[1]
        with cgutils.for_range(builder, builder.sdiv(c, ir.Constant(intp, LANES))) as columns:
            col = builder.mul(columns.index, ir.Constant(intp, LANES))
            total, square = cgutils.alloca_once(builder, _VEC), cgutils.alloca_once(builder, _VEC)
            builder.store(_splat(0.0), total)
            builder.store(_splat(0.0), square)
            with cgutils.for_range(builder, n_rows) as loop:
                at = builder.add(builder.add(first, builder.mul(loop.index, c)), col)
                value = builder.load(_at(builder, za.data, at), align=4)
                builder.store(_llvm(builder, "fma", value, _splat(1.0), builder.load(total)), total)
                builder.store(_llvm(builder, "fma", value, value, builder.load(square)), square)
            builder.store(builder.load(total), _at(builder, ma.data, col), align=4)
            builder.store(builder.load(square), _at(builder, ma.data, builder.add(c, col)), align=4)
        return context.get_dummy_value()

    return types.void(z, begin, rows, moments), codegen
