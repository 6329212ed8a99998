"""Suite ``world_maps``: render every requested world's planning rasters and sweep path."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from smelldiff.eval.world_figures import plot_planning_maps
from smelldiff.world.coverage import serpentine_path
from smelldiff.world.occupancy import PlanningMaps
from smelldiff.world.room import committed_worlds, load_room


@dataclass
class WorldMapsSuite:
    """Render occupancy, inflation and clearance PNGs for ``worlds`` (names or YAML paths).

    An empty ``worlds`` list means every committed world.
    """

    worlds: list[str]
    lane_spacing: float
    sweep_height: float

    def run(self, out_dir: str | Path) -> dict[str, str]:
        """Write ``<out_dir>/<world>_maps.png`` per world; return {world: png path}."""
        out_dir = Path(out_dir)
        written = {}
        for world in self.worlds or committed_worlds():
            room = load_room(world)
            maps = PlanningMaps(room)
            sweep = serpentine_path(room, lane_spacing=self.lane_spacing, height=self.sweep_height)
            written[room.name] = str(plot_planning_maps(maps, out_dir / f"{room.name}_maps.png", sweep))
        return written
