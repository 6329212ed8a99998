"""Training through train.py on the tiny data set: fast_dev_run, resume, NaN handling, composition."""

import csv
import json
import subprocess
import sys
from pathlib import Path

import hydra
import pytest
import torch
from hydra import compose, initialize_config_dir

from smelldiff.diffusion.lightning_module import NonFiniteLossError

ROOT = Path(__file__).resolve().parents[2]
CONF = ROOT / "conf"


def train(tmp, *overrides, timeout=600):
    proc = subprocess.run([sys.executable, "train.py", "data=procedural_tiny", f"data.out_dir={tmp / 'data'}",
                           f"hydra.run.dir={tmp / 'run'}", "trainer.enable_progress_bar=false", "+loader.batch_size=16",
                           *overrides],
                          cwd=ROOT, capture_output=True, text=True, timeout=timeout)
    assert proc.returncode == 0, proc.stderr[-3000:]
    return proc


@pytest.mark.parametrize("model", ["v1", "v3"])
def test_fast_dev_run(tmp_path, model):
    train(tmp_path, f"model={model}", "+trainer.fast_dev_run=true")


def epochs_logged(run: Path) -> list[tuple[int, float]]:
    rows = list(csv.DictReader((run / "csv" / "version_0" / "metrics.csv").open()))
    return [(int(r["epoch"]), float(r["val/loss"])) for r in rows if r.get("val/loss")]


def test_resume_continues_the_run(tmp_path):
    train(tmp_path, "model=v3", "trainer.max_epochs=2", "model.sample_every_n_epochs=0")
    ckpt = tmp_path / "run" / "checkpoints" / "last.ckpt"
    assert ckpt.exists()
    first = epochs_logged(tmp_path / "run")
    resumed = tmp_path / "resumed"
    train(resumed, "model=v3", "trainer.max_epochs=4", f"ckpt_path={ckpt}", "model.sample_every_n_epochs=0",
          f"data.out_dir={tmp_path / 'data'}", "release_dir=" + str(resumed / "release"))
    second = epochs_logged(resumed / "run")
    assert [e for e, _ in first] == [0, 1] and [e for e, _ in second] == [2, 3]  # the loop state continues
    state = torch.load(resumed / "run" / "checkpoints" / "last.ckpt", map_location="cpu", weights_only=False)
    assert state["epoch"] == 3 and (resumed / "release" / "weights.safetensors").exists()


def test_resume_from_mid_epoch_checkpoint_matches_the_uninterrupted_run(tmp_path):
    """5 batches an epoch; resumed from the step-2 checkpoint, the run trains on the epoch's last
    three batches with the same noise, so its final weights equal the uninterrupted run's bit for bit."""
    step_ckpts = ["callbacks.checkpoint.every_n_epochs=null", "+callbacks.checkpoint.every_n_train_steps=2",
                  "callbacks.checkpoint.save_top_k=-1", "callbacks.checkpoint.monitor=null"]
    common = ["model=v3", "trainer.max_epochs=2", "model.sample_every_n_epochs=0", f"data.out_dir={tmp_path / 'data'}"]
    train(tmp_path / "a", *common, *step_ckpts)
    mid = tmp_path / "a" / "run" / "checkpoints" / "epoch=0-step=2.ckpt"
    assert torch.load(mid, map_location="cpu", weights_only=False)["loops"]["fit_loop"]["state_dict"][
        "combined_loader"] == [{"epoch": 0, "batches": 2}]
    proc = train(tmp_path / "b", *common, f"ckpt_path='{mid}'")  # quoted: Lightning's file names hold '='
    assert "not resumable" not in proc.stderr
    final = [torch.load(tmp_path / run / "run" / "checkpoints" / "last.ckpt", map_location="cpu",
                        weights_only=False) for run in ("a", "b")]
    assert final[0]["global_step"] == final[1]["global_step"] == 10
    for key, value in final[0]["state_dict"].items():
        assert torch.equal(value, final[1]["state_dict"][key]), key


def test_non_finite_loss_stops_with_a_clear_error():
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        cfg = compose("train", overrides=["model=v3", "data=procedural_tiny"])
    module = hydra.utils.instantiate(cfg.model)
    x0 = torch.full((2, 32, 2), float("nan"))
    batch = {"x0": x0, "start": x0[:, 0], "goal": x0[:, -1], "maps": torch.zeros(2, 3, 64, 64)}
    with pytest.raises(NonFiniteLossError, match="non-finite training loss"):
        module.training_step(batch, 0)


