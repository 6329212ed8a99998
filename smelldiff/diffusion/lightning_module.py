"""Training the denoisers with Lightning: the paper's noise-prediction loss, endpoint inpainting of
x_t (as in diffuser; the inpainted waypoints are left out of the loss), AdamW with linear warm-up
and cosine decay, EMA weights updated after every optimizer step (used for validation, sampling
and release), and a periodic raw
sample validity rate on a fixed small validation batch. A non-finite loss stops training with a
clear error before any checkpoint of that state is written. The training noise of each batch is
drawn from a generator seeded by (seed, epoch, batch index), not from global state, so a run
resumed from any checkpoint continues exactly as the uninterrupted run would have.
"""

from __future__ import annotations

import copy
import math

import lightning as L
import numpy as np
import torch

from smelldiff.diffusion.models import MODELS
from smelldiff.diffusion.sampling import ddim_step, ddpm_step, inpaint, sample_loop
from smelldiff.diffusion.schedule import DDPMSchedule
from smelldiff.world.frame import from_normalised
from smelldiff.world.segments import path_segment_validity


class NonFiniteLossError(RuntimeError):
    """NaN or inf loss; the last good checkpoint is kept."""


class DiffusionPlannerModule(L.LightningModule):
    """Every setting comes from ``conf/model/<name>.yaml`` (architecture, network, optimisation)
    and ``conf/diffusion/*.yaml`` (the noise schedule, interpolated there); none has a default here."""

    def __init__(self, architecture: str, network: dict, n_steps: int, beta_start: float, beta_end: float,
                 lr: float, weight_decay: float, warmup_steps: int, ema_decay: float, inpaint_training: bool,
                 sample_every_n_epochs: int, val_sample_size: int, seed: int, map_size: tuple, map_inputs: tuple,
                 compile: bool):
        super().__init__()
        self.save_hyperparameters()
        if architecture not in MODELS:
            raise ValueError(f"architecture {architecture!r} is unknown; choose one of {sorted(MODELS)}")
        self.model = MODELS[architecture](**network)
        self.ema = copy.deepcopy(self.model).requires_grad_(False)
        if compile:  # in place: parameter names, state_dict and checkpoints are the eager module's
            self.model.compile()
        self.schedule = DDPMSchedule(n_steps, beta_start, beta_end)
        self.horizon = self.model.horizon
        self.sampling_steps: list[int] | None = None  # raw_validity's steps (None: all, ancestral DDPM)

    def forward(self, x, t, start, goal, maps):
        return self.model(x, t, start, goal, maps)

    def _loss(self, net, batch, generator=None):
        x0 = batch["x0"]
        b = x0.shape[0]
        t = torch.randint(0, self.schedule.n_steps, (b,), device=x0.device, generator=generator)
        noise = torch.randn(x0.shape, device=x0.device, generator=generator)
        x_t = self.schedule.q_sample(x0, t, noise)
        weight = torch.ones_like(x0)
        if self.hparams.inpaint_training:
            x_t = inpaint(x_t, batch["start"], batch["goal"])
            weight[:, 0] = weight[:, -1] = 0.0
        eps = net(x_t, t, batch["start"], batch["goal"], batch["maps"], batch.get("map_index"))
        return ((eps - noise) ** 2 * weight).sum() / weight.sum()

    def training_step(self, batch, batch_idx):
        key = np.random.SeedSequence([self.hparams.seed, self.current_epoch, batch_idx]).generate_state(1)[0]
        g = torch.Generator(device=batch["x0"].device).manual_seed(int(key))
        loss = self._loss(self.model, batch, g)
        if not torch.isfinite(loss):
            raise NonFiniteLossError(
                f"non-finite training loss ({loss.item()}) at epoch {self.current_epoch}, step {self.global_step}: "
                "training stopped; the last checkpoint written before this step is the last good one")
        self.log("train/loss", loss, prog_bar=True, on_step=True, on_epoch=True, batch_size=batch["x0"].shape[0],
                 sync_dist=True)
        return loss

    def optimizer_step(self, *args, **kwargs):
        super().optimizer_step(*args, **kwargs)
        decay = self.hparams.ema_decay
        with torch.no_grad():
            for e, p in zip(self.ema.parameters(), self.model.parameters(), strict=True):
                e.mul_(decay).add_(p.detach(), alpha=1 - decay)
            for e, p in zip(self.ema.buffers(), self.model.buffers(), strict=True):
                e.copy_(p)

    def validation_step(self, batch, batch_idx):
        g = torch.Generator(device=batch["x0"].device).manual_seed(1000 + batch_idx)  # fixed noise: comparable
        loss = self._loss(self.ema, batch, g)
        self.log("val/loss", loss, prog_bar=True, on_epoch=True, batch_size=batch["x0"].shape[0], sync_dist=True)

    def on_validation_epoch_end(self):
        every = self.hparams.sample_every_n_epochs
        dm = getattr(self.trainer, "datamodule", None)
        if every <= 0 or dm is None or self.trainer.sanity_checking or (self.current_epoch + 1) % every:
            return
        self.log("val/raw_segment_validity", self.raw_validity(dm), prog_bar=True)

    @torch.no_grad()
    def raw_validity(self, dm) -> float:
        """Fraction of valid segments (continuous checker, inflated map) of unguided EMA samples (all
        steps, ancestral; or deterministic DDIM on ``sampling_steps`` where a subclass sets them) on
        ``val_sample_size`` validation requests spread evenly over the validation set (so over its
        layouts), sampled on the module's device and checked on the CPU at the data set's resolution."""
        n = min(self.hparams.val_sample_size, len(dm.val_set))
        picks = np.linspace(0, len(dm.val_set) - 1, n).round().astype(int)
        batch = dm.val_set.collate([dm.val_set[int(i)] for i in picks])
        maps = batch["maps"][batch["map_index"]].to(self.device)
        g = torch.Generator(device=self.device).manual_seed(self.hparams.seed)
        step_fn = ddpm_step if self.sampling_steps is None else ddim_step
        x = sample_loop(self.ema, self.schedule, batch["start"].to(self.device), batch["goal"].to(self.device), maps,
                        self.horizon, g, self.sampling_steps, step_fn).cpu().numpy()
        slot = {int(k): i for i, k in enumerate(dm.arrays["layout_index"])}
        resolution = float(dm.manifest["config"]["resolution"])
        valid = []
        for layout, path in zip(batch["layout"].tolist(), x, strict=True):
            inflated = dm.arrays["inflated"][slot[int(layout)]]
            valid.append(path_segment_validity(inflated, resolution, from_normalised(path, dm.extent)))
        return float(np.mean(valid))

    def configure_optimizers(self):
        opt = torch.optim.AdamW(self.model.parameters(), lr=self.hparams.lr, weight_decay=self.hparams.weight_decay)
        total = max(1, int(self.trainer.estimated_stepping_batches))
        warm = min(self.hparams.warmup_steps, total // 2)

        def factor(step):
            if step < warm:
                return (step + 1) / max(1, warm)
            return 0.5 * (1 + math.cos(math.pi * min(1.0, (step - warm) / max(1, total - warm))))

        return {"optimizer": opt, "lr_scheduler": {"scheduler": torch.optim.lr_scheduler.LambdaLR(opt, factor),
                                                   "interval": "step"}}
