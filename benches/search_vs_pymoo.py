"""meha's NSGA-II beside the dense grid and beside pymoo's NSGA-II, in one run.

The problem is examples/optimize.toml: grid.toml's six variables, continuous over its bounds,
power density (max) against the worst mode's rms tracking error (min), with the file's
constraints (the bandwidth criterion, the cavitation criterion, peak current <= 3 A; read
back from meha's own summary so both optimisers see the same ones).

* **Grid**: the front of examples/grid.toml (a run directory's pareto.csv, ``--grid DIR``;
  ``--run-grid`` runs ``meha-explore examples/grid.toml --pareto-only`` first). Its ideal and
  nadir fix the **one normalisation** every hypervolume here is measured in (``meha.hypervolume``,
  reference 1.1 in each normalised objective).
* **meha**: ``meha.optimize`` (every generation one batch through the explorer's lanes), the
  front of all evaluations (what ``pareto.csv`` holds); per seed the hypervolume, the
  evaluations at which the front of the evaluations so far first reaches 99 % and 100 % of
  the grid front's, and the wall time.
* **pymoo 0.6.2** NSGA-II (its defaults: random start, SBX η 15, PM η 20) over the same
  variables and budget, each design evaluated with ``meha.size`` + ``meha.simulate`` per mode
  (the explorer's run; the GIL is released) on a two-thread pool
  (``StarmapParallelization(ThreadPool(2).starmap)``); constraint violations are the relative
  excesses over each bound. The hypervolume of the front of all its evaluations and of its
  final population (``res.F``), and its wall time.

Both run with two threads, seed by seed interleaved (so they share the machine's load), and
the medians over the seeds are printed; ``uptime`` is printed before and after. Before timing,
the script checks that its pymoo evaluation gives meha's rows bit for bit on a sample.

    .venv/bin/python benches/search_vs_pymoo.py --install            # pip install pymoo==0.6.2
    .venv/bin/python benches/search_vs_pymoo.py --grid meha-out/grid --seeds 5 --json out.json

Not part of the test command (it needs pymoo and takes minutes).
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import threading
import time
from multiprocessing.pool import ThreadPool
from pathlib import Path
from typing import Any

import numpy as np

import meha

ROOT = Path(__file__).resolve().parents[1]
OPTIMIZE = ROOT / "examples" / "optimize.toml"
GRID = ROOT / "examples" / "grid.toml"
MODES = ("active-active", "active-damped")
PYMOO = "pymoo==0.6.2"


def uptime() -> str:
    return subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()


def read_front(directory: Path) -> np.ndarray:
    import csv

    with (directory / "pareto.csv").open(newline="") as f:
        rows = list(csv.DictReader(f))
    return np.array(
        [[float(r["power_density_w_per_m3"]), float(r["rms_error_deg"])] for r in rows]
    )


class Normalisation:
    """The grid front's ideal and nadir; every hypervolume in this script is in it."""

    def __init__(self, grid_front: np.ndarray) -> None:
        self.ideal = [float(grid_front[:, 0].max()), float(grid_front[:, 1].min())]
        self.nadir = [float(grid_front[:, 0].min()), float(grid_front[:, 1].max())]

    def hv(self, points: np.ndarray) -> float:
        if len(points) == 0:
            return 0.0
        return meha.hypervolume(points, [True, False], self.ideal, self.nadir)


def front_of(points: np.ndarray) -> np.ndarray:
    if len(points) == 0:
        return points.reshape(0, 2)
    return points[meha.pareto_front(points, [True, False])]


def meha_run(seed: int, norm: Normalisation, grid_hv: float) -> dict[str, Any]:
    t0 = time.perf_counter()
    res = meha.optimize(OPTIMIZE, seed=seed, threads=2)
    wall = time.perf_counter() - t0
    d = res.designs
    ok = np.asarray(d["status"]) == "ok"
    pts = np.column_stack([d["power_density_w_per_m3"], d["rms_error_deg"]])
    gen = np.asarray(d["generation"])
    # The front of the evaluations so far, generation by generation.
    front = np.zeros((0, 2))
    reach: dict[str, int | None] = {"99": None, "100": None}
    for g in range(int(gen.max()) + 1):
        new = pts[ok & (gen == g)]
        front = front_of(np.vstack([front, new]))
        h = norm.hv(front)
        evals = int(np.count_nonzero(gen <= g))
        for k, f in (("99", 0.99), ("100", 1.0)):
            if reach[k] is None and h >= f * grid_hv:
                reach[k] = evals
    return {
        "seed": seed,
        "wall_s": wall,
        "evaluations": len(gen),
        "hv": norm.hv(front_of(pts[ok])),
        "front_size": len(res.pareto["index"]),
        "reach_99": reach["99"],
        "reach_100": reach["100"],
        "summary": res.summary,
    }


