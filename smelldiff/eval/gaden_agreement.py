"""Suite ``gaden_agreement``: our filament model against GADEN's own simulations.

Each case (:mod:`smelldiff.dispersion.gaden_case`: GADEN's wind, obstacle map and source) is run
through our filament model on GADEN's wind, and our time-averaged plane at GADEN's z = 0 layer is
compared with the mean of GADEN's 50 snapshots by :func:`~smelldiff.dispersion.plume_agreement.agreement`
(Pearson r, centroid, spreads along and across the corridor, axis profile). GADEN's own
snapshot-to-snapshot variability (the mean of the first 25 snapshots against the other 25) is the
noise floor, reported beside each case.

At most two of our parameters are fitted, on ``fit_case`` only: the filament growth ``gamma`` and
the turbulent step ``noise_std`` (the two that set a plume's spread; the release scale cannot move
any measure here, all of which are scale-free), over the grid ``fit``, by the highest Pearson r
(ties: the smaller centroid offset, then the earlier grid entry). Every other case is reported with
them fixed, beside our defaults (GADEN's shipped example scenarios) unfitted.

Source localisation on GADEN's plumes: our e-nose sweeps GADEN's snapshots (:meth:`sweep`), and
the mission's source inference (:func:`smelldiff.mission.mission.locate`, with GADEN's wind as
the flow and the fitted filament settings for the forward model) estimates the source, beside the
smoothed sweep peak; per_case.csv holds both errors.

Without any of the archives (a machine without ../shared/external) the suite writes skipped.md
saying so and stops. Outputs: table.md / .csv / .tex, fit.csv (the grid on the fit case), per_case.csv, and per case
``<case>_fields.png`` (ours beside GADEN's) and ``<case>_profiles.png`` (the axis profiles).
"""

from __future__ import annotations

import itertools
from dataclasses import asdict, dataclass, replace
from pathlib import Path

import numpy as np

from smelldiff.dispersion.filaments import FilamentConfig
from smelldiff.dispersion.gaden_case import GadenCase, GadenCaseError, load_gaden_case
from smelldiff.dispersion.plume_agreement import agreement, axis_profile, noise_floor
from smelldiff.dispersion.scene import AveragingConfig, time_averaged_plane
from smelldiff.eval.tables import write_csv, write_table
from smelldiff.sensing.sweep import SweepConfig, check_sweep_path, sample_positions, sensor_maps
from smelldiff.sensing.sweep_map import SweepMap
from smelldiff.world.coverage import serpentine_path
from smelldiff.world.fields import GridField
from smelldiff.world.occupancy import PlanningMaps

TARGETS = {"pearson_r": 0.9, "centroid_offset_m": 0.2, "spread": 0.15}  # the acceptance, corridor_2


