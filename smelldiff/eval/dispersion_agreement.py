"""Suite ``dispersion_agreement``: mean-field vs filament time averages on the same room and flow.

Per (gas, source): the distance between the two fields' peaks at z = 0.5 m and the Pearson
correlation of the two normalised planes over the free cells.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from smelldiff.dispersion.domain import FREE, DispersionDomain
from smelldiff.dispersion.filaments import FilamentConfig
from smelldiff.dispersion.scene import AveragingConfig, mean_field_plane, time_averaged_plane
from smelldiff.eval.dispersion_figures import plot_gas_planes
from smelldiff.eval.tables import write_table
from smelldiff.flow.backends import BuiltinFlow
from smelldiff.world.room import load_room


@dataclass
class DispersionAgreementSuite:
    world: str
    speed: float
    gases: list[str]
    sources: list[list[float]]
    seed: int

    def run(self, out_dir: str | Path) -> dict:
        out_dir = Path(out_dir)
        room = load_room(self.world)
        domain = DispersionDomain.build(room, BuiltinFlow(speed=self.speed).solve(room))
        grid = domain.grid.planar()
        averaging = AveragingConfig()
        layer = int(domain.grid.cell_of(np.array([0.0, 0.0, averaging.z]))[0])
        free = domain.kind[layer] == FREE
        rows = []
        for gas in self.gases:
            solver = None
            for source in self.sources:
                fil = time_averaged_plane(domain, gas, source, FilamentConfig(), averaging, self.seed)
                mf, solver = mean_field_plane(domain, gas, source, solver=solver)
                peaks = [grid.centre_of(np.array(np.unravel_index(np.argmax(f.values), grid.shape)))
                         for f in (fil, mf)]
                rows.append({"gas": gas, "source": str(source),
                             "filament peak": str(np.round(peaks[0], 2).tolist()),
                             "mean-field peak": str(np.round(peaks[1], 2).tolist()),
                             "peak distance (m)": float(np.linalg.norm(peaks[0] - peaks[1])),
                             "profile correlation": float(np.corrcoef(fil.values[free], mf.values[free])[0, 1])})
                if source == self.sources[0]:
                    plot_gas_planes({"filament": fil, "mean field": mf}, {"filament": source, "mean field": source},
                                    room, out_dir / f"{gas}_filament_vs_mean_field.png",
                                    f"{gas}, inlet {self.speed} m/s")
        write_table(out_dir, rows, list(rows[0]),
                    f"Mean field vs time-averaged filament model at z = {averaging.z} m in {room.name}, inlet "
                    f"{self.speed} m/s.", "tab:dispersion_agreement")
        return {"rows": rows}
