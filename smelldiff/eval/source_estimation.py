"""Suite ``source_estimation``: the paper's Table "Source-estimation error", the reference ethanol
case, and the species ablation, from one multi-gas e-nose sweep.

One time-resolved sweep of the room with one leak per gas (methane, chlorine, carbon monoxide)
gives one SweepMap per gas; each gas's strongest zone yields the estimates. Field-peak
displacement is the distance from the source to the peak of the true time-averaged field at the
sensing height. The ethanol case (a separate sweep) splits estimator error from field
displacement. The ablation sums the three maps into one and uses its single smoothed peak for
every query. The fast path (time-averaged fields sampled along the same path) is run beside the
time-resolved sweep and their difference is reported.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from smelldiff.dispersion.domain import DispersionDomain
from smelldiff.dispersion.filaments import FilamentConfig
from smelldiff.dispersion.mean_field import matched_diffusivity
from smelldiff.dispersion.scene import AveragingConfig, time_averaged_plane
from smelldiff.eval.sweep_figures import plot_sweep_maps
from smelldiff.eval.tables import markdown_table, write_csv, write_table
from smelldiff.mapping.estimators import kernel_dmv_peak, plume_posterior, smoothed_peak, zone_centroid
from smelldiff.mapping.zones import ZoneConfig, extract_zones
from smelldiff.sensing.sweep import SweepConfig, fast_sweep, map_difference, run_sweep
from smelldiff.sensing.sweep_map import SweepMap
from smelldiff.world.coverage import serpentine_path
from smelldiff.world.occupancy import PlanningMaps
from smelldiff.world.room import load_room

PAPER = {  # Table "Source-estimation error" (m) and Section "Peak accuracy and field displacement"
    "plume posterior": {"methane": 6.18, "chlorine": 9.29, "carbon_monoxide": 1.36},
    "zone centroid": {"methane": 1.16, "chlorine": 0.27, "carbon_monoxide": 1.16},
    "smoothed peak": {"methane": 0.10, "chlorine": 0.22, "carbon_monoxide": 1.22},
    "field-peak displacement": {"methane": 0.07, "chlorine": 0.07, "carbon_monoxide": 1.25},
}
PAPER_ETHANOL = {"true field peak to source": 2.30, "estimate to source": 2.40, "estimate to true field peak": 0.10}
PAPER_ABLATION = {"separate maps": 0.51, "summed field": 2.02}
ROW_METHODS = [("plume posterior", "plume_posterior"), ("zone centroid", "zone_centroid"),
               ("smoothed peak", "smoothed_peak"), ("kernel DM+V peak", "kernel_dmv_peak")]


@dataclass
class SourceEstimationSuite:
    """``flow``: a flow backend (``conf/flow/``: builtin, openfoam, uniform), composed by the
    suite config; ``flow@suite.flow=openfoam`` runs the study under OpenFOAM."""

    world: str
    flow: object
    sources: dict
    reference: dict
    sweep: dict
    filament: FilamentConfig  # conf/dispersion/
    zones: dict
    lane_spacing: float
    seed: int

    def _estimates(self, sweep: SweepMap, record, flow, maps, zcfg, fcfg, gas) -> tuple[list, dict, np.ndarray]:
        zones, smooth = extract_zones(sweep, zcfg)
        if not zones:
            return [], {}, smooth
        z = zones[0]
        points = record["positions"] if record is not None else None
        values = record["readings"][gas] if record is not None else None
        est = {"smoothed_peak": smoothed_peak(z, smooth), "zone_centroid": zone_centroid(z, smooth, sweep.grid),
               "plume_posterior": plume_posterior(z, sweep, flow, ~maps.occupancy, matched_diffusivity(fcfg))}
        if points is not None:
            est["kernel_dmv_peak"] = kernel_dmv_peak(z, points, values, sweep.grid)
        return zones, est, smooth

    def run(self, out_dir: str | Path) -> dict:
        out_dir = Path(out_dir)
        room = load_room(self.world)
        maps = PlanningMaps(room)
        flow = self.flow.solve(room)
        speed = float(flow.meta.get("speed", float("nan")))
        domain = DispersionDomain.build(room, flow)
        fcfg = self.filament
        scfg = SweepConfig(**self.sweep)
        zcfg = ZoneConfig(**self.zones)
        path = serpentine_path(room, lane_spacing=self.lane_spacing, height=0.5)
        sources = {g: np.asarray(p, dtype=float) for g, p in self.sources.items()}
        averaging = AveragingConfig(duration=scfg.spin_up + 300.0, spin_up=scfg.spin_up, z=0.5)

        sweeps, record = run_sweep(domain, {g: p[None] for g, p in sources.items()}, path, scfg, fcfg, self.seed)
        truth = {g: time_averaged_plane(domain, g, p, fcfg, averaging, self.seed) for g, p in sources.items()}
        fast = fast_sweep(truth, path, maps, scfg)
        grid = maps.grid
        per_case, table, results = [], {}, {}
        for gas, src in sources.items():
            zones, est, smooth = self._estimates(sweeps[gas], record, flow, maps, zcfg, fcfg, gas)
            field_peak = grid.centre_of(np.array(np.unravel_index(np.argmax(truth[gas].values), grid.shape)))
            displacement = float(np.linalg.norm(field_peak - src[:2]))
            table.setdefault("field-peak displacement", {})[gas] = displacement
            fast_zones, fast_est, _ = self._estimates(fast[gas], None, flow, maps, zcfg, fcfg, gas)
            diff = map_difference(sweeps[gas], fast[gas])
            for label, key in ROW_METHODS:
                if key in est:
                    err = float(np.linalg.norm(est[key].position - src[:2]))
                    table.setdefault(label, {})[gas] = err
                    fast_err = (float(np.linalg.norm(fast_est[key].position - src[:2])) if key in fast_est else None)
                    per_case.append({"gas": gas, "method": key, "x": float(est[key].position[0]),
                                     "y": float(est[key].position[1]), "error_m": err,
                                     "fast_path_error_m": fast_err, "zones": len(zones),
                                     "map_rms_diff_rel": diff["rms_relative"]})
            if not zones:
                per_case.append({"gas": gas, "method": "none", "zones": 0, "note": "no detection above threshold"})
            results[gas] = {"zones": zones, "estimates": est, "smooth": smooth, "field_peak": field_peak}
        plot_sweep_maps(sweeps, results, sources, room, out_dir / "sweep_maps.png",
                        f"time-resolved e-nose sweep, inlet {speed:.1f} m/s")

        # reference ethanol case: estimator error vs field displacement
        ref_gas, ref_src = self.reference["gas"], np.asarray(self.reference["source"], dtype=float)
        ref_sweeps, ref_record = run_sweep(domain, {ref_gas: ref_src[None]}, path, scfg, fcfg, self.seed + 1)
        ref_truth = time_averaged_plane(domain, ref_gas, ref_src, fcfg, averaging, self.seed + 1)
        _, ref_est, _ = self._estimates(ref_sweeps[ref_gas], ref_record, flow, maps, zcfg, fcfg, ref_gas)
        ref_peak = grid.centre_of(np.array(np.unravel_index(np.argmax(ref_truth.values), grid.shape)))
        ethanol_rows = []
        for label, key in ROW_METHODS:
            if key in ref_est:
                p = ref_est[key].position
                ethanol_rows.append({"estimator": label,
                                     "true field peak to source": float(np.linalg.norm(ref_peak - ref_src[:2])),
                                     "estimate to source": float(np.linalg.norm(p - ref_src[:2])),
                                     "estimate to true field peak": float(np.linalg.norm(p - ref_peak))})

        # species ablation: one summed map -> one coordinate for every query
        total = SweepMap(
            "all", grid, sum(s.mean for s in sweeps.values()), np.max([s.count for s in sweeps.values()], axis=0))
        summed_zones, summed_smooth = extract_zones(total, zcfg)
        separate = {g: table["smoothed peak"].get(g) for g in sources}
        summed = {}
        if summed_zones:
            coord = summed_zones[0].peak_position
            summed = {g: float(np.linalg.norm(coord - sources[g][:2])) for g in sources}
        ablation_rows = [{"representation": "separate per-gas maps", **separate,
                          "mean": float(np.mean([v for v in separate.values() if v is not None]))},
                         {"representation": "one summed field", **summed,
                          "mean": float(np.mean(list(summed.values()))) if summed else None}]

        gases = list(sources)
        rows = [{"error (m)": label, **table[label]} for label in
                ["plume posterior", "zone centroid", "smoothed peak", "kernel DM+V peak", "field-peak displacement"]
                if label in table]
        write_table(out_dir, rows, ["error (m)", *gases],
                    f"Source-estimation error from the same multi-gas sweep ({room.name}, inlet {speed:.1f} m/s, "
                    "time-resolved filament plumes, PID channels). Field-peak displacement is a reference.",
                    "tab:est", digits=2)
        write_table(out_dir, ethanol_rows, list(ethanol_rows[0]) if ethanol_rows else ["estimator"],
                    f"Reference {ref_gas} case: estimator error vs field displacement (m).", "tab:ethanol",
                    digits=2, name="ethanol_table")
        write_table(out_dir, ablation_rows, ["representation", *gases, "mean"],
                    "Species ablation: smoothed-peak error with separate maps vs one summed field (m).",
                    "tab:ablation", digits=2, name="ablation_table")
        write_csv(out_dir / "per_case.csv", per_case)
        self._paper_vs_ours(out_dir, table, ethanol_rows, ablation_rows, gases, sweeps, fast)
        return {"table": table, "ethanol": ethanol_rows, "ablation": ablation_rows}

    def _paper_vs_ours(self, out_dir, table, ethanol_rows, ablation_rows, gases, sweeps, fast):
        rows = []
        for label, paper in PAPER.items():
            for gas in gases:
                rows.append({"quantity": label, "gas": gas, "paper (m)": paper.get(gas),
                             "ours (m)": table.get(label, {}).get(gas)})
        post = next((r for r in ethanol_rows if r["estimator"] == "smoothed peak"), None)
        eth = [{"quantity": k, "paper (m)": v, "ours, smoothed peak (m)": post[k] if post else None}
               for k, v in PAPER_ETHANOL.items()]
        abl = [{"quantity": r["representation"], "paper mean (m)": PAPER_ABLATION[k], "ours mean (m)": r["mean"]}
               for r, k in zip(ablation_rows, PAPER_ABLATION, strict=True)]
        diffs = [{"gas": g, **map_difference(sweeps[g], fast[g])} for g in gases]
        text = ("# Source estimation: paper vs ours\n\nOur sources, room and flow are this suite's config, not the "
                "paper's (its geometry is not published), so rows compare orders of magnitude and trends.\n\n"
                "## Table 'Source-estimation error'\n\n" + markdown_table(rows, list(rows[0]), 2)
                + "\n## Reference ethanol case\n\n" + markdown_table(eth, list(eth[0]), 2)
                + "\n## Species ablation\n\n" + markdown_table(abl, list(abl[0]), 2)
                + "\n## Time-resolved sweep vs time-averaged fast path (relative map difference)\n\n"
                + markdown_table(diffs, list(diffs[0]), 3))
        (Path(out_dir) / "paper_vs_ours.md").write_text(text)
