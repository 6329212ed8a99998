"""Few-step students of a released denoiser: multi-step time distillation.

The teacher is a release run as deterministic DDIM (eta 0, x0 clipped, endpoints inpainted after
every step: the deployed sampler's conventions) on ``teacher_steps`` evenly spaced steps. The
student, initialised with the teacher's weights, learns to do ``teacher_steps / student_steps`` of
those steps in one: progressive distillation (Salimans and Ho 2022) halves the step count per
round with two teacher steps per student step; with k > 2 teacher steps per student step in one
round it is TRACT's transitive closure (Berthelot et al. 2023), which we use to go from 16 steps
to 4 in one training run.

Target (Salimans and Ho 2022, Algorithm 2): x_t is drawn from q(x_t | x_0) at a student step t,
the teacher's k DDIM steps take it to x_t'' at the next student step t'' (x_0 itself after the
last one), and the student is asked for the x0 estimate whose one DDIM step t -> t'' lands on
x_t'': x0~ = (x_t'' - r x_t) / (sqrt(a'') - r sqrt(a)), r = sqrt(1 - a'') / sqrt(1 - a), with a and
a'' the schedule's alpha_bar at t and t'' (a'' = 1 past the last step). The student keeps the
teacher's noise parametrisation: its loss is the squared error of eps against the noise that
x0~ implies, eps~ = (x_t - sqrt(a) x0~) / sqrt(1 - a), which is Salimans and Ho's x0 loss with
the SNR weight a / (1 - a) (at least 1.08 on the 64-step schedule, so their truncation
max(SNR, 1) does not bind). Endpoints are inpainted and left out of the loss, as in training.
"""

from __future__ import annotations

import torch

from smelldiff.diffusion.lightning_module import DiffusionPlannerModule
from smelldiff.diffusion.release import checkpoint_dir, load_release
from smelldiff.diffusion.sampling import inpaint, timesteps


