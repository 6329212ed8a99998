"""Shared pieces of the benchmarks: request sampling, timing, and writing results."""

from __future__ import annotations

import json
import platform
import time
from pathlib import Path

from smelldiff.eval.tables import markdown_table
from smelldiff.planning.requests import free_pairs  # noqa: F401  (re-exported for the benchmarks)

OUT = Path("results/benchmarks")


def time_ms(fn) -> float:
    """Wall time of one call of ``fn()`` in ms."""
    t0 = time.perf_counter()
    fn()
    return (time.perf_counter() - t0) * 1e3


def cpu() -> dict:
    """The CPU's model, its vector and matrix extensions, and the core count (Linux /proc/cpuinfo)."""
    import os

    model, flags = platform.processor() or platform.machine(), set()
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            key, _, value = line.partition(":")
            if key.strip() == "model name":
                model = value.strip()
            elif key.strip() == "flags":
                flags = set(value.split())
    except OSError:
        pass
    wanted = {"avx2": "AVX2", "avx512f": "AVX-512", "avx512_bf16": "AVX-512 BF16", "amx_bf16": "AMX"}
    return {"model": model, "extensions": [name for flag, name in wanted.items() if flag in flags],
            "cores": os.cpu_count()}


def versions() -> dict:
    """Versions of the numerical runtimes the benchmarks time (None where one is not installed)."""
    from importlib.metadata import PackageNotFoundError, version

    out = {}
    for label, package in (("torch", "torch"), ("OpenVINO", "openvino"), ("ONNX Runtime", "onnxruntime"),
                           ("numpy", "numpy"), ("numba", "numba")):
        try:
            out[label] = version(package)
        except PackageNotFoundError:
            out[label] = None
    return out


def hardware_header(threads: int | str) -> tuple[str, dict]:
    """The line every benchmark file starts with, and its JSON form: the CPU model, which of AVX2,
    AVX-512, AVX-512 BF16 and AMX it has (and lacks), the core count, the threads the benchmark
    ran on, and the runtimes' versions."""
    c, v = cpu(), versions()
    lacks = [e for e in ("AVX2", "AVX-512", "AVX-512 BF16", "AMX") if e not in c["extensions"]]
    ext = ", ".join(c["extensions"]) or "none of AVX2 / AVX-512 / AMX"
    line = (f"CPU: {c['model']} ({ext}" + (f"; no {', '.join(lacks)}" if lacks and c["extensions"] else "") +
            f"), {c['cores']} cores, " + (f"{threads} thread(s)" if isinstance(threads, int) else str(threads))
            + f" used; Python {platform.python_version()}, "
            + ", ".join(f"{k} {val}" for k, val in v.items() if val))
    return line, {"machine": platform.machine(), "processor": platform.processor(), "python": platform.python_version(),
                  "cpu": c, "threads": threads, "versions": v}


def write(name: str, rows: list[dict] | dict, markdown: str, threads: int | str = 1) -> None:
    """results/benchmarks/<name>.json and .md, each led by :func:`hardware_header`."""
    OUT.mkdir(parents=True, exist_ok=True)
    line, meta = hardware_header(threads)
    (OUT / f"{name}.json").write_text(json.dumps({"meta": meta, "rows": rows}, indent=2))
    markdown = f"{line}\n\n" + markdown
    (OUT / f"{name}.md").write_text(markdown)
    print(markdown)
    print(f"written: {OUT / name}.json, {OUT / name}.md")


def measure_table(title: str, measures: list[tuple[str, str, str]], notes: str = "") -> str:
    """Markdown '| measure | ours | target |' table under ``title``."""
    rows = [{"measure": str(m), "ours": str(ours), "target": str(target)} for m, ours, target in measures]
    return f"# {title}\n\n" + markdown_table(rows, ["measure", "ours", "target"]) + (f"\n{notes}\n" if notes else "")
