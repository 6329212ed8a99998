"""The diffusion planner on released checkpoints made here with random weights: every code path is
real (loading, batched sampling, guidance, selection, projection, repair); only the weights are
untrained, which makes the repair property test harder, not easier."""

import sys

import numpy as np
import pytest
import torch
from hypothesis import given, settings
from hypothesis import strategies as st

from smelldiff.diffusion.guidance import ClearanceGuidance, Guidance
from smelldiff.diffusion.models import V1, V3, V4
from smelldiff.diffusion.release import save_release
from smelldiff.diffusion.sampling import sample_loop
from smelldiff.diffusion.schedule import DDPMSchedule
from smelldiff.planning import PlanningInputError
from smelldiff.planning.diffusion import DiffusionPlanner
from smelldiff.world import PlanningMaps, load_room, path_valid, procedural_room

META = {"diffusion_steps": 64, "beta_start": 1e-4, "beta_end": 0.02}


@pytest.fixture(scope="module")
def releases(tmp_path_factory):
    folder = tmp_path_factory.mktemp("releases")
    torch.manual_seed(0)
    save_release(folder / "v1", V1().eval(), "v1", {}, {**META, "map_size": [60, 100]})
    save_release(folder / "v3", V3().eval(), "v3", {}, {**META, "map_size": [64, 64]})
    save_release(folder / "v4", V4().eval(), "v4", {}, {**META, "map_size": [60, 100],
                                                         "map_inputs": ["concentration", "auxiliary", "occupancy",
                                                                        "clearance"]})
    return folder


def test_guidance_scale_zero_is_bit_identical(releases):
    maps = PlanningMaps(load_room("planning_map"))
    net = DiffusionPlanner(model=str(releases / "v3")).net
    args = (net, DDPMSchedule(), torch.tensor([[-0.8, -0.6]]), torch.tensor([[0.8, 0.6]]),
            torch.rand(1, 3, 64, 64), 32)
    a = sample_loop(*args, torch.Generator().manual_seed(3))
    b = sample_loop(*args, torch.Generator().manual_seed(3),
                    guide_fn=ClearanceGuidance(maps.clearance, maps.grid, Guidance(scale=0.0)))
    assert torch.equal(a, b)
    c = sample_loop(*args, torch.Generator().manual_seed(3), guide_fn=ClearanceGuidance(maps.clearance, maps.grid))
    assert not torch.equal(a, c) and torch.equal(c[:, 0], a[:, 0]) and torch.equal(c[:, -1], a[:, -1])


class Counting:
    """A denoiser that counts its network evaluations."""

    def __init__(self, net):
        self.net, self.calls = net, 0

    def condition(self, *args, **kwargs):
        return self.net.condition(*args, **kwargs)

    def denoise(self, x, t, cond):
        self.calls += 1
        return self.net.denoise(x, t, cond)


def test_recurrence_takes_guided_steps_again_and_once_is_bit_identical(releases):
    maps = PlanningMaps(load_room("planning_map"))
    net = Counting(DiffusionPlanner(model=str(releases / "v3")).net)
    args = (net, DDPMSchedule(), torch.tensor([[-0.8, -0.6]]), torch.tensor([[0.8, 0.6]]),
            torch.rand(1, 3, 64, 64, generator=torch.Generator().manual_seed(1)), 32)
    once = ClearanceGuidance(maps.clearance, maps.grid, Guidance(last_steps=4))
    a = sample_loop(*args, torch.Generator().manual_seed(3), guide_fn=lambda m, t: once(m, t))  # no repeats()
    b = sample_loop(*args, torch.Generator().manual_seed(3), guide_fn=once)
    assert torch.equal(a, b) and net.calls == 2 * 64
    net.calls = 0
    thrice = ClearanceGuidance(maps.clearance, maps.grid, Guidance(last_steps=4, recurrence=3))
    c = sample_loop(*args, torch.Generator().manual_seed(3), guide_fn=thrice)
    assert net.calls == 64 + 2 * 3  # steps 3, 2 and 1 three times; step 0 (no noise follows) once
    assert not torch.equal(b, c) and torch.equal(c[:, 0], b[:, 0]) and torch.equal(c[:, -1], b[:, -1])


