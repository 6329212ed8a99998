"""Released denoiser weights: safetensors (EMA weights) plus a JSON metadata file.

Loading never unpickles anything: the architecture is rebuilt from the metadata and the tensors
are read with safetensors.
"""

from __future__ import annotations

import json
from pathlib import Path

import torch
from safetensors.torch import load_file, save_file

from smelldiff.diffusion.models import MODELS
from smelldiff.npz_files import read_json

RELEASE_FORMAT = "smelldiff.denoiser"
RELEASE_VERSION = 1


class CheckpointError(ValueError):
    """A released checkpoint that is missing, corrupt, or inconsistent with its metadata."""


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


def load_release(folder: str | Path) -> tuple[torch.nn.Module, dict]:
    """Rebuild the denoiser from ``metadata.json`` and load ``weights.safetensors``; (model, metadata)."""
    folder = Path(folder)
    meta_path, weights = folder / "metadata.json", folder / "weights.safetensors"
    if not meta_path.exists() or not weights.exists():
        raise CheckpointError(f"{folder}: a released checkpoint needs metadata.json and weights.safetensors")
    meta = read_json(meta_path, RELEASE_FORMAT, RELEASE_VERSION, CheckpointError, "checkpoint metadata")
    if meta.get("architecture") not in MODELS:
        raise CheckpointError(f"{meta_path}: unknown architecture {meta.get('architecture')!r}")
    try:
        tensors = load_file(str(weights))
    except Exception as err:  # safetensors raises its own error types for corrupt files
        raise CheckpointError(f"{weights}: not a readable safetensors file ({err})") from None
    model = MODELS[meta["architecture"]](**meta.get("network", {}))
    missing, unexpected = model.load_state_dict(tensors, strict=False)
    if missing or unexpected:
        raise CheckpointError(f"{weights}: tensors do not match the {meta['architecture']} architecture "
                              f"(missing {missing[:3]}, unexpected {unexpected[:3]})")
    model.eval()
    return model, meta
