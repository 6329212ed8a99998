"""Explicit-vector building blocks for the fused sampler's numba kernels, written as numba
intrinsics (LLVM IR), for the two places where numba's auto-vectoriser falls short.

- :func:`as_float32`: an int32 bit pattern read as a float32 (``2^k`` from its exponent bits),
  so that a written-out exponential stays one vectorisable expression.
- :func:`affine_mish`: GroupNorm's per-channel affine, Mish, the step embedding and (optionally)
  the residual sum for 16 consecutive values at once (the auto-vectorised loop runs 8 lanes and
  re-checks aliasing every 16 values).
- :func:`channel_moments`: per-channel sums and sums of squares over a run of rows (GroupNorm's
  statistics), 16 channels in registers.
- :func:`conv_rows`: ``rows`` output rows of a 1-D convolution over a channels-last layout, 16
  output channels at a time, held in vector registers for the whole reduction (one broadcast
  multiply-add per input value and row). LLVM's own vectoriser either keeps such accumulators in
  memory or vectorises the reduction axis with gathers; BLAS at these sizes (16 x 16 matrices per
  tap) spends more on packing and calls than on arithmetic. ``<16 x float>`` is lowered to one
  AVX-512 register, two AVX2 ones or four SSE ones, whichever the CPU has.
"""

from __future__ import annotations

from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic

LANES = 16
"""Channels per vector in :func:`conv_rows` and :func:`affine_mish`; layers whose width is a
multiple of it use them."""

EXP_CLAMP = (-80.0, 20.0)
EXP_LOG2E, EXP_LN2_HI, EXP_LN2_LO = 1.4426950408889634, 0.693359375, -2.12194440e-4
EXP_POLY = (1.0, 1.0, 0.5, 1.6666666e-1, 4.1666667e-2, 8.333e-3, 1.3888e-3)
"""exp(x) = p(r) 2^k with k = floor(x log2 e + 1/2), r = x - k ln 2 (ln 2 split in two for
precision), p the degree-6 polynomial with these coefficients (degree 0 first); relative error
about 3e-7 for x in EXP_CLAMP."""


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
    f32_arrays = (z, taps, bias, out)
    if not all(isinstance(a, types.Array) and a.dtype == types.float32 and a.layout == "C" for a in f32_arrays):
        return None
    if not (isinstance(rows, types.IntegerLiteral) and all(isinstance(t, types.Integer) for t in (row, pad, col))):
        return None
    n_rows = rows.literal_value
    signature = types.void(z, taps, bias, out, row, pad, col, rows)

    def codegen(context, builder, sig, args):
        za, ta, ba, oa = (context.make_array(t)(context, builder, v) for t, v in zip(sig.args[:4], args[:4]))
        intp = context.get_value_type(types.intp)
        vec = ir.VectorType(ir.FloatType(), LANES)
        first, padding, column = (context.cast(builder, v, t, types.intp) for v, t in zip(args[4:7], sig.args[4:7]))
        c_in = cgutils.unpack_tuple(builder, za.shape)[1]
        n_q = cgutils.unpack_tuple(builder, ta.shape)[0]
        c_out = cgutils.unpack_tuple(builder, oa.shape)[1]
        fma = cgutils.get_or_insert_function(builder.module, ir.FunctionType(vec, [vec, vec, vec]),
                                             f"llvm.fma.v{LANES}f32")
        splat = ir.Constant(ir.VectorType(ir.IntType(32), LANES), [0] * LANES)

        def vector_at(data, index):
            return builder.bitcast(builder.gep(data, [index]), vec.as_pointer())

        start = builder.load(vector_at(ba.data, column), align=4)
        accumulators = []
        for _ in range(n_rows):  # allocas of whole vectors: promoted to registers by LLVM
            slot = cgutils.alloca_once(builder, vec)
            builder.store(start, slot)
            accumulators.append(slot)
        window = builder.mul(builder.sub(first, padding), c_in)  # flat index of row 0's window in z
        with cgutils.for_range(builder, n_q) as loop:
            q = loop.index
            weights = builder.load(vector_at(ta.data, builder.add(builder.mul(q, c_out), column)), align=4)
            for i, slot in enumerate(accumulators):
                index = builder.add(builder.add(window, builder.mul(ir.Constant(intp, i), c_in)), q)
                value = builder.load(builder.gep(za.data, [index]))
                lane0 = builder.insert_element(ir.Constant(vec, ir.Undefined), value, ir.Constant(ir.IntType(32), 0))
                broadcast = builder.shuffle_vector(lane0, ir.Constant(vec, ir.Undefined), splat)
                builder.store(builder.call(fma, [broadcast, weights, builder.load(slot)]), slot)
        for i, slot in enumerate(accumulators):
            target = builder.add(builder.mul(builder.add(first, ir.Constant(intp, i)), c_out), column)
            builder.store(builder.load(slot), vector_at(oa.data, target), align=4)
        return context.get_dummy_value()

    return signature, codegen