def test_every_train_config_composes():
    experiments = sorted(p.stem for p in (CONF / "experiment").glob("*.yaml"))
    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        for exp in experiments:
            cfg = compose("train", overrides=[f"experiment={exp}"], return_hydra_config=True)
            assert cfg.release_dir.startswith("checkpoints/") and cfg.model.architecture in exp
        for model in ("v1", "v3"):
            cfg = compose("train", overrides=[f"model={model}", "data=procedural_tiny", "trainer=ddp"],
                          return_hydra_config=True)
            assert cfg.trainer.strategy == "ddp" and tuple(cfg.loader.map_size) == tuple(cfg.model.map_size)
        cfg = compose("train", overrides=["model=v1", "data=procedural_tiny", "logger=wandb"],
                      return_hydra_config=True)
        assert cfg.logger.offline is True


def test_wandb_logger_writes_an_offline_run(tmp_path):
    train(tmp_path, "model=v3", "logger=wandb", "trainer.max_epochs=1", "+trainer.limit_train_batches=2",
          "+trainer.limit_val_batches=1", "model.sample_every_n_epochs=0")
    runs = list((tmp_path / "run" / "wandb").glob("offline-run-*"))
    assert len(runs) == 1 and any(runs[0].glob("*.wandb"))  # logged locally, nothing sent


@pytest.mark.parametrize(("override", "message"), [("trainer.max_epochs=-1", "trainer.max_epochs must be >= 1"),
                                                   ("ckpt_path=https://example.org/x.ckpt", "must be a local"),
                                                   ("ckpt_path=/no/such.ckpt", "must be a local")])
def test_unbounded_or_remote_training_is_refused(tmp_path, override, message):
    proc = subprocess.run([sys.executable, "train.py", "model=v3", "data=procedural_tiny",
                           f"data.out_dir={tmp_path / 'data'}", f"hydra.run.dir={tmp_path / 'run'}", override],
                          cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert proc.returncode != 0 and message in proc.stderr and "Traceback" not in proc.stderr


def test_ddp_on_the_cpu_trains_each_rank_on_its_own_share(tmp_path):
    # two processes (gloo): an epoch of half a single process's steps, as each rank takes every other batch
    from dataclasses import replace

    from smelldiff.data.generate import dataset_spec
    from smelldiff.diffusion.datamodule import ProceduralDataModule

    train(tmp_path / "ddp", "model=v1", "trainer.max_epochs=1", "model.sample_every_n_epochs=0",
          "+trainer.limit_val_batches=1", "trainer=ddp_cpu", f"data.out_dir={tmp_path / 'data'}",
          "release_dir=" + str(tmp_path / "ddp" / "release"), timeout=900)
    spec = dataset_spec("procedural_tiny", tmp_path)
    one = ProceduralDataModule(replace(spec, out_dir=str(tmp_path / "data")), batch_size=16)
    one.setup()
    single = len(one.train_dataloader())  # the batches of an epoch on one process
    state = torch.load(tmp_path / "ddp" / "run" / "checkpoints" / "last.ckpt", map_location="cpu", weights_only=False)
    assert single >= 4 and state["global_step"] == single // 2, (single, state["global_step"])
    meta = json.loads((tmp_path / "ddp" / "release" / "metadata.json").read_text())
    assert meta["hardware"]["devices"] == 2 and meta["hardware"]["accelerator"] == "CPUAccelerator"


def test_a_release_dir_that_cannot_take_the_release_is_refused_before_training(tmp_path):
    foreign = tmp_path / "mine"
    foreign.mkdir()
    (foreign / "notes.txt").write_text("a user's file")
    blocked = tmp_path / "a_file"
    blocked.write_text("")
    from smelldiff.diffusion.release import CheckpointError, check_release_dir

    proc = subprocess.run([sys.executable, "train.py", "model=v3", "data=procedural_tiny",
                           f"data.out_dir={tmp_path / 'data'}", f"hydra.run.dir={tmp_path / 'run'}",
                           f"release_dir={foreign}"], cwd=ROOT, capture_output=True, text=True, timeout=300)
    assert proc.returncode != 0 and "was not made by smelldiff" in proc.stderr and "Traceback" not in proc.stderr
    assert not (tmp_path / "run" / "checkpoints").exists()  # nothing trained
    assert (foreign / "notes.txt").read_text() == "a user's file"
    with pytest.raises(CheckpointError, match="cannot be written"):
        check_release_dir(blocked / "release")