def test_batched_best_of_n_seeded_and_rules(releases):
    maps = PlanningMaps(load_room("planning_map"))
    c = np.tile(np.linspace(0, 1, maps.grid.shape[1]), (maps.grid.shape[0], 1))
    a = DiffusionPlanner(model=str(releases / "v1"), samples=4, seed=5).propose(maps, [1.0, 1.0], [9.0, 5.0], c)[0]
    b = DiffusionPlanner(model=str(releases / "v1"), samples=4, seed=5).propose(maps, [1.0, 1.0], [9.0, 5.0], c)[0]
    np.testing.assert_array_equal(a, b)
    assert a.shape == (4, 32, 2) and np.allclose(a[:, 0], [1.0, 1.0], atol=1e-5)
    for rule in ("max_exposure", "first", "shortest"):
        r = DiffusionPlanner(model=str(releases / "v1"), samples=4, seed=5, selection=rule,
                             max_length_ratio=None).plan(maps, [1.0, 1.0], [9.0, 5.0], c)  # untrained: detours
        assert r.success and path_valid(maps.inflated, 0.1, r.path) and r.info["samples"] == 4
        if rule == "first":
            assert r.info["selected"] == 0
    with pytest.raises(PlanningInputError, match="inside an inflated obstacle"):
        DiffusionPlanner(model=str(releases / "v1"), samples=1).plan(maps, [2.3, 2.0], [9.0, 5.0])
    with pytest.raises(ValueError, match="selection"):
        DiffusionPlanner(model=str(releases / "v1"), selection="best")


@given(st.sampled_from(["scattered", "cluttered"]), st.integers(0, 10_000), st.sampled_from([0.0, 5.0]),
       st.sampled_from(["v1", "v3", "v4"]))
@settings(max_examples=8, deadline=None)
def test_repaired_routes_are_always_valid(releases, kind, seed, scale, model):
    room = procedural_room(kind, seed)
    maps = PlanningMaps(room)
    rng = np.random.default_rng(seed)
    free = maps.grid.centre_of(np.argwhere(~maps.inflated))
    a, b = free[rng.integers(len(free), size=2)]
    r = DiffusionPlanner(model=str(releases / model), samples=2, guidance=Guidance(scale=scale), seed=seed,
                         max_length_ratio=None).plan(maps, a, b)  # validity alone: untrained nets detour
    assert r.success, r.reason
    assert path_valid(maps.inflated, maps.grid.resolution, r.path)
    np.testing.assert_allclose(r.path[0], a, atol=1e-5)
    np.testing.assert_allclose(r.path[-1], b, atol=1e-5)
    assert 0 <= r.info["repaired_segments"] <= 31 and 0 <= r.info["projected_waypoints"] <= 32


def test_a_detour_or_a_route_from_invalid_proposals_only_is_reported_as_such(releases):
    # the untrained network's proposals are noise: none is valid, and the repaired route detours
    maps = PlanningMaps(load_room("planning_map"))
    planner = DiffusionPlanner(model=str(releases / "v1"), samples=2, seed=0)
    r = planner.plan(maps, [1.0, 1.0], [9.0, 5.0])
    assert r.info["raw_valid_proposals"] == 0 and r.info["length_ratio"] > 2.0
    assert not r.success and "times A*'s" in r.reason and "over max_length_ratio 2.0" in r.reason
    lenient = DiffusionPlanner(model=str(releases / "v1"), samples=2, seed=0, max_length_ratio=None)
    r = lenient.plan(maps, [1.0, 1.0], [9.0, 5.0])
    assert r.success and r.reason == "ok, repaired: none of the 2 raw proposals was valid"
    built = lenient.repairer(maps)  # the room's repair tables are built once for all its routes
    again = lenient.plan(maps, [1.0, 1.0], [9.0, 5.0])
    assert lenient.repairer(maps) is built and np.array_equal(again.path, r.path)
    assert lenient.repairer(PlanningMaps(load_room("planning_map"))) is not built
    for bad in (0.5, float("nan"), "2"):
        with pytest.raises(ValueError, match="max_length_ratio must be null or a number >= 1"):
            DiffusionPlanner(model=str(releases / "v1"), max_length_ratio=bad)


