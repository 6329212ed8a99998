"""The HTML report in headless Chromium: it loads without script errors and every figure renders.
Small settings: a report of one world's maps, written the way the demo writes its page."""

import re
import shutil
import subprocess
from pathlib import Path

import pytest

from smelldiff.eval.report_html import write_html
from smelldiff.eval.runner import compose_suite

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")


@pytest.mark.skipif(CHROMIUM is None, reason="Debian's chromium is not installed (.ci/run installs it)")
def test_report_page_renders_every_figure_in_headless_chromium(tmp_path):
    maps = compose_suite("world_maps", ["suite.worlds=[reference_room]"]).run(tmp_path / "worlds")
    lines = ["# report", "", "## Worlds", ""] + [f"- {n}: [{Path(p).name}](worlds/{Path(p).name})"
                                                 for n, p in maps.items()]
    index = tmp_path / "index.md"
    index.write_text("\n".join(lines) + "\n")
    page = write_html(index)
    shutil.rmtree(tmp_path / "worlds")  # the page must not need its folder
    proc = subprocess.run([CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                           "--disable-background-networking", "--disable-component-update", "--disable-sync",
                           f"--user-data-dir={tmp_path / 'profile'}", "--enable-logging=stderr", "--v=0",
                           "--virtual-time-budget=5000", "--dump-dom", page.as_uri()],
                          capture_output=True, text=True, timeout=120)
    body = re.search(r"<body[^>]*>", proc.stdout)
    assert body, proc.stderr[-2000:]
    assert f'data-figures="{len(maps)}"' in body.group(0) and 'data-broken="0"' in body.group(0)
    assert "Uncaught" not in proc.stderr  # no script error on the page
