"""What the Hydra entry points share: bad input reported in one line naming it, exit status 2."""

from __future__ import annotations

import sys
from collections.abc import Callable

from hydra.errors import InstantiationException


def run_reporting(fn: Callable, cfg, name: str):
    """``fn(cfg)``; a ValueError, KeyError, FileNotFoundError or a config's refused input (Hydra's
    InstantiationException, unwrapped) becomes ``name: error: ...`` on stderr and exit 2."""
    import matplotlib

    matplotlib.use("Agg")  # files only; the package itself never picks a backend
    try:
        return fn(cfg)
    except (ValueError, KeyError, FileNotFoundError, InstantiationException) as err:
        print(f"{name}: error: {err.__cause__ or err}", file=sys.stderr)
        sys.exit(2)