@dataclass
class GadenAgreementSuite:
    cases: list[str]  # GADEN case archives (../shared/external/gaden/*.npz, or any in that layout)
    fit_case: str  # the case name the two parameters are fitted on
    filament: FilamentConfig  # our model's settings besides the fitted two (conf/dispersion/)
    fit: dict  # {"gamma": [...], "noise_std": [...]}
    averaging: dict  # AveragingConfig fields but z (GADEN's layer)
    mission: object  # the deployed Mission (conf/mission/default.yaml): its sweep, zones, localise and source_term
    lane_spacing: float  # m between the sweep's lanes
    snapshot_period: float  # s between GADEN's snapshots (not in the archive)
    heights_above_layer: list[float]  # m: the candidate source heights, above GADEN's layer in ours
    seed: int

    def _cases(self) -> dict[str, GadenCase]:
        missing = [p for p in self.cases if not Path(p).is_file()]
        if missing and len(missing) < len(self.cases):
            raise GadenCaseError(f"GADEN case archives {missing} are absent; they are the external reference data of "
                                 "../shared/external/gaden/ (see its README), or give suite.cases=[PATH.npz, ...]")
        cases = {}
        for path in self.cases:
            case = load_gaden_case(path)
            cases[case.name] = case
        if self.fit_case not in cases:
            raise GadenCaseError(f"fit_case {self.fit_case!r} is not among the cases {sorted(cases)}")
        return cases

    def ours(self, case: GadenCase, config: FilamentConfig) -> GridField:
        """Our time-averaged plane at the case's layer."""
        averaging = AveragingConfig(**(self.averaging | {"z": case.plane_z}))
        return time_averaged_plane(case.domain, case.gas, case.source, config, averaging, self.seed)

    def run(self, out_dir: str | Path) -> dict:
        out_dir = Path(out_dir)
        if not any(Path(p).is_file() for p in self.cases):  # no external data on this machine: say so, skip
            note = (f"skipped: none of the GADEN case archives {self.cases} is here; they are the external "
                    "reference data of ../shared/external/gaden/ (see its README)")
            (out_dir / "skipped.md").write_text(note + "\n")
            print(note)
            return {"skipped": note}
        cases = self._cases()
        base = self.filament
        fitted_on = cases[self.fit_case]
        cell = fitted_on.room.resolution
        grid_rows = []
        for i, (gamma, noise) in enumerate(itertools.product(self.fit["gamma"], self.fit["noise_std"])):
            plane = self.ours(fitted_on, replace(base, gamma=float(gamma), noise_std=float(noise)))
            grid_rows.append({"entry": i, "gamma": float(gamma), "noise_std": float(noise)}
                             | agreement(plane.values, fitted_on.mean, cell))
        best = min(grid_rows, key=lambda r: (-r["pearson_r"], r["centroid_offset_m"], r["entry"]))
        chosen = replace(base, gamma=best["gamma"], noise_std=best["noise_std"])
        write_csv(out_dir / "fit.csv", grid_rows)
        rows, per_case = [], []
        for name, case in cases.items():
            floor = noise_floor(case.snapshots, cell)
            rows.append(_row(name, "GADEN first 25 vs last 25 snapshots (noise floor)", floor))
            planes = {}
            for label, config in (("ours, defaults", base), (f"ours, fitted on {self.fit_case}", chosen)):
                planes[label] = self.ours(case, config)
                result = agreement(planes[label].values, case.mean, cell)
                rows.append(_row(name, label, result))
            fitted = rows[-1]
            per_case.append({"case": name, "fitted_on": self.fit_case, "gamma": chosen.gamma,
                             "noise_std": chosen.noise_std} | {k: v for k, v in fitted.items()
                                                               if k not in ("case", "model")}
                            | {f"noise floor {k}": v for k, v in rows[-3].items() if k not in ("case", "model")})
            per_case[-1] |= self.localise(case, chosen)
            figures(case, planes, out_dir)
        write_table(out_dir, rows, list(rows[0]),
                    f"Our filament model on GADEN's wind against GADEN's own time average (mean of its "
                    f"{len(fitted_on.snapshots)} snapshots, z = 0 layer). gamma and noise_std fitted on "
                    f"{self.fit_case} only (gamma {chosen.gamma:g} m^2/s, noise_std {chosen.noise_std:g} m). Targets "
                    f"on the other cases: r >= {TARGETS['pearson_r']}, centroid within "
                    f"{TARGETS['centroid_offset_m']} m, spreads within {TARGETS['spread']:.0%}.",
                    "tab:gaden_agreement")
        write_csv(out_dir / "per_case.csv", per_case)
        return {"fit": {"gamma": chosen.gamma, "noise_std": chosen.noise_std}, "per_case": per_case,
                "config": asdict(chosen)}


    def sweep(self, case: GadenCase) -> SweepMap:
        """The e-nose's sweep of GADEN's plume: a reading at time t (from the sweep's start) samples
        the cell it is in on snapshot round(t / snapshot_period), counted cyclically over the
        record (the snapshots are a stretch of the developed plume; the sweep outlasts them)."""
        config = SweepConfig(**self.mission.sweep)
        path = serpentine_path(case.room, lane_spacing=self.lane_spacing, height=case.plane_z)
        maps = PlanningMaps(case.room)
        check_sweep_path(path, maps)
        times, positions = sample_positions(path, config.speed, config.sample_rate)
        frame = np.round(times / self.snapshot_period).astype(int) % len(case.snapshots)
        iy, ix = case.room.grid2d.cell_of(positions[:, :2]).T
        true_ppm = {case.gas: case.snapshots[frame, iy, ix]}
        sweeps, _ = sensor_maps(true_ppm, positions, config, case.room.grid2d, self.seed,
                                {"gaden_case": case.name, "snapshot_period": self.snapshot_period})
        return sweeps[case.gas]

    def localise(self, case: GadenCase, filament: FilamentConfig) -> dict:
        """The mission's source inference on the sweep of GADEN's plume with GADEN's wind as the
        flow, beside the smoothed sweep peak; errors in m to GADEN's source (x, y)."""
        from smelldiff.mapping.source_term import SourceTermConfig
        from smelldiff.mapping.zones import ZoneConfig, extract_zones
        from smelldiff.mission.localise import LocaliseConfig
        from smelldiff.mission.mission import locate

        sweep = self.sweep(case)
        term = SourceTermConfig(**(self.mission.source_term | {
            "sensor_height": case.plane_z, "heights": tuple(round(case.plane_z + h, 9) for h in
                                                            self.heights_above_layer)}))
        zone_config = ZoneConfig(**self.mission.zones)
        posteriors = locate(sweep, case.domain, filament, term, LocaliseConfig(**self.mission.localise), zone_config)
        zones, _ = extract_zones(sweep, zone_config)
        truth = case.source[:2]
        out = {"cells swept": int((sweep.count > 0).sum()), "zones": len(zones)}
        if posteriors:
            best = posteriors[0]
            out |= {"inference mode": best.mode.round(3).tolist(),
                    "inference error (m)": float(np.linalg.norm(best.mode - truth)),
                    "credible radius (m)": float(best.radius),
                    "in credible region": bool(np.any(np.linalg.norm(best.region - truth, axis=1)
                                                      <= 0.5 * case.room.resolution * np.sqrt(2)))}
        if zones:
            out |= {"smoothed peak": zones[0].peak_position.round(3).tolist(),
                    "smoothed peak error (m)": float(np.linalg.norm(zones[0].peak_position - truth))}
        return out


