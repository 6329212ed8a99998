"""The embedded default end to end (``smelldiff demo``): writes a report folder."""

from __future__ import annotations

from pathlib import Path

from smelldiff.eval.world_maps import WorldMapsSuite


def run_demo(out_dir: Path) -> Path:
    """Run every stage available and write ``out_dir/index.md`` listing what was produced."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    maps = WorldMapsSuite().run(out_dir / "worlds")
    lines = ["# SmellDiffusion demo report", "", "## Worlds (occupancy, inflation, clearance, sweep)", ""]
    lines += [f"- {name}: [{Path(p).name}]({Path(p).relative_to(out_dir)})" for name, p in maps.items()]
    index = out_dir / "index.md"
    index.write_text("\n".join(lines) + "\n")
    return out_dir
