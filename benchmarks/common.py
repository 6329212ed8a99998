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


def write(name: str, rows: list[dict], markdown: str) -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    c = cpu()
    meta = {"machine": platform.machine(), "processor": platform.processor(), "python": platform.python_version(),
            "cpu": c}
    (OUT / f"{name}.json").write_text(json.dumps({"meta": meta, "rows": rows}, indent=2))
    markdown = (f"CPU: {c['model']} ({', '.join(c['extensions']) or 'no AVX2 / AVX-512 / AMX'}), {c['cores']} cores; "
                f"Python {platform.python_version()}\n\n" + markdown)
    (OUT / f"{name}.md").write_text(markdown)
    print(markdown)
    print(f"written: {OUT / name}.json, {OUT / name}.md")


def measure_table(title: str, measures: list[tuple[str, str, str]], notes: str = "") -> str:
    """Markdown '| measure | ours | target |' table under ``title``."""
    rows = [{"measure": str(m), "ours": str(ours), "target": str(target)} for m, ours, target in measures]
    return f"# {title}\n\n" + markdown_table(rows, ["measure", "ours", "target"]) + (f"\n{notes}\n" if notes else "")
