"""Released denoiser weights: safetensors (EMA weights) plus a JSON metadata file.

Loading never unpickles anything: the architecture is rebuilt from the metadata and the tensors
are read with safetensors.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

import torch
from safetensors.torch import load_file, save_file

from smelldiff.diffusion.inputs import MAP_INPUTS
from smelldiff.diffusion.models import MODELS
from smelldiff.versioned_files import checked_file, is_finite_number, read_json

RELEASE_FORMAT = "smelldiff.denoiser"
RELEASE_VERSION = 1
# caps on what a release's metadata may ask for, checked before anything is allocated (the
# releases use 64 steps, 60 x 100 maps, horizon 32 and at most 128 channels)
MAX_STEPS = 1000
MAX_MAP_SIDE = 512
HORIZONS = (4, 256)
MAX_WIDTH = 1024  # any integer network setting (channels, features, blocks, kernel, ...)
MAX_WEIGHTS_BYTES = 2**30


RELEASES = Path(__file__).resolve().parents[1] / "checkpoints"  # shipped with the package


def checkpoint_dir(model: str) -> Path:
    """The released checkpoint named ``model`` (``smelldiff/checkpoints/<model>``, shipped with the
    package; a folder of that name in the working directory does not shadow it), or, for a path
    (one with a separator), that folder."""
    if "/" in model or "\\" in model or model.startswith("."):
        return Path(model)
    return RELEASES / model


class CheckpointError(ValueError):
    """A released checkpoint that is missing, corrupt, or inconsistent with its metadata."""


def check_release_dir(folder: str | Path) -> Path:
    """Before training: ``folder`` can take a release. It must be missing, empty, a release already
    (its metadata.json says so) or a folder the project made, and writable (a probe file is written
    and removed). :class:`CheckpointError` names the folder otherwise, before any work is done."""
    from smelldiff.output_dirs import OutputFolderError, check_replaceable

    folder = Path(folder)
    meta = folder / "metadata.json"
    released = False
    if meta.is_file():
        try:
            read_json(meta, RELEASE_FORMAT, RELEASE_VERSION, CheckpointError, "checkpoint metadata")
            released = True
        except CheckpointError:
            pass
    if not released:
        try:
            check_replaceable(folder, "release_dir")
        except OutputFolderError as err:
            raise CheckpointError(str(err)) from None
    try:
        folder.mkdir(parents=True, exist_ok=True)
        probe = folder / f".write-probe-{os.getpid()}"
        probe.write_bytes(b"")
        probe.unlink()
    except OSError as err:
        raise CheckpointError(f"release_dir {folder} cannot be written ({err.strerror}): choose another folder "
                              "before training, not after") from None
    return folder


def save_release(folder: str | Path, model: torch.nn.Module, architecture: str, network: dict, meta: dict) -> Path:
    """Write ``weights.safetensors`` and ``metadata.json`` into ``folder``."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    tensors = {k: v.detach().cpu().contiguous() for k, v in model.state_dict().items()}
    save_file(tensors, str(folder / "weights.safetensors"))
    n_params = sum(v.numel() for v in tensors.values())
    metadata = {"format": RELEASE_FORMAT, "version": RELEASE_VERSION, "architecture": architecture,
                "network": network, "parameters": int(n_params), **meta}
    (folder / "metadata.json").write_text(json.dumps(metadata, indent=1))
    return folder


def _whole(value, lo: int, hi: int) -> bool:
    return isinstance(value, int) and not isinstance(value, bool) and lo <= value <= hi


def check_metadata(meta: dict, meta_path: Path) -> None:
    """Refuse metadata outside what a release can be (:data:`MAX_STEPS` and the other caps), each
    error naming the file, the field and the cap."""
    def refuse(field: str, value, allowed: str):
        raise CheckpointError(f"{meta_path}: {field} {value!r:.80} is outside what a release may hold ({allowed})")

    if "diffusion_steps" in meta and not _whole(meta["diffusion_steps"], 1, MAX_STEPS):
        refuse("diffusion_steps", meta["diffusion_steps"], f"a whole number in [1, {MAX_STEPS}]")
    betas = [meta.get(k, v) for k, v in (("beta_start", 1e-4), ("beta_end", 0.02))]
    if not all(is_finite_number(b) for b in betas) or not 0 < betas[0] <= betas[1] < 1:
        refuse("beta_start / beta_end", betas, "0 < beta_start <= beta_end < 1")
    size = meta.get("map_size", [60, 100])
    if not (isinstance(size, list) and len(size) == 2 and all(_whole(v, 8, MAX_MAP_SIDE) for v in size)):
        refuse("map_size", size, f"two whole numbers in [8, {MAX_MAP_SIDE}]")
    inputs = meta.get("map_inputs", list(MAP_INPUTS[:3]))
    if not (isinstance(inputs, list) and inputs and set(map(str, inputs)) <= set(MAP_INPUTS)):
        refuse("map_inputs", inputs, f"a list drawn from {list(MAP_INPUTS)}")
    if "sampling_steps" in meta:
        n = meta.get("diffusion_steps", 64) if _whole(meta.get("diffusion_steps", 64), 1, MAX_STEPS) else 64
        own = meta["sampling_steps"]
        if not (isinstance(own, list) and 1 <= len(own) <= n and all(_whole(v, 0, n - 1) for v in own)
                and all(a > b for a, b in zip(own[:-1], own[1:], strict=True))):
            refuse("sampling_steps", own, f"a descending list of distinct step indices in [0, {n - 1}]")
    network = meta.get("network", {})
    if not isinstance(network, dict):
        refuse("network", network, "a mapping of the architecture's settings")
    if "horizon" in network and not _whole(network["horizon"], *HORIZONS):
        refuse("network.horizon", network["horizon"], f"a whole number of waypoints in {list(HORIZONS)}")
    for key, value in network.items():
        values = value if isinstance(value, list) else [value]
        if len(values) > 16 or any(isinstance(v, int) and not isinstance(v, bool) and not 0 <= v <= MAX_WIDTH
                                   for v in values):
            refuse(f"network.{key}", value, f"whole numbers in [0, {MAX_WIDTH}], at most 16 of them")


