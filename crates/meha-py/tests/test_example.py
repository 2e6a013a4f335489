"""examples/analysis.py runs and writes a PNG."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from conftest import EXAMPLES


def test_analysis_example_writes_a_png(tmp_path: Path) -> None:
    out = tmp_path / "sweep.png"
    proc = subprocess.run(
        [sys.executable, str(EXAMPLES / "analysis.py"), "--out", str(out), "--points", "6"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert proc.returncode == 0, proc.stderr
    assert out.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert "best feasible tracking" in proc.stdout