def _vector_mish(builder, vec, y):
    """IR for Mish over the float vector y, the same arithmetic as the scalar kernel's
    (:data:`EXP_POLY` exponential, tanh(softplus(y)) = n / (n + 2) with n = e (e + 2))."""
    module = builder.module
    i32 = ir.VectorType(ir.IntType(32), vec.count)

    def const(value):
        return ir.Constant(vec, [float(value)] * vec.count)

    def call(name, *args):
        fn = cgutils.get_or_insert_function(module, ir.FunctionType(vec, [vec] * len(args)), f"llvm.{name}.v{vec.count}f32")
        return builder.call(fn, args)

    clamped = call("minnum", call("maxnum", y, const(EXP_CLAMP[0])), const(EXP_CLAMP[1]))
    k = call("floor", call("fma", clamped, const(EXP_LOG2E), const(0.5)))
    r = call("fma", k, const(-EXP_LN2_LO), call("fma", k, const(-EXP_LN2_HI), clamped))
    p = const(EXP_POLY[-1])
    for coefficient in EXP_POLY[-2::-1]:
        p = call("fma", p, r, const(coefficient))
    exponent = builder.shl(builder.add(builder.fptosi(k, i32), ir.Constant(i32, [127] * vec.count)),
                           ir.Constant(i32, [23] * vec.count))
    e = builder.fmul(p, builder.bitcast(exponent, vec))
    n = builder.fmul(e, builder.fadd(e, const(2.0)))
    ratio = builder.fdiv(n, builder.fadd(n, const(2.0)))
    ratio.flags.append("fast")  # as in the fastmath scalar kernels: reciprocal estimate + Newton step, not a full divide
    return builder.fmul(y, ratio)


@intrinsic
def affine_mish(typingctx, z, index, scale, shift, after, col, out, accumulate):
    """16 consecutive values of the 1-D z from ``index``:
    ``value = mish(z * scale[col:col+16] + shift[col:col+16]) + after[col:col+16]``, stored at the
    same place of the 1-D ``out`` (which may be z), or added to it when ``accumulate`` (a literal
    bool) is true; float32, contiguous, no bounds checks."""
    if not all(isinstance(a, types.Array) and a.ndim == 1 and a.dtype == types.float32
               for a in (z, scale, shift, after, out)):
        return None
    if not (isinstance(index, types.Integer) and isinstance(col, types.Integer)
            and isinstance(accumulate, types.BooleanLiteral)):
        return None
    add_to_out = accumulate.literal_value
    signature = types.void(z, index, scale, shift, after, col, out, accumulate)

    def codegen(context, builder, sig, args):
        arrays = [context.make_array(sig.args[i])(context, builder, args[i]) for i in (0, 2, 3, 4, 6)]
        start, column = (context.cast(builder, args[i], sig.args[i], types.intp) for i in (1, 5))
        vec = ir.VectorType(ir.FloatType(), LANES)
        pointers = [builder.bitcast(builder.gep(a.data, [at]), vec.as_pointer())
                    for a, at in zip(arrays, (start, column, column, column, start))]
        value, factor, offset, added = (builder.load(ptr, align=4) for ptr in pointers[:4])
        y = builder.call(cgutils.get_or_insert_function(builder.module, ir.FunctionType(vec, [vec] * 3),
                                                        f"llvm.fma.v{LANES}f32"), [value, factor, offset])
        result = builder.fadd(_vector_mish(builder, vec, y), added)
        if add_to_out:
            result = builder.fadd(builder.load(pointers[4], align=4), result)
        builder.store(result, pointers[4], align=4)
        return context.get_dummy_value()

    return signature, codegen


@intrinsic
def channel_moments(typingctx, z, begin, rows, moments):
    """Per-channel sum and sum of squares of the ``rows`` rows of C values that start at flat index
    ``begin`` of the 1-D z (C = moments.shape[1], a multiple of 16) into ``moments`` (2, C):
    float32 accumulation over the rows (a few tens here), no bounds checks."""
    if not (isinstance(z, types.Array) and z.ndim == 1 and z.dtype == types.float32 and isinstance(moments, types.Array)
            and moments.ndim == 2 and moments.dtype == types.float32 and moments.layout == "C"):
        return None
    if not (isinstance(begin, types.Integer) and isinstance(rows, types.Integer)):
        return None
    signature = types.void(z, begin, rows, moments)

    def codegen(context, builder, sig, args):
        za, ma = context.make_array(sig.args[0])(context, builder, args[0]), context.make_array(sig.args[3])(
            context, builder, args[3])
        first, n_rows = (context.cast(builder, args[i], sig.args[i], types.intp) for i in (1, 2))
        intp = context.get_value_type(types.intp)
        vec = ir.VectorType(ir.FloatType(), LANES)
        c = cgutils.unpack_tuple(builder, ma.shape)[1]
        fma = cgutils.get_or_insert_function(builder.module, ir.FunctionType(vec, [vec] * 3), f"llvm.fma.v{LANES}f32")

        def vector_at(data, index):
            return builder.bitcast(builder.gep(data, [index]), vec.as_pointer())

        n_cols = builder.sdiv(c, ir.Constant(intp, LANES))
        with cgutils.for_range(builder, n_cols) as columns:
            col = builder.mul(columns.index, ir.Constant(intp, LANES))
            total, square = cgutils.alloca_once(builder, vec), cgutils.alloca_once(builder, vec)
            builder.store(ir.Constant(vec, [0.0] * LANES), total)
            builder.store(ir.Constant(vec, [0.0] * LANES), square)
            with cgutils.for_range(builder, n_rows) as loop:
                value = builder.load(vector_at(za.data, builder.add(builder.add(first, builder.mul(loop.index, c)), col)),
                                     align=4)
                builder.store(builder.fadd(builder.load(total), value), total)
                builder.store(builder.call(fma, [value, value, builder.load(square)]), square)
            builder.store(builder.load(total), vector_at(ma.data, col), align=4)
            builder.store(builder.load(square), vector_at(ma.data, builder.add(c, col)), align=4)
        return context.get_dummy_value()

    return signature, codegen