def _row(case: str, model: str, a: dict) -> dict:
    return {"case": case, "model": model, "pearson r": round(a["pearson_r"], 3),
            "centroid offset (m)": round(a["centroid_offset_m"], 3),
            "spread along (ours / GADEN)": round(a["spread_x_ratio"], 3),
            "spread across (ours / GADEN)": round(a["spread_y_ratio"], 3),
            "axis profile r": round(a["profile_r"], 3), "peak (ours / GADEN)": round(a["peak_ratio"], 3)}


def figures(case: GadenCase, planes: dict[str, GridField], out_dir: Path) -> None:
    """<case>_fields.png: GADEN's mean beside ours; <case>_profiles.png: the axis profiles."""
    import matplotlib.pyplot as plt

    from smelldiff.eval.dispersion_figures import plot_gas_planes

    theirs = GridField(case.mean, case.room.grid2d, "concentration", "ppm", {"z": case.plane_z})
    shown = {f"GADEN (mean of {len(case.snapshots)})": theirs} | planes
    plot_gas_planes(shown, dict.fromkeys(shown, case.source), case.room, out_dir / f"{case.name}_fields.png",
                    f"{case.name}: {case.gas}, GADEN's wind")
    x = (np.arange(case.mean.shape[1]) + 0.5) * case.room.resolution
    fig, ax = plt.subplots(figsize=(7, 3.5), constrained_layout=True)
    for label, field in shown.items():
        ax.plot(x, axis_profile(field.values), label=label)
    ax.axvline(case.source[0], color="k", ls=":", lw=1, label="source x")
    ax.set_xlabel("x along the corridor (m)")
    ax.set_ylabel("share of the plume per 0.1 m")
    ax.set_title(f"{case.name}: concentration summed across the corridor")
    ax.legend(fontsize=8)
    fig.savefig(out_dir / f"{case.name}_profiles.png", dpi=110)
    plt.close(fig)
