"""Language grounding latency: library import plus model load, and per-request latency of the
default grounding (conf/grounding/default.yaml) on new, uncached requests, one torch thread.
Targets: import + load <= 10 s, request <= 50 ms. all-mpnet-base-v2 is measured too when its
packages are installed (requirements-encoders.txt)."""

from __future__ import annotations

import time

import numpy as np

from benchmarks.common import measure_table, write

QUERIES = [f"{w} near the {p}" for w in ("a sharp smell", "a sweet smell", "strange fumes", "a leak")
           for p in ("door", "window", "pump", "tank", "stairs")]


def main() -> None:
    t0 = time.perf_counter()
    import sentence_transformers  # noqa: F401  (torch and transformers come with it)
    import torch

    from smelldiff.graph.encoders import EncoderError, build_encoder
    from smelldiff.graph.grounding import Grounder, grounding_config

    import_s = time.perf_counter() - t0
    torch.set_num_threads(1)
    rows, lines = [], []
    for name in ("minilm", "mpnet"):
        t0 = time.perf_counter()
        try:
            encoder = build_encoder(name)
        except EncoderError as err:
            lines.append((f"{name}: not installed", str(err)[:60], "-"))
            continue
        load_s = time.perf_counter() - t0
        grounder = Grounder(encoder, grounding_config(encoder=name))  # candidate embeddings, computed once
        grounder.ground("warm-up request")
        times = []
        for q in QUERIES:
            t0 = time.perf_counter()
            grounder.ground(q)
            times.append((time.perf_counter() - t0) * 1e3)
        r = {"encoder": name, "import_s": import_s, "load_s": load_s, "import_plus_load_s": import_s + load_s,
             "query_ms_median": float(np.median(times)), "query_ms_max": float(np.max(times))}
        rows.append(r)
        lines += [(f"{name}: import + load (torch, transformers, weights)", f"{r['import_plus_load_s']:.2f} s",
                   "<= 10 s"),
                  (f"{name}: request latency, median of {len(QUERIES)} new requests", f"{r['query_ms_median']:.1f} ms",
                   "<= 50 ms"),
                  (f"{name}: request latency, max", f"{r['query_ms_max']:.1f} ms", "-")]
    write("language", rows, measure_table("Language benchmark: default grounding, CPU, one torch thread", lines))


if __name__ == "__main__":
    main()