@pytest.mark.parametrize("model", ["v1", "v3", "v4"])
def test_step_backends_give_the_same_samples(releases, model):
    # unguided: the hinge of guidance amplifies float32 roundings of untrained weights into other samples
    maps = PlanningMaps(load_room("planning_map"))
    runs = {backend: DiffusionPlanner(model=str(releases / model), samples=3, seed=2, guidance=Guidance(scale=0.0),
                                      backend=backend).propose(maps, [1.0, 1.0], [9.0, 5.0])[0]
            for backend in ("torch", "onnx", "openvino", "openvino_bf16")}
    for backend in ("onnx", "openvino"):  # metres; float32 kernels differ by roundings only
        np.testing.assert_allclose(runs[backend], runs["torch"], atol=1e-3)
    # bfloat16 keeps 8 mantissa bits: the samples stay close, and differ (where the CPU has bfloat16)
    np.testing.assert_allclose(runs["openvino_bf16"], runs["torch"], atol=0.15)
    with pytest.raises(ValueError, match="backend must be one of"):
        DiffusionPlanner(model=str(releases / model), backend="fused")


def test_the_onnx_runtime_backend_names_its_extra_when_it_is_missing(releases, monkeypatch):
    monkeypatch.setitem(sys.modules, "onnxruntime", None)  # as in an install without smelldiff[bench]
    maps = PlanningMaps(load_room("planning_map"))
    with pytest.raises(ImportError, match=r"pip install 'smelldiff\[bench\]'"):
        DiffusionPlanner(model=str(releases / "v1"), samples=1, backend="onnx").propose(maps, [1.0, 1.0], [9.0, 5.0])
    deployed = DiffusionPlanner(model=str(releases / "v1"), samples=1, backend="openvino")  # needs onnx only
    assert deployed.propose(maps, [1.0, 1.0], [9.0, 5.0])[0].shape[0] == 1


def test_openvino_rebinds_each_request(releases):
    # one backend, requests on two maps in turn: each equals a fresh planner's (no stale map is read)
    rooms = [PlanningMaps(load_room("planning_map")), PlanningMaps(procedural_room("cluttered", 3))]
    ends = [([1.0, 1.0], [9.0, 5.0]), ([1.5, 1.5], [8.0, 4.5])]
    shared = DiffusionPlanner(model=str(releases / "v4"), samples=2, seed=3, backend="openvino_bf16")
    for k in (0, 1, 0):
        fresh = DiffusionPlanner(model=str(releases / "v4"), samples=2, seed=3, backend="openvino_bf16")
        np.testing.assert_array_equal(shared.propose(rooms[k], *ends[k])[0], fresh.propose(rooms[k], *ends[k])[0])
    assert shared.stepper.precision in ("bf16", "f32")


