"""Procedural data set: the full 75,000 x 250 set from scratch (2 worker processes), its peak
memory, and a continuous-checker pass over every stored trajectory. Targets: <= 3 min, <= 2 GB."""

from __future__ import annotations

import resource
import shutil
import tempfile
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from benchmarks.common import measure_table, write
from smelldiff.data.generate import dataset_spec
from smelldiff.data.store import load_dataset
from smelldiff.world.segments import path_valid


def main() -> None:
    folder = Path(tempfile.mkdtemp(prefix="smelldiff-dataset-"))
    spec = replace(dataset_spec("procedural_paper"), out_dir=str(folder))
    try:
        t0 = time.perf_counter()
        manifest = spec.generate(progress=False)
        gen_s = time.perf_counter() - t0
        peak_children = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024  # MiB (Linux: KiB)
        peak_self = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
        _, arrays = load_dataset(folder)
        slot = {int(k): i for i, k in enumerate(arrays["layout_index"])}
        t0 = time.perf_counter()
        valid = np.array([path_valid(arrays["inflated"][slot[int(k)]], 0.1, p)
                          for p, k in zip(arrays["paths"], arrays["layout"], strict=True)])
        check_s = time.perf_counter() - t0
    finally:
        shutil.rmtree(folder, ignore_errors=True)
    c = manifest["counts"]
    rows = [{"generation_s": gen_s, "peak_rss_worker_mib": peak_children, "peak_rss_main_mib": peak_self,
             **c, "valid_trajectories": int(valid.sum()), "checker_s": check_s,
             "dataset_hash": manifest["dataset_hash"]}]
    text = measure_table("Data set benchmark: procedural_paper (250 layouts x 300 A* trajectories), 2 workers", [
        ("generation from scratch", f"{gen_s:.1f} s", "<= 180 s"),
        ("peak memory (largest worker / main)", f"{peak_children:.0f} / {peak_self:.0f} MiB", "<= 2048 MiB"),
        ("trajectories stored", f"{c['trajectories']} over {c['layouts_used']} layouts", "75,000 x 250"),
        ("layouts skipped (no free pair 3 m apart)", f"{c['layouts_skipped']}", "-"),
        ("requests dropped (resampled route invalid)", f"{c['dropped_requests']}", "-"),
        ("continuous-checker pass", f"{int(valid.sum())}/{len(valid)} valid ({check_s:.1f} s)", "all"),
        ("data set hash", f"`{manifest['dataset_hash'][:16]}...`", "-"),
    ])
    write("dataset", rows, text, threads="2 worker processes")


if __name__ == "__main__":
    main()