def student_grid(n_steps: int, teacher_steps: int, student_steps: int) -> tuple[list[int], list[int]]:
    """(teacher's descending steps, student's descending steps): the teacher's ``teacher_steps``
    evenly spaced steps of :func:`~smelldiff.diffusion.sampling.timesteps`, and every k-th of
    them, k = teacher_steps / student_steps, starting at the first (the student's last step
    jumps from its t straight to x0)."""
    if not 1 <= student_steps < teacher_steps <= n_steps or teacher_steps % student_steps:
        raise ValueError(f"student_steps ({student_steps}) must divide teacher_steps ({teacher_steps}), be smaller, "
                         f"and teacher_steps must be at most the schedule's {n_steps} steps")
    teacher = timesteps(n_steps, teacher_steps)
    if len(teacher) != teacher_steps:
        raise ValueError(f"{teacher_steps} evenly spaced steps of {n_steps} are not distinct")
    return teacher, teacher[:: teacher_steps // student_steps]


def one_step_eps(x_t: torch.Tensor, x_next: torch.Tensor, a: torch.Tensor, a_next: torch.Tensor) -> torch.Tensor:
    """The noise estimate whose deterministic DDIM step (x0 unclipped) takes ``x_t`` to ``x_next``:
    x0~ = (x_next - r x_t) / (sqrt(a_next) - r sqrt(a)), r = sqrt(1 - a_next) / sqrt(1 - a), and
    eps~ = (x_t - sqrt(a) x0~) / sqrt(1 - a). ``a`` and ``a_next`` are alpha_bar at the two steps
    (a_next = 1 when x_next is x0), broadcastable against x (B, H, 2)."""
    r = (1 - a_next).sqrt() / (1 - a).sqrt()
    x0 = (x_next - r * x_t) / (a_next.sqrt() - r * a.sqrt())
    return (x_t - a.sqrt() * x0) / (1 - a).sqrt()


class DistillationModule(DiffusionPlannerModule):
    """A student of the release ``teacher`` (name under checkpoints/ or a folder). The network
    settings must be the teacher's (the student starts as its copy); the other settings are the
    training module's. ``raw_validity`` samples with the student's own steps, as the planner will."""

    def __init__(self, teacher: str, teacher_steps: int, student_steps: int, **settings):
        super().__init__(**settings)
        net, meta = load_release(checkpoint_dir(teacher))
        for key, ours, theirs in (("architecture", settings["architecture"], meta["architecture"]),
                                  ("network", dict(settings["network"]), meta["network"]),
                                  ("n_steps", settings["n_steps"], meta["diffusion_steps"]),
                                  ("beta_start", settings["beta_start"], meta["beta_start"]),
                                  ("beta_end", settings["beta_end"], meta["beta_end"]),
                                  ("map_size", list(settings["map_size"]), meta["map_size"]),
                                  ("map_inputs", list(settings["map_inputs"]), meta["map_inputs"])):
            if ours != theirs:
                raise ValueError(f"model.{key} {ours!r} differs from the teacher {teacher!r}'s {theirs!r}: a student "
                                 "is the teacher's network, started from its weights")
        if not settings["inpaint_training"]:
            raise ValueError("model.inpaint_training must be true for a student: the teacher's sampler inpaints")
        self.teacher = net.requires_grad_(False).eval()
        self.model.load_state_dict(net.state_dict())
        self.ema.load_state_dict(net.state_dict())
        self.teacher_grid, self.student_steps = student_grid(self.schedule.n_steps, teacher_steps, student_steps)
        self.sampling_steps = self.student_steps
        self.teacher_name = teacher

    def state_dict(self, *args, **kwargs):
        """Without the frozen teacher (it is the release, loaded again on resume)."""
        return {k: v for k, v in super().state_dict(*args, **kwargs).items() if not k.startswith("teacher.")}

    def load_state_dict(self, state_dict, strict: bool = True, **kwargs):
        teacher = {f"teacher.{k}": v for k, v in self.teacher.state_dict().items()}
        return super().load_state_dict({**state_dict, **teacher}, strict=strict, **kwargs)

    def train(self, mode: bool = True):
        super().train(mode)
        self.teacher.eval()
        return self

    def release_metadata(self) -> dict:
        """What the planner needs to sample the student as it was trained: its steps, DDIM, eta 0."""
        return {"sampling_steps": list(self.student_steps), "sampling_eta": 0.0,
                "distilled_from": {"teacher": self.teacher_name, "teacher_steps": list(self.teacher_grid),
                                   "method": "multi-step time distillation (Salimans and Ho 2022; "
                                             "Berthelot et al. 2023)"}}

    def _alpha(self, steps: torch.Tensor) -> torch.Tensor:
        """alpha_bar at step indices (B,), 1 where the index is -1 (past the last step)."""
        a = self.schedule.alphas_cumprod.to(steps.device)
        return torch.where(steps >= 0, a[steps.clamp(min=0)], torch.ones((), dtype=a.dtype, device=a.device))

    @torch.no_grad()
    def _teacher_target(self, x_t: torch.Tensor, position: torch.Tensor, batch: dict) -> torch.Tensor:
        """The teacher's k DDIM steps from each row's student step (``position``, index into the
        student's steps) to the next; returns x at the next student step (B, H, 2)."""
        k = len(self.teacher_grid) // len(self.student_steps)
        grid = torch.tensor(self.teacher_grid + [-1], device=x_t.device)
        cond = self.teacher.condition(batch["start"], batch["goal"], batch["maps"], map_index=batch.get("map_index"))
        x = x_t
        for j in range(k):
            t, t_prev = grid[position * k + j], grid[position * k + j + 1]
            a, a_prev = (self._alpha(s).to(x.dtype)[:, None, None] for s in (t, t_prev))
            eps = self.teacher.denoise(x, t, cond)
            x0 = ((x - (1 - a).sqrt() * eps) / a.sqrt()).clamp(-1.0, 1.0)
            x = inpaint(a_prev.sqrt() * x0 + (1 - a_prev).sqrt() * (x - a.sqrt() * x0) / (1 - a).sqrt(),
                        batch["start"], batch["goal"])
        return x

    def _loss(self, net, batch, generator=None):
        x0 = batch["x0"]
        b = x0.shape[0]
        position = torch.randint(0, len(self.student_steps), (b,), device=x0.device, generator=generator)
        steps = torch.tensor(self.student_steps + [-1], device=x0.device)
        t, t_next = steps[position], steps[position + 1]
        noise = torch.randn(x0.shape, device=x0.device, generator=generator)
        x_t = inpaint(self.schedule.q_sample(x0, t, noise), batch["start"], batch["goal"])
        target = self._teacher_target(x_t, position, batch)
        a, a_next = (self._alpha(s).to(x0.dtype)[:, None, None] for s in (t, t_next))
        eps_target = one_step_eps(x_t, target, a, a_next)
        weight = torch.ones_like(x0)
        weight[:, 0] = weight[:, -1] = 0.0
        eps = net(x_t, t, batch["start"], batch["goal"], batch["maps"], batch.get("map_index"))
        return ((eps - eps_target) ** 2 * weight).sum() / weight.sum()
