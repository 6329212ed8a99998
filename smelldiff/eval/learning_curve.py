"""``learning_curve``: held-out raw validity and validation loss against training steps, from the
checkpoints of one training run (``python eval.py suite=learning_curve suite.run_dir=outputs/train/v4``).

Every saved step checkpoint's EMA denoiser draws one unguided proposal for each of ``requests``
held-out requests (the validation layouts of ``procedural_paper``, never seen in training), all
requests in one batch with one seed; the raw segment-valid rate and valid-route count go into the
table beside the run's logged validation loss, with the straight line's validity on the same
requests as the baseline. The figure shows both curves.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch

from smelldiff.data.generate import DatasetSpec
from smelldiff.diffusion.datamodule import ProceduralDataModule
from smelldiff.diffusion.inputs import PAPER_INPUTS, map_tensor
from smelldiff.diffusion.release import load_training_checkpoint
from smelldiff.diffusion.sampling import sample_loop
from smelldiff.diffusion.schedule import DDPMSchedule
from smelldiff.eval.diffusion_heldout import held_out_requests
from smelldiff.eval.tables import write_csv, write_table
from smelldiff.training import logged_metrics
from smelldiff.training_curves import loss_panel
from smelldiff.world.frame import from_normalised, to_normalised
from smelldiff.world.segments import path_segment_validity

STEP = re.compile(r"step=(\d+)\.ckpt$")


def batched_validity(model, hp: dict, requests, seed: int) -> np.ndarray:
    """Segment-valid fraction of one unguided proposal per request (R,), all requests in one batch."""
    inputs = tuple(hp.get("map_inputs") or PAPER_INPUTS)
    maps = torch.stack([map_tensor(q.concentration, np.zeros_like(q.concentration), q.maps.occupancy,
                                   tuple(hp["map_size"]), inputs, q.maps.grid.resolution) for q in requests])
    extent = requests[0].maps.grid.extent
    start = torch.tensor(np.stack([to_normalised(q.start, extent) for q in requests]), dtype=torch.float32)
    goal = torch.tensor(np.stack([to_normalised(q.goal, extent) for q in requests]), dtype=torch.float32)
    schedule = DDPMSchedule(hp["n_steps"], hp["beta_start"], hp["beta_end"])
    x = sample_loop(model, schedule, start, goal, maps, model.horizon, torch.Generator().manual_seed(seed))
    paths = from_normalised(x.numpy(), extent)
    return np.array([path_segment_validity(q.maps.inflated, q.maps.grid.resolution, p).mean()
                     for q, p in zip(requests, paths, strict=True)])


@dataclass
class LearningCurveSuite:
    data: DatasetSpec  # the held-out requests come from its validation layouts
    run_dir: str
    requests: int
    every: int
    seed: int

    def run(self, out_dir):
        out_dir, run_dir = Path(out_dir), Path(self.run_dir)
        ckpts = sorted((int(STEP.search(p.name).group(1)), p) for p in run_dir.rglob("*.ckpt")
                        if STEP.search(p.name))[:: self.every]
        if not ckpts:
            raise FileNotFoundError(f"{run_dir}: no step checkpoints (epoch=*-step=*.ckpt) found")
        requests = held_out_requests(ProceduralDataModule(self.data, map_size=(60, 100), augment=False),
                                     self.requests, self.seed)
        line = np.mean([path_segment_validity(q.maps.inflated, q.maps.grid.resolution,
                                              np.linspace(q.start, q.goal, 32)).mean() for q in requests])
        metrics = logged_metrics(run_dir)
        val_loss = dict(metrics.get("val/loss", []))
        rows = []
        for step, path in ckpts:
            model, hp, _ = load_training_checkpoint(path)
            valid = batched_validity(model, hp, requests, self.seed)
            loss_steps = [s for s in val_loss if s <= step]
            rows.append({"step": step, "architecture": hp["architecture"],
                         "val loss (last logged)": val_loss[max(loss_steps)] if loss_steps else None,
                         "held-out raw segment-valid rate": float(valid.mean()),
                         "held-out raw valid routes": f"{int((valid == 1.0).sum())}/{len(valid)}",
                         "straight line": float(line)})
        write_table(out_dir, rows, list(rows[0]), f"Learning curve of {run_dir}: unguided raw validity on "
                    f"{len(requests)} held-out requests (one proposal each, seed {self.seed}) and the logged "
                    "validation loss, per saved step.", "tab:learning")
        write_csv(out_dir / "per_case.csv", rows)
        self.plot(rows, metrics, out_dir / "learning_curve.png", float(line))
        return {"rows": rows}

    @staticmethod
    def plot(rows: list[dict], metrics: dict, out: Path, line: float) -> Path:
        import matplotlib.pyplot as plt

        fig, (ax, bx) = plt.subplots(1, 2, figsize=(10, 3.6), constrained_layout=True)
        loss_panel(ax, metrics)
        bx.plot([r["step"] for r in rows], [r["held-out raw segment-valid rate"] for r in rows], marker="o",
                color="tab:green", label="model, unguided")
        bx.axhline(line, color="grey", ls="--", label="straight line")
        bx.set_xlabel("training step")
        bx.set_ylabel("held-out raw segment validity")
        bx.legend()
        fig.savefig(out, dpi=100)
        plt.close(fig)
        return out
