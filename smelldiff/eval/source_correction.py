"""Suite ``source_correction``: the geometry study from our own physics and the paper's analysis
(Section "Obstacle-Aware Source Estimation": displaced counts, the source-referenced fit, Table
"Held-out source error after peak retrieval"), for every observed-peak definition, plus the
physics table (filament model with GADEN's skip-move and with sliding walls, mean-field solver).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from smelldiff.correction.gate import ray_distance
from smelldiff.correction.model import CorrectionModel, released_model_path
from smelldiff.eval.correction.analysis import (
    DISPLACED_M,
    displaced_counts,
    method_rows,
    source_referenced_fit,
    study_arrays,
)
from smelldiff.eval.correction.map_matching import MapLibrary
from smelldiff.eval.correction.study import StudyConfig, generate_study, load_maps, study_folder
from smelldiff.eval.tables import markdown_table, write_csv, write_table
from smelldiff.world.room import load_room

PAPER_COUNTS = {0.1: "0/40", 0.5: "0/192", 1.0: "28/192"}
PAPER_TABLE = [("peak alone", 0.205, 0.377, 1.468, "0/204"), ("matching everywhere", 0.356, 0.919, 0.517, "204/204"),
               ("ported gate", 0.222, 0.826, 1.468, "11/204"), ("calibrated gate", 0.180, 0.353, 0.592, "14/204")]
OBSERVED = ("sweep_smoothed", "sweep_raw", "field_smoothed", "field_raw")
OURS = "learned gate + displacement transfer (ours)"
MAP_OURS = "map gate + map matching (ours)"
MAP_ROWS = ("map matching everywhere (dense library)", MAP_OURS)


@dataclass
class SourceCorrectionSuite:
    study: StudyConfig  # conf/study/
    variants: list[dict]  # physics variants (StudyConfig overrides)
    rooms: list[str]  # additional rooms (one-sided Fisher test against the main one)
    rooms_spacing: float  # m, lattice of the additional rooms
    primary: str  # the observed peak of the main table (what the robot measures)
    study_dir: str
    workers: int
    progress: bool
    release: bool  # also write the correction model into the package (smelldiff/checkpoints/correction/)
    library_offset: float | None  # m: the dense map library's lattice shift (None: no whole-map matching)
    sweep_passes: list[int]  # added tables whose sweeps run the path this many times (each a second main study)
    local_look: dict | None  # LocalLookConfig settings: added tables whose robot also takes a second look

    def _run_study(self, overrides: dict) -> tuple[StudyConfig, list[dict], float, Path]:
        cfg = replace(self.study, **overrides)
        folder = study_folder(self.study_dir, cfg)
        t0 = time.perf_counter()
        records = generate_study(cfg, folder, self.workers, self.progress)
        return cfg, records, time.perf_counter() - t0, folder

    def _map_library(self) -> tuple[list[dict], dict] | None:
        """The dense library: records and maps of a study on the shifted lattice (None: off)."""
        if self.library_offset is None:
            return None
        cfg, records, _, folder = self._run_study({"lattice_offset": self.library_offset, "maps": True})
        return records, load_maps(folder, [r["id"] for r in records], cfg)

    def run(self, out_dir: str | Path) -> dict:
        import matplotlib.pyplot as plt

        out_dir = Path(out_dir)
        out_dir.mkdir(parents=True, exist_ok=True)
        cfg, records, seconds, folder = self._run_study({"maps": self.library_offset is not None})
        library = self._map_library()
        room = load_room(cfg.world)
        boxes, size = room.boxes(planar=True), np.asarray(room.size[:2])
        write_csv(out_dir / "records.csv", [flatten(r) for r in records])
        counts, fits, tables, summary = [], [], {}, {}
        studies = [(cfg, records, folder, OBSERVED, "")]
        # more evidence per case, one more main study each: the sweep run back and forth, a second look
        more = [({"sweep": {**cfg.sweep, "passes": n}}, f"sweep_{n}_passes", f"_{n}_passes") for n in self.sweep_passes]
        if self.local_look is not None:
            more.append(({"local_look": dict(self.local_look)}, "local_look", "_local_look"))
        keep_maps = {"maps": self.library_offset is not None}
        for overrides, name, suffix in more:
            more_cfg, more_records, _, more_folder = self._run_study(overrides | keep_maps)
            write_csv(out_dir / f"records_{name}.csv", [flatten(r) for r in more_records])
            studies.append((more_cfg, more_records, more_folder, ("sweep_smoothed", "sweep_raw"), suffix))
        for study_cfg, study_records, where, observed_peaks, suffix in studies:
            maps = None if library is None else load_maps(where, [r["id"] for r in study_records], study_cfg)
            for observed in observed_peaks:
                s = study_arrays(study_records, observed, boxes, size)
                for row in displaced_counts(s):
                    counts.append({"observed peak": observed + suffix, **row,
                                   "paper": PAPER_COUNTS.get(round(row["inlet (m/s)"], 3), "-")})
                fits.append({"observed peak": observed + suffix, **source_referenced_fit(s)})
                if int(s.displaced[s.train].sum()) >= 2 and int((~s.displaced[s.train]).sum()) >= 2:
                    tables[observed + suffix] = (*self._method_rows(s, observed, study_records, maps, library), s)
        write_table(out_dir, counts, ["observed peak", "inlet (m/s)", "displaced", "configurations", "paper"],
                    f"Displaced configurations (peak-to-source > {DISPLACED_M} m) per inlet, {cfg.world}, "
                    f"{len(records)} configurations.", "tab:displaced", name="displaced")
        write_table(out_dir, fits, list(fits[0]), "Source-referenced fit d = l - c (paper: c = 0.497 m, 12 fit / 9 "
                    "eval cases, MAE 0.265 m, R^2 0.832, baseline 0.538 m).", "tab:fit", name="fit")
        columns = ["method", "all mean", "P95", "displaced", "non-displaced", "calls", "precision", "recall",
                   "improved", "degraded", "non-displaced degraded"]
        for observed, (rows, details, s) in tables.items():
            write_table(out_dir, rows, columns, f"Held-out source error (m) after peak retrieval; observed peak: "
                        f"{observed}; {int((~s.train).sum())} evaluation configurations.", "tab:correction",
                        name=f"correction_{observed}")
            summary[observed] = {k: v for k, v in details.items() if k != "errors"}
            self.figures(plt, out_dir, observed, details, s)
        if self.primary in tables:
            model = self.correction_model(cfg, room, tables[self.primary])
            model.save(out_dir / "correction_model.json")
            if self.release:
                model.save(released_model_path(cfg.world))
        rooms = self.rooms_table(out_dir, records, cfg, boxes, size)
        if rooms:
            write_table(out_dir, rooms, list(rooms[0]), "Displaced configurations in the additional rooms against "
                        "the main room (one-sided Fisher exact test, H1: the main room displaces more).",
                        "tab:rooms", name="rooms")
        physics = self.physics_table(out_dir, boxes, size, records, cfg)
        write_table(out_dir, physics, list(physics[0]), "Displaced configurations under other physics (same "
                    "positions and inlets).", "tab:physics", name="physics")
        (out_dir / "timing.md").write_text(f"# Study timing\n\n{cfg.world}: {len(records)} configurations, "
                                           f"{seconds:.1f} s in this run (records already on disk are reused).\n")
        self.write_comparison(out_dir, counts, fits, tables)
        return {"summary": summary, "counts": counts}

    @staticmethod
    def _method_rows(s, observed: str, records: list[dict], maps: dict | None,
                     library: tuple[list[dict], dict] | None) -> tuple[list[dict], dict]:
        """The correction table of one observed-peak definition; with the dense ``library``, whole-map
        matching reads ``maps`` (the study's, rows as ``records``): sweep peaks the sweep maps, field
        peaks the plane, both against the library's time-averaged planes as templates. The shifted
        lattice's sweeps have one pass whatever the study's (its planes do not depend on passes)."""
        if library is None:
            return method_rows(s)
        kind = observed.split("_")[0]
        sweep = kind == "sweep"  # a sweep map has readings only where the robot went
        lib_records, lib_maps = library
        extra = MapLibrary(lib_maps[kind], np.array([r["source"][:2] for r in lib_records]),
                           np.array([r["peaks"][observed] for r in lib_records]),
                           np.array([r["inlet"] for r in lib_records]),
                           lib_maps["observed"] if sweep else None, lib_maps["field"])
        row_of = {r["id"]: i for i, r in enumerate(records)}
        rows = [row_of[i] for i in s.ids]
        return method_rows(s, maps[kind][rows], extra, maps["observed"][rows] if sweep else None, maps["field"][rows])

    def correction_model(self, cfg: StudyConfig, room, table) -> CorrectionModel:
        """The calibrated gate and the training library of the primary observed peak."""
        _, details, s = table
        gate = details["calibrated"]
        tr = s.train
        return CorrectionModel(cfg.world, room.content_hash(), cfg.gas, self.primary, gate["l_max"], gate["u_min"],
                               s.inlet[tr].tolist(), s.peak[tr].tolist(), s.source[tr].tolist())

    def rooms_table(self, out_dir: Path, main_records: list[dict], main_cfg: StudyConfig, boxes, size) -> list[dict]:
        from scipy.stats import fisher_exact

        if not self.rooms:
            return []
        studies = []
        for world in self.rooms:
            cfg, records, _, _ = self._run_study({"world": world, "spacing": self.rooms_spacing})
            write_csv(out_dir / f"records_{world}.csv", [flatten(r) for r in records])
            room = load_room(world)
            studies.append((world, records, room.boxes(planar=True), np.asarray(room.size[:2])))
        out = []
        for observed in OBSERVED:
            main = study_arrays(main_records, observed, boxes, size)
            a, n = int(main.displaced.sum()), len(main.ids)
            rows = {w: study_arrays(r, observed, b, sz) for w, r, b, sz in studies}
            b = sum(int(s.displaced.sum()) for s in rows.values())
            m = sum(len(s.ids) for s in rows.values())
            p = fisher_exact([[a, n - a], [b, m - b]], alternative="greater").pvalue
            out.append({"observed peak": observed, main_cfg.world: f"{a}/{n}",
                        **{w: f"{int(s.displaced.sum())}/{len(s.ids)}" for w, s in rows.items()},
                        "additional rooms": f"{b}/{m}", "Fisher p (one-sided)": float(p)})
        return out

    def physics_table(self, out_dir: Path, boxes, size, main_records: list[dict], main_cfg: StudyConfig) -> list[dict]:
        runs = [(physics_label(main_cfg), main_records)]
        for overrides in self.variants:
            cfg, records, _, _ = self._run_study(overrides)
            runs.append((physics_label(cfg), records))
            slug = "".join(c if c.isalnum() else "_" for c in physics_label(cfg)).strip("_")
            write_csv(out_dir / f"records_{slug}.csv", [flatten(r) for r in records])
        out = []
        for label, records in runs:
            row = {"physics": label}
            for observed in OBSERVED:
                counts = displaced_counts(study_arrays(records, observed, boxes, size))
                row[observed] = " / ".join(str(c["displaced"]) for c in counts) + f" of {counts[0]['configurations']}"
            out.append(row)
        return out

    @staticmethod
    def figures(plt, out_dir: Path, observed: str, details: dict, s) -> None:
        errs = details["errors"]
        fig, ax = plt.subplots(1, 3, figsize=(15, 4.2))
        for name in ("peak alone", "matching everywhere", "calibrated gate", "learned gate (ours)", OURS, *MAP_ROWS):
            if name not in errs:
                continue
            e = np.sort(errs[name])
            ax[0].step(e, np.arange(1, len(e) + 1) / len(e), where="post", label=name)
        ax[0].set(xlabel="source error (m)", ylabel="fraction of evaluation cases", title=f"error CDF ({observed})")
        ax[0].legend(fontsize=8)
        ev = ~s.train
        disp = np.flatnonzero(s.displaced[ev])
        order = disp[np.lexsort((s.source[ev][disp, 1], s.source[ev][disp, 0]))]
        x = np.arange(len(order))
        shown = [n for n in ("peak alone", "calibrated gate", OURS, MAP_OURS) if n in errs]
        width = 0.8 / len(shown)
        for k, name in enumerate(shown):
            ax[1].bar(x + width * (k - (len(shown) - 1) / 2), errs[name][order], width=width, label=name)
        ax[1].set(xlabel="displaced evaluation case (by source x, y)", ylabel="error (m)",
                  title="every displaced case, before and after")
        ax[1].legend(fontsize=8)
        ell = ray_distance(s.source, s.flow_source, s.boxes)
        hit = np.isfinite(ell)
        ax[2].scatter(ell[hit & ~s.displaced], s.error[hit & ~s.displaced], s=8, c="0.6", label="not displaced")
        ax[2].scatter(ell[hit & s.displaced & s.train], s.error[hit & s.displaced & s.train], s=14,
                      label="displaced, train")
        ax[2].scatter(ell[hit & s.displaced & ~s.train], s.error[hit & s.displaced & ~s.train], s=14, marker="^",
                      label="displaced, eval")
        fit = source_referenced_fit(s)
        if fit["c"] is not None:
            line = np.linspace(0, 8, 50)
            ax[2].plot(line, line - fit["c"], "k--", label=f"d = l - {fit['c']:.2f}")
        ax[2].set(xlabel="ray distance l from the true source along the flow (m)", ylabel="peak displacement (m)",
                  title="displacement against l", xlim=(0, 8))
        ax[2].legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(out_dir / f"correction_{observed}.png", dpi=110)
        plt.close(fig)

    def write_comparison(self, out_dir: Path, counts, fits, tables) -> None:
        text = ["# Source correction: paper vs ours\n",
                "Paper: GADEN filaments in OpenFOAM flow, 424 unique configurations. Ours: the built-in flow solver "
                "and our filament model (GADEN's skip-move rule) on a 0.5 m lattice of source positions at every "
                "inlet. Observed peak of the main rows: " + self.primary + ".\n",
                "## Displaced configurations\n", markdown_table(counts, list(counts[0])),
                "\n## Source-referenced fit\n", markdown_table(fits, list(fits[0]))]
        for observed, (rows, details, _) in tables.items():
            paper = {r[0]: r for r in PAPER_TABLE}
            merged = [{"method": r["method"], "ours all mean": r["all mean"], "paper all mean": paper.get(r["method"],
                       (None,) * 5)[1], "ours P95": r["P95"], "paper P95": paper.get(r["method"], (None,) * 5)[2],
                       "ours displaced": r["displaced"], "paper displaced": paper.get(r["method"], (None,) * 5)[3],
                       "ours calls": r["calls"], "paper calls": paper.get(r["method"], (None,) * 5)[4],
                       "precision": r["precision"], "recall": r["recall"]} for r in rows]
            text += [f"\n## Held-out source error after peak retrieval (observed peak: {observed})\n",
                     markdown_table(merged, list(merged[0])), "\n" + targets(rows) + "\n"]
            if "map_matching" in details:
                m = details["map_matching"]
                if m["mode"] == "shift":
                    how = (f"templates moved by up to {m['radius_cells']} cells, mean of the best {m['combine']} "
                           f"hypotheses")
                else:
                    how = f"k = {m['k']}, smoothing {m['smoothing_cells']:g} cells"
                text.append(f"Whole-map matching chosen by leave-one-position-out error on the training split: "
                            f"{m['mode']} estimate, {m['transform']} transform, {how} (error {m['loo_error']:.3f} m); "
                            f"library of {m['library_maps']} maps, {m['extra_maps']} of them from the shifted "
                            f"lattice.\n")
        (out_dir / "paper_vs_ours.md").write_text("\n".join(text))


def targets(rows: list[dict]) -> str:
    """Each of our gated rows against the targets (precision >= 0.8 at recall >= 0.9, displaced
    error cut >= 70 %, all-case cut >= 25 %, <= 3 % of non-displaced cases degraded by > 0.05 m)."""
    by = {r["method"]: r for r in rows}
    base = by["peak alone"]
    n_eval = int(base["calls"].split("/")[1])
    non_disp = n_eval - int(by["oracle gate (true displacement)"]["calls"].split("/")[0])
    lines = []
    for ours in (r for r in rows if r["method"].endswith("(ours)")):
        disp_cut = 100 * (1 - ours["displaced"] / base["displaced"]) if base["displaced"] else float("nan")
        all_cut = 100 * (1 - ours["all mean"] / base["all mean"])
        degraded = 100 * ours["non-displaced degraded"] / max(non_disp, 1)
        precision = float("nan") if ours["precision"] is None else ours["precision"]
        recall = float("nan") if ours["recall"] is None else ours["recall"]
        lines.append(f"- {ours['method']}: precision {precision:.2f} at recall {recall:.2f} (target >= 0.8 at "
                     f">= 0.9); displaced-case error cut {disp_cut:.0f} % (target >= 70 %); all-case mean error cut "
                     f"{all_cut:.0f} % (target >= 25 %); non-displaced cases degraded by more than 0.05 m: "
                     f"{ours['non-displaced degraded']}/{non_disp} = {degraded:.1f} % (target <= 3 %).")
    return "Our rows against the targets:\n\n" + "\n".join(lines)


def physics_label(cfg: StudyConfig) -> str:
    label = cfg.physics if cfg.physics == "mean_field" else f"{cfg.physics} ({cfg.obstacle_mode})"
    return label + (f", {cfg.flow} flow" if isinstance(cfg.flow, str) and cfg.flow != "builtin" else "")


def flatten(record: dict) -> dict:
    out = {k: record[k] for k in ("id", "inlet", "physics", "obstacle_mode", "seed", "position_hash", "peak_ppm")}
    out |= {"source_x": record["source"][0], "source_y": record["source"][1]}
    for name, p in record["peaks"].items():
        out |= {f"{name}_x": p[0], f"{name}_y": p[1]}
    for name, u in record["flow"].items():
        out |= {f"flow_{name}_u": u[0], f"flow_{name}_v": u[1]}
    return out | ({"look_stations": record["look_stations"]} if "look_stations" in record else {})
