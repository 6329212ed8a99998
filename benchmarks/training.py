"""Training throughput of the deployed denoiser's recipe (``experiment=v4_c128``) on this CPU:
training steps per second for one thread (the releases' setting), both cores, ``torch.compile`` of
the training network, and bfloat16 autocast (``trainer.precision=bf16-mixed``) where the CPU has
bfloat16 units, each the same run of the first ``STEPS`` steps (same data, seed, batches and
noise; no validation, checkpoint or release), one after the other. Each run's per-step wall time
and loss are recorded by :class:`StepTimer`; steps per second are taken after the first
``WARM`` steps (compilation happens there), and each loss curve is compared with the one-thread
run's in windows of ``WINDOW`` steps against the window mean's standard error."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import lightning as L
import numpy as np

from benchmarks.common import OUT, write
from smelldiff.eval.tables import markdown_table

STEPS, WARM, WINDOW = 1000, 50, 100


class StepTimer(L.Callback):
    """Writes every training step's end time (s, perf_counter) and loss to ``path`` (JSON)."""

    def __init__(self, path: str):
        self.path, self.times, self.losses = Path(path), [], []

    def on_train_start(self, trainer, pl_module):
        self.times.append(time.perf_counter())

    def on_train_batch_end(self, trainer, pl_module, outputs, batch, batch_idx):
        self.times.append(time.perf_counter())
        self.losses.append(float(outputs["loss"]))

    def on_train_end(self, trainer, pl_module):
        self.path.write_text(json.dumps({"times": self.times, "losses": self.losses}))


def run(name: str, overrides: list[str], folder: Path) -> dict:
    """One training run of :data:`STEPS` steps in a fresh process; its step times and losses."""
    path = folder / f"{re.sub('[^a-z0-9]+', '_', name.lower()).strip('_')}.json"
    cmd = [sys.executable, "train.py", "experiment=v4_c128", f"hydra.run.dir={folder / 'runs' / path.stem}",
           "release_dir=null", "trainer.enable_progress_bar=false", f"+trainer.max_steps={STEPS}",
           "trainer.limit_val_batches=0", "model.sample_every_n_epochs=0", "~callbacks.checkpoint", "~logger",
           f"+callbacks.step_timer._target_={__name__}.StepTimer", f"+callbacks.step_timer.path={path}", *overrides]
    proc = subprocess.run(cmd, capture_output=True, text=True, env=os.environ | {"PYTHONPATH": os.getcwd()})
    if proc.returncode != 0:
        raise RuntimeError(f"training run {name!r} failed:\n{proc.stderr[-3000:]}")
    return json.loads(path.read_text())


def windows(losses: list[float]) -> tuple[np.ndarray, np.ndarray]:
    """Mean and standard error of the loss in consecutive windows of :data:`WINDOW` steps."""
    x = np.asarray(losses[: len(losses) // WINDOW * WINDOW]).reshape(-1, WINDOW)
    return x.mean(axis=1), x.std(axis=1, ddof=1) / np.sqrt(WINDOW)


def main() -> None:
    from smelldiff.diffusion.step_backends import has_bf16_units

    settings = {"1 thread (the releases')": ["threads=1"], "2 threads": ["threads=2"],
                "torch.compile, 1 thread": ["threads=1", "model.compile=true"]}
    skipped = {}
    if has_bf16_units():
        settings["bf16 autocast, 1 thread"] = ["threads=1", "trainer.precision=bf16-mixed"]
    else:
        skipped["bf16 autocast"] = "not measured: this CPU has no bfloat16 units (AMX / AVX-512 BF16)"
    results = {}
    with tempfile.TemporaryDirectory() as tmp:
        for name, overrides in settings.items():
            results[name] = run(name, overrides, Path(tmp))
            print(name, f"{np.diff(results[name]['times'])[WARM:].mean():.3f} s a step", flush=True)
    base = next(iter(results))
    base_mean, base_se = windows(results[base]["losses"])
    base_step = float(np.diff(results[base]["times"])[WARM:].mean())
    rows = []
    for name, r in results.items():
        steps = np.diff(r["times"])
        mean, se = windows(r["losses"])
        shift = np.abs(mean - base_mean) / np.hypot(se, base_se)
        largest = float(np.abs(np.subtract(r["losses"], results[base]["losses"])).max())
        rows.append({"setting": name, "steps / s": round(1.0 / float(steps[WARM:].mean()), 3),
                     "s a step": round(float(steps[WARM:].mean()), 3),
                     "first step (s)": round(float(steps[0]), 1),
                     "speed-up": round(base_step / float(steps[WARM:].mean()), 2),
                     f"loss, steps {STEPS - WINDOW}-{STEPS}": round(float(mean[-1]), 5),
                     "largest window shift / s.e.": round(float(shift.max()), 2),
                     "largest step loss difference": f"{largest:.2e}"})
        print(rows[-1], flush=True)
    rows += [{"setting": k, "steps / s": v} for k, v in skipped.items()]
    _plot(results)
    text = (f"# Training throughput: experiment=v4_c128, its first {STEPS} steps\n\n"
            f"Each setting trains the same {STEPS} steps (same batches and noise, no validation or checkpoints) in "
            f"its own process, one after the other. Steps per second after the first {WARM} (compilation happens "
            f"there); the loss curves in windows of {WINDOW} steps against the 1-thread run's, the shift in units of "
            f"the two window means' standard error (within about 2: unchanged within noise). Figure: "
            f"training_loss.png.\n\n" + markdown_table(rows, list(rows[0])))
    write("training", rows, text, threads="1 or 2")


def _plot(results: dict) -> None:
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 3.5))
    for name, r in results.items():
        mean, _ = windows(r["losses"])
        ax.plot((np.arange(len(mean)) + 0.5) * WINDOW, mean, marker="o", label=name)
    ax.set(xlabel="training step", ylabel=f"loss (mean of {WINDOW} steps)", yscale="log",
           title="v4_c128 recipe: the first steps by setting")
    ax.legend()
    fig.tight_layout()
    OUT.mkdir(parents=True, exist_ok=True)
    fig.savefig(OUT / "training_loss.png", dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    main()