class Evaluator:
    """One design through meha's Python API, as the explorer judges it."""

    def __init__(self, names: list[str], constraints: list[dict[str, Any]]) -> None:
        self.names = names
        self.constraints = constraints

    @staticmethod
    def _excess(v: float | None, lo: float | None, hi: float | None) -> float:
        if v is None or not np.isfinite(v):
            return 1.0
        e = 0.0
        if hi is not None and v > hi:
            e += (v - hi) / abs(hi) if hi != 0 else v - hi
        if lo is not None and v < lo:
            e += (lo - v) / abs(lo) if lo != 0 else lo - v
        return e

    def __call__(self, x: np.ndarray) -> tuple[float | None, float | None, float]:
        """(power density, worst rms) or Nones, and the violation (0 = feasible)."""
        d = meha.Design.prototype().replace(**dict(zip(self.names, map(float, x))))
        s = meha.size(d)
        if not s["feasible"]:
            v = sum(self._excess(x["value"], x["limit"] if x["bound"] == "min" else None,
                                 x["limit"] if x["bound"] == "max" else None)
                    for x in s["violations"])
            return None, None, 2.0 + v
        viol = 0.0
        for c in self.constraints:
            if c["output"] in s:
                viol += self._excess(s[c["output"]], c["min"], c["max"])
        if viol > 0:
            return None, None, 1.0 + viol
        metrics = []
        for mode in MODES:
            try:
                metrics.append(meha.simulate(d, mode=mode, trace=False).metrics)
            except meha.SimulationError:
                return None, None, 3.5
        for c in self.constraints:
            if c["output"] not in s:
                for m in metrics:
                    viol += self._excess(m.get(c["output"]), c["min"], c["max"])
        rms = max(m["rms_error_deg"] for m in metrics)
        return s["power_density_w_per_m3"], rms, viol


