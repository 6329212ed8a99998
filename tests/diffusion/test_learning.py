"""The model learns: a short training run of a small v4 on the tiny data set, then its raw unguided
samples on the training layouts must be more valid than the straight line between the same
endpoints. This fails when the model ignores its inputs (the straight line is what a denoiser that
only interpolates the inpainted endpoints draws)."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from smelldiff.diffusion.datamodule import ProceduralDataModule
from smelldiff.diffusion.release import load_release
from smelldiff.eval.diffusion_heldout import held_out_requests
from smelldiff.eval.learning_curve import batched_validity
from smelldiff.world import path_segment_validity

ROOT = Path(__file__).resolve().parents[2]


@pytest.mark.slow  # 90 s of training: make test-all
def test_short_training_beats_the_straight_line_on_training_layouts(tmp_path):
    release = tmp_path / "release"
    proc = subprocess.run(
        [sys.executable, "train.py", "model=v4", "data=procedural_tiny", f"data.out_dir={tmp_path / 'data'}",
         f"hydra.run.dir={tmp_path / 'run'}", "trainer.enable_progress_bar=false", "trainer.max_epochs=200",
         "model.sample_every_n_epochs=0", "model.warmup_steps=50", "model.ema_decay=0.98", "model.lr=3e-3",
         "+loader.group_size=8", "+loader.augment=false", "+loader.batch_size=16", "model.network.channels=32",
         "model.network.features=16", "model.network.dilations=[1,2,4]", f"release_dir={release}", "threads=1"],
        cwd=ROOT, capture_output=True, text=True, timeout=900)
    assert proc.returncode == 0, proc.stderr[-3000:]
    net, meta = load_release(release)
    assert meta["training_steps"] == 1000
    dm = ProceduralDataModule(str(tmp_path / "data"), map_size=(60, 100), val_fraction=0.34, augment=False)
    requests = held_out_requests(dm, 40, 0, split="train")
    hp = {"map_inputs": meta["map_inputs"], "map_size": meta["map_size"], "n_steps": meta["diffusion_steps"],
          "beta_start": meta["beta_start"], "beta_end": meta["beta_end"]}
    model = batched_validity(net, hp, requests, 0).mean()
    line = np.mean([path_segment_validity(q.maps.inflated, 0.1, np.linspace(q.start, q.goal, 32)).mean()
                    for q in requests])
    assert model > line + 0.02, (model, line)
