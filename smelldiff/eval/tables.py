"""Writing suite tables in the paper's formats: Markdown, CSV and LaTeX (booktabs)."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np


def _fmt(value, digits: int) -> str:
    if value is None:
        return "-"
    if isinstance(value, float):
        return f"{value:.{digits}f}"
    return str(value)


def mean_sd(values, mean: str = ".3f", sd: str = ".3f") -> str:
    """"mean ± s.d." (sample s.d.; 0 for one value) of ``values`` with None left out, formatted by
    ``mean`` and ``sd``; no values: "-"."""
    v = np.asarray([x for x in values if x is not None], dtype=float)
    if not len(v):
        return "-"
    return f"{v.mean():{mean}} ± {v.std(ddof=1) if len(v) > 1 else 0.0:{sd}}"


def markdown_table(rows: list[dict], columns: list[str], digits: int = 3) -> str:
    head = "| " + " | ".join(columns) + " |\n|" + "---|" * len(columns) + "\n"
    return head + "".join("| " + " | ".join(_fmt(r.get(c), digits) for c in columns) + " |\n" for r in rows)


def latex_table(rows: list[dict], columns: list[str], caption: str, label: str, digits: int = 3) -> str:
    def esc(s: str) -> str:
        return s.replace("_", r"\_").replace("%", r"\%").replace("&", r"\&")

    body = "".join(" & ".join(esc(_fmt(r.get(c), digits)) for c in columns) + r" \\" + "\n" for r in rows)
    return (r"\begin{table}[t]" + "\n" + rf"\caption{{{esc(caption)}}}" + "\n" + rf"\label{{{label}}}" + "\n"
            + r"\centering\footnotesize" + "\n" + rf"\begin{{tabular}}{{l{'c' * (len(columns) - 1)}}}" + "\n"
            + r"\toprule" + "\n" + " & ".join(esc(c) for c in columns) + r" \\" + "\n" + r"\midrule" + "\n"
            + body + r"\bottomrule" + "\n" + r"\end{tabular}" + "\n" + r"\end{table}" + "\n")


def write_csv(path: Path, rows: list[dict]) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    columns = list(dict.fromkeys(k for r in rows for k in r))
    with path.open("w", newline="") as fh:
        writer = csv.DictWriter(fh, fieldnames=columns)
        writer.writeheader()
        writer.writerows(rows)
    return path


def write_table(out_dir: Path, rows: list[dict], columns: list[str], caption: str, label: str,
                digits: int = 3, name: str = "table") -> dict[str, str]:
    """Write ``<name>.md``, ``<name>.csv`` and ``<name>.tex`` into ``out_dir``; return their paths."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    md = out_dir / f"{name}.md"
    md.write_text(f"{caption}\n\n" + markdown_table(rows, columns, digits))
    tex = out_dir / f"{name}.tex"
    tex.write_text(latex_table(rows, columns, caption, label, digits))
    csv_path = write_csv(out_dir / f"{name}.csv", [{c: r.get(c) for c in columns} for r in rows])
    return {"md": str(md), "csv": str(csv_path), "tex": str(tex)}
