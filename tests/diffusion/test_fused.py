"""The fused numba sampler against the torch reference (``sample_loop`` and its parts).

With random weights and random maps a 64-step loop is chaotic (float rounding grows step by
step), so the parts are compared tightly on random small denoisers, and whole loops on the
released checkpoints, where sampling is well conditioned."""

import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import torch

from smelldiff.diffusion import fused
from smelldiff.diffusion.fused import FusedSampler
from smelldiff.diffusion.guidance import ClearanceGuidance, Guidance
from smelldiff.diffusion.models import V1, V3
from smelldiff.diffusion.sampling import apply_step, ddim_coefficients, ddpm_coefficients, inpaint
from smelldiff.diffusion.schedule import DDPMSchedule
from smelldiff.planning.diffusion import DiffusionPlanner
from smelldiff.world import PlanningMaps, load_room

START, GOAL = torch.tensor([-0.8, -0.6]), torch.tensor([0.8, 0.6])


@pytest.fixture(scope="module")
def maps():
    return PlanningMaps(load_room("planning_map"))


# v3 with 8 channels: the BLAS / scalar paths; 32: two vector columns; horizon 20: a partial block of rows
@pytest.mark.parametrize("network", [{"channels": 16}, {"channels": 8, "horizon": 20},
                                     {"channels": 32, "horizon": 20}])
def test_fused_denoiser_matches_torch(network):
    torch.manual_seed(0)
    net = V3(**network).eval()
    sampler = FusedSampler(net)
    m = torch.rand(3, 64, 64)
    x = torch.randn(5, net.horizon, 2).clamp(-1, 1)
    with torch.inference_mode():
        cond = net.condition(START.expand(5, 2), GOAL.expand(5, 2), m[None].expand(5, -1, -1, -1), steps=range(64))
        for k in (0, 17, 63):
            ref = net.denoise(x, torch.full((5,), k), cond).numpy()
            out = sampler.denoise(x.numpy().copy(), k, START, GOAL, m)
            np.testing.assert_allclose(out, ref, atol=1e-5 * np.abs(ref).max())


@pytest.mark.parametrize("scale", [0.0, 5.0])
@pytest.mark.parametrize("ddim", [False, True])
def test_fused_step_matches_torch(scale, ddim, maps):
    schedule = DDPMSchedule()
    coef = ddim_coefficients(schedule, 40, 32, eta=0.5) if ddim else ddpm_coefficients(schedule, 40, 39)
    g = torch.Generator().manual_seed(2)
    x, eps, noise = (torch.randn(4, 32, 2, generator=g) * 0.6 for _ in range(3))
    guide = ClearanceGuidance(maps.clearance, maps.grid, Guidance(scale=scale))
    mean, std = apply_step(coef, x, eps)
    ref = inpaint(guide(mean, 40) + std * noise, START.expand(4, 2), GOAL.expand(4, 2))
    out = x.numpy().copy()
    fields, params = fused.guidance_arrays(guide)
    fused._advance(out, eps.numpy(), np.array(coef), noise.numpy(), fields, params, START.numpy(), GOAL.numpy())
    np.testing.assert_allclose(out, ref.numpy(), atol=1e-6)


@pytest.mark.parametrize("model", ["v3", "v3_c32"])
def test_fused_loop_matches_torch_on_released_checkpoints(model, maps):
    runs = {}
    for backend in ("fused", "torch"):
        planner = DiffusionPlanner(model=model, backend=backend, samples=3, guidance=5.0, seed=4)
        runs[backend] = planner.propose(maps, [1.0, 1.0], [9.0, 5.0])[0]
    np.testing.assert_allclose(runs["fused"], runs["torch"], atol=0.01)  # m; cells are 0.1 m
    np.testing.assert_allclose(runs["fused"][:, 0], np.tile([1.0, 1.0], (3, 1)), atol=1e-5)
    again = DiffusionPlanner(model=model, samples=3, guidance=5.0, seed=4).propose(maps, [1.0, 1.0], [9.0, 5.0])[0]
    np.testing.assert_array_equal(again, runs["fused"])


def test_fused_rejects_other_networks():
    for net in (torch.nn.Linear(2, 2), V1()):
        with pytest.raises(TypeError, match="supports V3"):
            FusedSampler(net)


_DENOISE_ONCE = """
import sys, torch
from smelldiff.diffusion.fused import FusedSampler
from smelldiff.diffusion.models import V3
torch.manual_seed(0)
net = V3(channels=16).eval()
x = torch.randn(4, 32, 2).clamp(-1, 1).numpy()
out = FusedSampler(net).denoise(x, 17, torch.tensor([-0.8, -0.6]), torch.tensor([0.8, 0.6]), torch.rand(3, 64, 64))
sys.stdout.write(out.tobytes().hex())
"""


def test_fused_kernels_compiled_and_cached_give_identical_results(tmp_path):
    # the first process compiles the kernels into an empty numba cache, the second loads them from it
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path)}
    runs = [subprocess.run([sys.executable, "-c", _DENOISE_ONCE], env=env, capture_output=True, text=True, check=True,
                           cwd=Path(__file__).resolve().parents[2]).stdout for _ in range(2)]
    assert runs[0] and runs[0] == runs[1]