def _architecture(record: dict, where) -> type:
    """The denoiser class that ``record["architecture"]`` names; anything else is a CheckpointError."""
    name = record.get("architecture")
    if not isinstance(name, str) or name not in MODELS:
        raise CheckpointError(f"{where}: unknown architecture {name!r}")
    return MODELS[name]


def load_release(folder: str | Path) -> tuple[torch.nn.Module, dict]:
    """Rebuild the denoiser from ``metadata.json`` and load ``weights.safetensors``; (model, metadata)."""
    folder = Path(folder)
    meta_path, weights = folder / "metadata.json", folder / "weights.safetensors"
    if not meta_path.exists() or not weights.exists():
        raise CheckpointError(f"{folder}: a released checkpoint needs metadata.json and weights.safetensors")
    meta = read_json(meta_path, RELEASE_FORMAT, RELEASE_VERSION, CheckpointError, "checkpoint metadata")
    _architecture(meta, meta_path)
    check_metadata(meta, meta_path)
    checked_file(weights, CheckpointError, "checkpoint weights", MAX_WEIGHTS_BYTES)
    try:
        tensors = load_file(str(weights))
    except Exception as err:  # safetensors raises its own error types for corrupt files
        raise CheckpointError(f"{weights}: not a readable safetensors file ({err})") from None
    trained = meta.get("config") or {}
    for key, trained_key in (("diffusion_steps", "n_steps"), ("network", "network")):
        if trained_key in trained and key in meta and trained[trained_key] != meta[key]:
            raise CheckpointError(f"{meta_path}: {key} {meta[key]!r} disagrees with the training config's "
                                  f"{trained_key} {trained[trained_key]!r}")
    try:
        model = MODELS[meta["architecture"]](**meta.get("network", {}))
        missing, unexpected = model.load_state_dict(tensors, strict=False)
    except (TypeError, RuntimeError) as err:  # unknown network keys, or tensors of other shapes
        raise CheckpointError(f"{weights}: does not fit the {meta['architecture']} network of {meta_path} "
                              f"({str(err).splitlines()[0][:200]})") from None
    if missing or unexpected:
        raise CheckpointError(f"{weights}: tensors do not match the {meta['architecture']} architecture "
                              f"(missing {missing[:3]}, unexpected {unexpected[:3]})")
    model.eval()
    return model, meta


def load_training_checkpoint(path: str | Path) -> tuple[torch.nn.Module, dict, int]:
    """The EMA denoiser of a Lightning training checkpoint, its module hyper-parameters and its
    global step. Read with ``torch.load(weights_only=True)``: tensors and plain containers only."""
    path = Path(path)
    if not path.is_file():
        raise CheckpointError(f"{path}: no such training checkpoint")
    try:
        ckpt = torch.load(path, map_location="cpu", weights_only=True)
        hp, state = dict(ckpt["hyper_parameters"]), ckpt["state_dict"]
        step = int(ckpt["global_step"])
    except Exception as err:  # torch raises several types for truncated or foreign files
        raise CheckpointError(f"{path}: not a readable training checkpoint ({type(err).__name__}: {err})") from None
    model = _architecture(hp, path)(**(hp.get("network") or {}))
    ema = {k[len("ema."):]: v for k, v in state.items() if k.startswith("ema.")}
    missing, unexpected = model.load_state_dict(ema, strict=False)
    if missing or unexpected:
        raise CheckpointError(f"{path}: EMA tensors do not match the {hp['architecture']} architecture "
                              f"(missing {missing[:3]}, unexpected {unexpected[:3]})")
    return model.eval(), hp, step
