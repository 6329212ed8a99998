"""Running an eval suite through eval.py on its committed config, for the suite tests."""

import csv
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def run_eval(suite, out, *overrides, env=None):
    """``eval.py suite=SUITE`` writing to ``out``; ``env``: variables set for that run only."""
    proc = subprocess.run([sys.executable, "eval.py", f"suite={suite}", f"out_dir={out}",
                           f"hydra.run.dir={out / 'hydra'}", *overrides],
                          cwd=ROOT, capture_output=True, text=True, timeout=900,
                          env=None if env is None else {**os.environ, **env})
    assert proc.returncode == 0, proc.stderr[-3000:]


def table_rows(path):

    return list(csv.DictReader(path.open()))
