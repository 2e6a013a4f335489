"""What examples/optimize10.toml's front teaches: which of the five variables it adds to
grid.toml's six move the front.

For seeds 1..N: the front of optimize10.toml (eleven variables), of examples/optimize.toml
(the six, the same budget), and of optimize10.toml with each added variable in turn fixed at
the prototype's value ("drop one"). Every hypervolume is in the normalisation of the grid
front (``--grid DIR``: a grid.toml run directory), as in benches/search_vs_pymoo.py, printed
as a fraction of the grid front's. Then the values the added variables take along the
eleven-variable front (seed 1), and the front itself.

Every run has ``[simulation] bandwidth = false`` unless ``--bandwidth on``: no objective or
constraint uses the two nonlinear bandwidths (about five times the rest of a design's cost),
and the fronts are the same bits either way (the grid front's run, benches/search_vs_pymoo.py,
is made the same way).

    .venv/bin/python benches/optimize10_study.py --grid meha-out/grid --seeds 3
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import tomllib
from pathlib import Path
from typing import Any

import numpy as np

import meha

ROOT = Path(__file__).resolve().parents[1]
TEN = ROOT / "examples" / "optimize10.toml"
SIX = ROOT / "examples" / "optimize.toml"
ADDED = ["input_pistons_per_side", "gear_module_mm", "channel_mm", "bypass_mm",
         "accumulator_piston_mm"]


def front_hv(res: meha.Exploration, ideal: list[float], nadir: list[float]) -> float:
    p = res.pareto
    pts = np.column_stack([p["power_density_w_per_m3"], p["rms_error_deg"]])
    return meha.hypervolume(pts, [True, False], ideal, nadir) if len(pts) else 0.0


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--grid", type=Path, default=ROOT / "meha-out" / "grid")
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--bandwidth", choices=("off", "on"), default="off",
                    help="the nonlinear bandwidth searches (default off: nothing here uses them)")
    args = ap.parse_args()
    print("before:", subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip())
    import csv

    with (args.grid / "pareto.csv").open(newline="") as f:
        g = np.array([[float(r["power_density_w_per_m3"]), float(r["rms_error_deg"])]
                      for r in csv.DictReader(f)])
    ideal = [float(g[:, 0].max()), float(g[:, 1].min())]
    nadir = [float(g[:, 0].min()), float(g[:, 1].max())]
    grid_hv = meha.hypervolume(g, [True, False], ideal, nadir)
    ten: dict[str, Any] = tomllib.loads(TEN.read_text())
    six: dict[str, Any] = tomllib.loads(SIX.read_text())
    if args.bandwidth == "off":
        for c in (ten, six):
            c.setdefault("simulation", {})["bandwidth"] = False
    budget = ten["search"]["evaluations"]
    seeds = range(1, args.seeds + 1)
    runs: dict[str, list[float]] = {}
    first: meha.Optimization | None = None
    for seed in seeds:
        r = meha.optimize(ten, seed=seed, threads=2)
        if first is None:
            first = r
        runs.setdefault("all eleven", []).append(front_hv(r, ideal, nadir) / grid_hv)
        r = meha.optimize(six, seed=seed, threads=2, evaluations=budget,
                          population=ten["search"]["population"])
        runs.setdefault("grid.toml's six only", []).append(front_hv(r, ideal, nadir) / grid_hv)
        for name in ADDED:
            cfg = dict(ten)
            cfg["design"] = {k: v for k, v in ten["design"].items() if k != name}
            r = meha.optimize(cfg, seed=seed, threads=2)
            runs.setdefault(f"{name} fixed", []).append(front_hv(r, ideal, nadir) / grid_hv)
    print(f"budget {budget} evaluations per run; hypervolume / grid front's, median of "
          f"{args.seeds} seeds (min-max):")
    for k, v in runs.items():
        print(f"  {k:32s} {statistics.median(v):.4f}  ({min(v):.4f}-{max(v):.4f})")
    assert first is not None
    p = first.pareto
    print(f"seed 1: {len(p['index'])} designs on the eleven-variable front; added variables "
          "along it (min / max):")
    for name in ADDED:
        v = np.asarray(p[name])
        print(f"  {name:26s} {v.min():.4g} / {v.max():.4g}")
    cols = ["power_density_w_per_m3", "rms_error_deg", "lead_mm", "gear_ratio",
            "input_piston_mm", "output_piston_mm", "shaft_mm", "lever_mm", *ADDED,
            "peak_current_a", "channel_drop_pa"]
    print(",".join(cols))
    for i in range(len(p["index"])):
        print(",".join(f"{p[c][i]:.6g}" for c in cols))
    print("after:", subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip())


if __name__ == "__main__":
    main()
