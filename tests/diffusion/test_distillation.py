"""Few-step students: the distillation target against the sampler's own DDIM step, and a student
trained through train.py that the planner samples on its own steps."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import torch

from smelldiff.diffusion.distillation import DistillationModule, one_step_eps, student_grid
from smelldiff.diffusion.models import V4
from smelldiff.diffusion.release import CheckpointError, load_release, save_release
from smelldiff.diffusion.sampling import ddim_step, inpaint

ROOT = Path(__file__).resolve().parents[2]
NETWORK = {"horizon": 16, "in_channels": 4, "features": 8, "dilations": [1, 2], "channels": 16, "time_dim": 16,
           "emb_dim": 16, "n_blocks": 2, "kernel": 5}
MAP_SIZE = [12, 20]


def tiny_teacher(folder: Path) -> Path:
    torch.manual_seed(3)
    meta = {"diffusion_steps": 64, "beta_start": 1e-4, "beta_end": 0.02, "map_size": MAP_SIZE,
            "map_inputs": ["concentration", "auxiliary", "occupancy", "clearance"]}
    return save_release(folder, V4(**NETWORK), "v4", NETWORK, meta)


def student_of(teacher: Path, teacher_steps=8, student_steps=2) -> DistillationModule:
    return DistillationModule(
        teacher=str(teacher), teacher_steps=teacher_steps, student_steps=student_steps, architecture="v4",
        network=NETWORK, n_steps=64, beta_start=1e-4, beta_end=0.02, lr=1e-4, weight_decay=0.0, warmup_steps=1,
        ema_decay=0.999, inpaint_training=True, sample_every_n_epochs=0, val_sample_size=4, seed=0,
        map_size=MAP_SIZE, map_inputs=["concentration", "auxiliary", "occupancy", "clearance"], compile=False)


def test_the_student_grid_takes_every_kth_teacher_step():
    teacher, student = student_grid(64, 16, 4)
    assert teacher == [63, 59, 55, 50, 46, 42, 38, 34, 29, 25, 21, 17, 13, 8, 4, 0]
    assert student == [63, 46, 29, 13]
    for bad in ((16, 3), (4, 8), (128, 4)):
        with pytest.raises(ValueError, match="student_steps"):
            student_grid(64, *bad)


def test_the_target_is_the_teachers_k_ddim_steps_and_one_student_step_reaches_it(tmp_path):
    module = student_of(tiny_teacher(tmp_path / "teacher"))
    g = torch.Generator().manual_seed(0)
    b = 6
    batch = {"x0": torch.rand((b, 16, 2), generator=g) * 2 - 1, "start": torch.rand((b, 2), generator=g) * 2 - 1,
             "goal": torch.rand((b, 2), generator=g) * 2 - 1, "maps": torch.rand((2, 4, *MAP_SIZE), generator=g),
             "map_index": torch.tensor([0, 0, 0, 1, 1, 1])}
    teacher_grid = module.teacher_grid + [-1]
    for position, t in enumerate(module.student_steps):
        t_next = (module.student_steps + [-1])[position + 1]
        x_t = inpaint(module.schedule.q_sample(batch["x0"], torch.full((b,), t), torch.randn((b, 16, 2), generator=g)),
                      batch["start"], batch["goal"])
        target = module._teacher_target(x_t, torch.full((b,), position), batch)
        # the sampler's own DDIM steps, one step index for the batch, give the same x
        cond = module.teacher.condition(batch["start"], batch["goal"], batch["maps"], map_index=batch["map_index"])
        x = x_t
        for j in range(4):
            s, s_prev = teacher_grid[position * 4 + j], teacher_grid[position * 4 + j + 1]
            eps = module.teacher.denoise(x, torch.full((b,), s), cond)
            x = inpaint(ddim_step(module.schedule, x, eps, s, s_prev)[0], batch["start"], batch["goal"])
        torch.testing.assert_close(target, x, rtol=1e-5, atol=1e-5)
        a = module.schedule.alphas_cumprod[t].float()
        a_next = module.schedule.alphas_cumprod[t_next].float() if t_next >= 0 else torch.tensor(1.0)
        one = ddim_step(module.schedule, x_t, one_step_eps(x_t, target, a, a_next), t, t_next, clip=False)[0]
        torch.testing.assert_close(one, target, rtol=1e-4, atol=1e-4)
    loss = module._loss(module.model, batch, torch.Generator().manual_seed(1))
    assert torch.isfinite(loss) and loss > 0


def test_a_checkpoint_holds_the_student_not_the_teacher(tmp_path):
    teacher = tiny_teacher(tmp_path / "teacher")
    module = student_of(teacher)
    state = module.state_dict()
    assert state and not any(k.startswith("teacher.") for k in state)
    with torch.no_grad():
        for p in module.model.parameters():
            p.add_(0.5)
    fresh = student_of(teacher)
    fresh.load_state_dict(module.state_dict())
    for a, b in zip(fresh.model.parameters(), module.model.parameters(), strict=True):
        assert torch.equal(a, b)
    net, _ = load_release(teacher)
    for a, b in zip(fresh.teacher.parameters(), net.parameters(), strict=True):
        assert torch.equal(a, b)  # the teacher is the release, untouched by training or loading


def test_the_planner_samples_a_student_on_its_own_steps_and_refuses_others(tmp_path):
    from smelldiff.planning.diffusion import DiffusionPlanner
    from smelldiff.world import PlanningMaps, load_room

    module = student_of(tiny_teacher(tmp_path / "teacher"), teacher_steps=16, student_steps=4)
    meta = {"diffusion_steps": 64, "beta_start": 1e-4, "beta_end": 0.02, "map_size": MAP_SIZE,
            "map_inputs": list(module.hparams.map_inputs), **module.release_metadata()}
    release = save_release(tmp_path / "student", module.ema, "v4", NETWORK, meta)
    planner = DiffusionPlanner(model=str(release), samples=2, backend="torch")
    assert planner.sampler == "DDIM-4 (distilled)" and planner._steps() == [63, 46, 29, 13]
    maps = PlanningMaps(load_room("planning_map"))
    result = planner.plan(maps, np.array([1.0, 1.0]), np.array([8.5, 4.5]))
    assert result.info["sampler"] == "DDIM-4 (distilled)" and len(result.path) >= 2
    calls = []
    counting = planner.stepper.denoise
    planner.stepper.denoise = lambda *a: calls.append(int(a[1][0])) or counting(*a)
    planner.propose(maps, np.array([1.0, 1.0]), np.array([8.5, 4.5]), samples=1)
    assert calls == [63, 46, 29, 13]  # four network evaluations, at the student's steps
    with pytest.raises(ValueError, match="distilled for its 4 steps"):
        DiffusionPlanner(model=str(release), samples=2, ddim_steps=8)
    meta = json.loads((release / "metadata.json").read_text())
    for bad in ([13, 29], [63, 63], [64], [], "63"):
        (release / "metadata.json").write_text(json.dumps(meta | {"sampling_steps": bad}))
        with pytest.raises(CheckpointError, match="sampling_steps"):
            load_release(release)


@pytest.mark.slow
def test_a_student_trained_by_train_py_is_planned_on_its_own_steps(tmp_path):
    from smelldiff.planning.diffusion import DiffusionPlanner

    release = tmp_path / "student"
    proc = subprocess.run(
        [sys.executable, "train.py", "experiment=v4_c128_student4", "data=procedural_tiny",
         f"data.out_dir={tmp_path / 'data'}", f"hydra.run.dir={tmp_path / 'run'}", "trainer.enable_progress_bar=false",
         "loader.batch_size=16", "trainer.max_epochs=1", "trainer.limit_train_batches=2",
         "trainer.limit_val_batches=1",
         "trainer.val_check_interval=1.0", "model.sample_every_n_epochs=0", f"release_dir={release}"],
        cwd=ROOT, capture_output=True, text=True, timeout=600)
    assert proc.returncode == 0, proc.stderr[-3000:]
    meta = json.loads((release / "metadata.json").read_text())
    assert meta["sampling_steps"] == [63, 46, 29, 13] and meta["distilled_from"]["teacher"] == "v4_c128"
    assert meta["training_steps"] == 2
    assert DiffusionPlanner(model=str(release), samples=2, backend="torch").sampler == "DDIM-4 (distilled)"
