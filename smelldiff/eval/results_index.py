"""``results/README.md``: every suite's table, paper comparison and figures, next to the paper table
it reproduces (``python -m smelldiff.eval.results_index``, run by ``make paper``)."""

from __future__ import annotations

import re
import sys
from pathlib import Path

SUITES = {
    "source_estimation": ("Table \"Source-estimation error\"", "python eval.py suite=source_estimation"),
    "source_correction": ("Table \"Held-out source error after peak retrieval\", displaced counts, the fit",
                          "python eval.py suite=source_correction"),
    "language": ("Table \"Language evaluation\"", "python eval.py suite=language"),
    "planner_comparison": ("Table \"Controlled planner comparison\"", "python eval.py suite=planner_comparison"),
    "guidance_ablation": ("Table \"Guidance ablation\"", "python eval.py suite=guidance_ablation"),
    "guidance_dev": ("ours: the guidance ablation on development layouts, where its settings are chosen",
                     "python eval.py suite=guidance_dev"),
    "execution": ("Table \"Matched Gazebo execution results\" (MuJoCo)", "python eval.py suite=execution"),
    "missions": ("ours: randomised missions over six room families, the execution table widened",
                 "python eval.py suite=missions"),
    "source_inference": ("ours: source-term estimation on the reference room's 600 configurations, no library",
                         "python eval.py suite=source_inference"),
    "source_inference_linear_upwind": (
        "ours, not deployed: the same with the second-order upwind mean field, recalibrated",
        "python eval.py suite=source_inference +suite.source_term.advection=linear_upwind 'suite.floors=[0.5]' "
        "out_dir=results/source_inference_linear_upwind"),
    "source_inference_chlorine": (
        "ours, a diagnosis: the same with chlorine, a heavy gas, in the study (sigma and tempering chosen on its "
        "training split)",
        "python eval.py suite=source_inference suite.study.gas=chlorine 'suite.floors=[0.5]' "
        "out_dir=results/source_inference_chlorine"),
    "diffusion_heldout": ("ours: raw proposals on held-out layouts", "python eval.py suite=diffusion_heldout"),
    "diffusion_few_steps": ("ours: the deployed release at 2 to 16 network evaluations and its distilled 4-step "
                            "student", "python eval.py suite=diffusion_few_steps"),
    "learning_curve": ("ours: v4 held-out validity against training steps",
                       "python eval.py suite=learning_curve suite.run_dir=outputs/train/v4"),
    "flow_crosscheck": ("ours: built-in solver vs OpenFOAM", "python eval.py suite=flow_crosscheck"),
    "dispersion_agreement": ("ours: mean field vs filament model", "python eval.py suite=dispersion_agreement"),
    "gaden_agreement": ("ours: our filament model against GADEN's own simulations (external data)",
                        "python eval.py suite=gaden_agreement"),
    "gaden_agreement_linear_upwind": (
        "ours, not deployed: the same, localising with the second-order mean field (per_case.csv)",
        "python eval.py suite=gaden_agreement +suite.mission.source_term.advection=linear_upwind "
        "+suite.mission.source_term.sigma=0.0498 +suite.mission.source_term.temperature=20.14 "
        "out_dir=results/gaden_agreement_linear_upwind"),
    "benchmarks": ("speed, side by side with peers and baselines", "python -m benchmarks"),
}


def write_index(results: Path) -> Path:
    """Write ``results/README.md`` from what the suites left in ``results``."""
    results = Path(results)
    lines = ["# Results", "", "Each folder is written by one command; the paper's numbers sit beside ours in "
             "`paper_vs_ours.md`.", ""]
    for name, (what, command) in SUITES.items():
        folder = results / name
        if not folder.is_dir():
            lines += [f"## {name}: {what}", "", f"not run yet: `{command}`", ""]
            continue
        files = sorted(p.name for p in folder.iterdir() if p.is_file())
        tables = [f for f in files if f.endswith(".md")]
        figures = [f for f in files if f.endswith((".png", ".gif"))]
        lines += [f"## {name}: {what}", "", f"`{command}`", ""]
        lines += [f"- [{f}]({name}/{f})" for f in tables]
        lines += [f"- figure: [{f}]({name}/{f})" for f in figures]
        if (folder / "paper_vs_ours.md").exists():
            paper = (folder / "paper_vs_ours.md").read_text().strip()
            lines += ["", re.sub(r"^(#+) ", lambda m: "#" * (len(m.group(1)) + 2) + " ", paper, flags=re.M)]
        lines.append("")
    out = results / "README.md"
    out.write_text("\n".join(lines))
    return out


if __name__ == "__main__":
    print(write_index(Path(sys.argv[1] if len(sys.argv) > 1 else "results")))