def test_auto_backend_follows_the_cpu_and_the_plan_names_what_ran(releases):
    from smelldiff.diffusion.step_backends import has_bf16_units, resolve_backend

    units = has_bf16_units()
    assert resolve_backend("auto") == ("openvino_bf16" if units else "openvino")
    assert resolve_backend("onnx") == "onnx"
    auto = DiffusionPlanner(model=str(releases / "v4"), samples=2, seed=3, backend="auto")
    assert auto.backend_ran == ("openvino_bf16 (bf16)" if units else "openvino (f32)")
    bf16 = DiffusionPlanner(model=str(releases / "v4"), samples=2, seed=3, backend="openvino_bf16")
    assert bf16.backend_ran == ("openvino_bf16 (bf16)" if units else "openvino_bf16 (f32)")  # the fallback said
    maps = PlanningMaps(load_room("planning_map"))
    result = auto.plan(maps, [1.0, 1.0], [9.0, 5.0])
    assert result.info["backend"] == auto.backend_ran


def test_a_folder_in_the_working_directory_does_not_shadow_a_release(tmp_path, monkeypatch):
    from smelldiff.diffusion.release import RELEASES, checkpoint_dir

    monkeypatch.chdir(tmp_path)
    (tmp_path / "v3").mkdir()
    assert checkpoint_dir("v3") == RELEASES / "v3" and (checkpoint_dir("v3") / "metadata.json").exists()
    assert checkpoint_dir("./v3").resolve() == (tmp_path / "v3").resolve()


def test_eta_one_is_the_strided_ddpm_sampler(releases):
    from smelldiff.diffusion.sampling import ddim_coefficients, ddpm_coefficients

    maps = PlanningMaps(load_room("planning_map"))
    model = str(releases / "v4")
    full = DiffusionPlanner(model=model, samples=2, seed=1)
    same = DiffusionPlanner(model=model, samples=2, seed=1, ddim_steps=64, eta=1.0)
    np.testing.assert_array_equal(full.propose(maps, [1.0, 1.0], [9.0, 5.0])[0],
                                  same.propose(maps, [1.0, 1.0], [9.0, 5.0])[0])
    names = [DiffusionPlanner(model=model, ddim_steps=k, eta=e).sampler
             for k, e in ((None, 0.0), (16, 1.0), (8, 0.0), (8, 0.5))]
    assert names == ["DDPM-64", "DDPM-16", "DDIM-8", "DDIM-8 eta 0.5"]
    # a sampler the release cannot run is refused, naming the setting, not clamped or extrapolated
    with pytest.raises(ValueError, match="ddim_steps must be between 1 and the .* 64 diffusion steps, got 1000"):
        DiffusionPlanner(model=model, ddim_steps=1000)
    for eta in (5.0, -1.0):
        with pytest.raises(ValueError, match="eta must be in \\[0, 1\\]"):
            DiffusionPlanner(model=model, ddim_steps=16, eta=eta)
    schedule = DDPMSchedule()
    for t, t_prev in ((63, 59), (20, 16), (4, 0), (3, -1)):  # DDIM at eta 1 is DDPM's strided posterior
        np.testing.assert_allclose(ddim_coefficients(schedule, t, t_prev, eta=1.0),
                                   ddpm_coefficients(schedule, t, t_prev), rtol=1e-9, atol=1e-12)


def test_a_request_for_too_much_work_is_refused_by_name(releases):
    from smelldiff.diffusion.guidance import Guidance
    from smelldiff.planning.diffusion import MAX_EVALUATIONS

    recurrent = Guidance(scale=0.5, last_steps=32, recurrence=64)
    assert recurrent.evaluations(list(range(63, -1, -1)), 64) == 32 + 64 * 31 + 1
    with pytest.raises(ValueError, match=f"1000 proposals x 2017 network evaluations .* {MAX_EVALUATIONS}"):
        DiffusionPlanner(model=str(releases / "v1"), samples=1000, guidance=recurrent)
    planner = DiffusionPlanner(model=str(releases / "v1"), samples=2, guidance=recurrent)
    maps = PlanningMaps(load_room("planning_map"))
    with pytest.raises(ValueError, match="network evaluations"):
        planner.propose(maps, [1.0, 1.0], [9.0, 5.0], samples=500)
    assert DiffusionPlanner(model=str(releases / "v1"), samples=1000, ddim_steps=16).samples == 1000