def check_evaluator(ev: Evaluator, summary_rows: dict[str, np.ndarray]) -> int:
    """Our pymoo evaluation gives meha's rows bit for bit (objectives and feasibility)."""
    n = 0
    status = np.asarray(summary_rows["status"])
    for i in range(0, len(status), max(1, len(status) // 40)):
        x = np.array([summary_rows[k][i] for k in ev.names])
        pd, rms, viol = ev(x)
        if status[i] == "ok":
            assert viol == 0 and pd == summary_rows["power_density_w_per_m3"][i], i
            assert rms == summary_rows["rms_error_deg"][i], i
        else:
            assert viol > 0, (i, status[i])
        n += 1
    return n


def pymoo_run(seed: int, ev: Evaluator, budget: int, population: int,
              norm: Normalisation) -> dict[str, Any]:
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.core.problem import ElementwiseProblem
    from pymoo.optimize import minimize
    from pymoo.parallelization.starmap import StarmapParallelization

    lock = threading.Lock()
    seen: list[tuple[float, float]] = []

    class Problem(ElementwiseProblem):
        def __init__(self, **kw: Any) -> None:
            lo = [b[0] for b in BOUNDS]
            hi = [b[1] for b in BOUNDS]
            super().__init__(n_var=len(lo), n_obj=2, n_ieq_constr=1, xl=lo, xu=hi, **kw)

        def _evaluate(self, x: np.ndarray, out: dict[str, Any], *a: Any, **k: Any) -> None:
            pd, rms, viol = ev(x)
            if pd is None or rms is None:
                out["F"] = [0.0, 1e3]
            else:
                out["F"] = [-pd, rms]
                if viol == 0:
                    with lock:
                        seen.append((pd, rms))
            out["G"] = [viol if viol > 0 else -1.0]

    with ThreadPool(2) as pool:
        problem = Problem(elementwise_runner=StarmapParallelization(pool.starmap))
        t0 = time.perf_counter()
        res = minimize(problem, NSGA2(pop_size=population), ("n_eval", budget), seed=seed,
                       verbose=False)
        wall = time.perf_counter() - t0
    pop = np.zeros((0, 2))
    if res.F is not None and res.G is not None:
        feas = np.asarray(res.G).reshape(len(res.F), -1).max(axis=1) <= 0
        pop = np.column_stack([-np.asarray(res.F)[feas, 0], np.asarray(res.F)[feas, 1]])
    allf = front_of(np.array(seen).reshape(-1, 2))
    return {
        "seed": seed,
        "wall_s": wall,
        "evaluations": int(res.algorithm.evaluator.n_eval),
        "hv": norm.hv(allf),
        "hv_population": norm.hv(front_of(pop)),
        "front_size": len(allf),
    }


BOUNDS: list[tuple[float, float]] = []


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--install", action="store_true", help=f"pip install {PYMOO} into this Python and exit")
    ap.add_argument("--grid", type=Path, default=ROOT / "meha-out" / "grid",
                    help="a grid.toml run directory (its pareto.csv)")
    ap.add_argument("--run-grid", action="store_true", help="run examples/grid.toml --pareto-only into --grid first")
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--pymoo-seeds", type=int, default=None, help="default: --seeds")
    ap.add_argument("--pymoo-population", type=int, nargs="*", default=None,
                    help="pymoo population sizes to run (default: meha's, and pymoo's own default 100)")
    ap.add_argument("--json", type=Path, default=None, help="write every figure here")
    args = ap.parse_args()
    if args.install:
        subprocess.run([sys.executable, "-m", "pip", "install", PYMOO], check=True)
        return
    import pymoo

    if pymoo.__version__ != "0.6.2":
        sys.exit(f"pymoo {pymoo.__version__} found; this comparison is for 0.6.2 (--install)")
    print("before:", uptime(), flush=True)
    if args.run_grid:
        cli = ROOT / "target" / "release" / "meha-explore"
        subprocess.run([cli, GRID, "--pareto-only", "--out", args.grid, "--force", "--threads", "2",
                        "-q"], check=True)
    grid_front = read_front(args.grid)
    grid_summary = json.loads((args.grid / "summary.json").read_text())
    norm = Normalisation(grid_front)
    grid_hv = norm.hv(grid_front)
    print(f"grid front: {len(grid_front)} designs, {grid_summary['simulated']} simulated, "
          f"hypervolume {grid_hv:.5f} (ideal {norm.ideal}, nadir {norm.nadir}, reference 1.1)")

    first = meha_run(1, norm, grid_hv)
    s = first["summary"]
    names = [v["name"].split(".", 1)[1] for v in s["search"]["variables"]]
    BOUNDS.extend((v["min"], v["max"]) for v in s["search"]["variables"])
    budget, population = s["search"]["evaluations"], s["search"]["population"]
    if s["constraints"] != grid_summary["constraints"] or s["objectives"] != grid_summary["objectives"]:
        sys.exit("optimize.toml and the grid run judge designs differently")
    ev = Evaluator(names, s["constraints"])
    checked = check_evaluator(ev, meha.optimize(OPTIMIZE, seed=1, threads=2, evaluations=population,
                                                 population=population).designs)
    print(f"pymoo's evaluation reproduces meha's rows on {checked} designs; budget {budget} "
          f"evaluations ({100 * budget / grid_summary['simulated']:.2f} % of the grid's simulated)")

    pops = args.pymoo_population or sorted({population, 100}, reverse=True)
    ours: list[dict[str, Any]] = [first]
    theirs: dict[int, list[dict[str, Any]]] = {p: [] for p in pops}
    n_pymoo = args.pymoo_seeds or args.seeds
    for seed in range(1, max(args.seeds, n_pymoo) + 1):
        if 1 < seed <= args.seeds:
            ours.append(meha_run(seed, norm, grid_hv))
        line = f"seed {seed}:"
        if seed <= args.seeds:
            m = ours[-1]
            line += (f" meha hv {m['hv'] / grid_hv:.4f} of the grid's, {m['wall_s']:.2f} s, "
                     f"99 % at {m['reach_99']}, 100 % at {m['reach_100']}")
        for pop in pops:
            if seed <= n_pymoo:
                p = pymoo_run(seed, ev, budget, pop, norm)
                theirs[pop].append(p)
                line += (f" | pymoo({pop}) hv {p['hv'] / grid_hv:.4f} (population "
                         f"{p['hv_population'] / grid_hv:.4f}), {p['wall_s']:.2f} s")
        print(line, flush=True)
    med = statistics.median

    def reach(k: str) -> str:
        v = [r[k] for r in ours]
        return str(med(v)) if all(x is not None for x in v) else f"{v} (None: not reached)"

    print("after:", uptime())
    print(f"meha (population {population}): median hypervolume "
          f"{med(r['hv'] for r in ours) / grid_hv:.4f} of the grid front's, median wall "
          f"{med(r['wall_s'] for r in ours):.2f} s, evaluations to 99 %: {reach('reach_99')}, "
          f"to 100 %: {reach('reach_100')}")
    for pop, rs in theirs.items():
        print(f"pymoo (population {pop}): median hypervolume {med(r['hv'] for r in rs) / grid_hv:.4f} "
              f"(all evaluations), {med(r['hv_population'] for r in rs) / grid_hv:.4f} (final "
              f"population), median wall {med(r['wall_s'] for r in rs):.2f} s; wall-time ratio "
              f"pymoo / meha {med(r['wall_s'] for r in rs) / med(r['wall_s'] for r in ours):.1f}x")
    if args.json:
        for r in ours:
            r.pop("summary")
        args.json.write_text(json.dumps({"grid_hv": grid_hv, "ideal": norm.ideal, "nadir": norm.nadir,
                                         "meha": ours, "pymoo": {str(k): v for k, v in theirs.items()}},
                                        indent=1) + "\n")


if __name__ == "__main__":
    main()
