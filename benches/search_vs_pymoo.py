"""meha's NSGA-II beside the dense grid and beside pymoo's NSGA-II, in one run.

The problem is examples/optimize.toml: grid.toml's six variables, continuous over its bounds,
power density (max) against the worst mode's rms tracking error (min), with the file's
constraints (the bandwidth criterion, the cavitation criterion, peak current <= 3 A; read
back from meha's own summary so both optimisers see the same ones).

* **Grid**: the front of examples/grid.toml (a run directory's pareto.csv, ``--grid DIR``;
  ``--run-grid`` runs ``meha-explore examples/grid.toml --pareto-only`` first, with the
  bandwidth setting below; a directory run with the other setting is refused). Its ideal and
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
  final population (``res.F``), and its wall time. **The same budget**: pymoo's
  ``("n_eval", E)`` stops only after a whole generation (16,000 evaluations for 15,800 at a
  population of 400, the first runs of this script gave it that), so a callback cuts its
  last generation's offspring to what is left, as meha's last batch is; the script checks
  that pymoo made exactly the budget.

**Bandwidth outputs.** Neither the objectives nor the constraints use the two nonlinear
bandwidths (``bandwidth_small_signal_hz``, ``bandwidth_large_signal_hz``: sine-run searches
costing about five times the rest), and ``meha.simulate`` does not compute them, so by default
(``--bandwidth off``) the grid and meha's search run with ``[simulation] bandwidth = false``:
all three do the same work per design (sizing, the gain rule, the linear bandwidth, the
tracking runs) and find the same objectives and feasibility (the gain rule and the linear
bandwidth do not depend on the switch). ``--bandwidth on`` keeps the files' default for the
grid and meha (pymoo's evaluation cannot compute them; its wall time is then not comparable).

Both run with two threads, seed by seed interleaved (so they share the machine's load), and
the medians over the seeds are printed, wall time and CPU time (``time.process_time``: every
thread of this process; for the grid, the child process's user + system time), since the
machine is shared; ``uptime`` is printed before, at every seed and after. Before timing, the
script checks that its pymoo evaluation gives meha's rows bit for bit on a sample.

    .venv/bin/python benches/search_vs_pymoo.py --install            # pip install pymoo==0.6.2
    .venv/bin/python benches/search_vs_pymoo.py --run-grid --grid /tmp/grid --seeds 5 --json out.json
    .venv/bin/python benches/search_vs_pymoo.py --grid /tmp/grid --seeds 8 \
        --population-study 100 200 300 400 600 900   # meha alone: which population for optimize.toml

Not part of the test command (it needs pymoo and takes minutes).
"""

from __future__ import annotations

import argparse
import json
import math
import re
import resource
import statistics
import subprocess
import sys
import tempfile
import threading
import time
import tomllib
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


def read_front(directory: Path, bandwidth: bool) -> np.ndarray:
    import csv

    with (directory / "pareto.csv").open(newline="") as f:
        rows = list(csv.DictReader(f))
    searched = any(r["bandwidth_large_signal_hz"] for r in rows)
    if searched != bandwidth:
        sys.exit(f"{directory}: the grid was run with the nonlinear bandwidths "
                 f"{'on' if searched else 'off'}, this comparison with them "
                 f"{'on' if bandwidth else 'off'} (--run-grid, or --bandwidth)")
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


def config(path: Path, bandwidth: bool) -> dict[str, Any]:
    """The file as a dict, with ``[simulation] bandwidth = false`` unless ``bandwidth``."""
    cfg: dict[str, Any] = tomllib.loads(path.read_text())
    if not bandwidth:
        cfg.setdefault("simulation", {})["bandwidth"] = False
    return cfg


def without_bandwidths(text: str) -> str:
    """A grid file's text with ``[simulation] bandwidth = false``."""
    sim = tomllib.loads(text).get("simulation")
    if sim is None:
        return text + "\n[simulation]\nbandwidth = false\n"
    if "bandwidth" in sim:
        return re.sub(r"(?m)^bandwidth\s*=\s*(true|false)", "bandwidth = false", text, count=1)
    return re.sub(r"(?m)^\[simulation\][^\n]*\n", "\\g<0>bandwidth = false\n", text, count=1)


def meha_run(seed: int, cfg: dict[str, Any], norm: Normalisation, grid_hv: float) -> dict[str, Any]:
    t0, c0 = time.perf_counter(), time.process_time()
    res = meha.optimize(cfg, seed=seed, threads=2)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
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
        "cpu_s": cpu,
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
    from pymoo.core.callback import Callback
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

    class SameBudget(Callback):
        """The last generation cut to what is left of the budget, as meha's is: pymoo's
        ``("n_eval", E)`` only stops after a whole generation (16,000 evaluations for
        15,800 at a population of 400), so its offspring count is lowered before it."""

        def notify(self, algorithm: Any) -> None:
            left = budget - algorithm.evaluator.n_eval
            algorithm.n_offsprings = max(1, min(population, left))

    with ThreadPool(2) as pool:
        problem = Problem(elementwise_runner=StarmapParallelization(pool.starmap))
        t0, c0 = time.perf_counter(), time.process_time()
        res = minimize(problem, NSGA2(pop_size=population), ("n_eval", budget), seed=seed,
                       verbose=False, callback=SameBudget())
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    pop = np.zeros((0, 2))
    if res.F is not None and res.G is not None:
        feas = np.asarray(res.G).reshape(len(res.F), -1).max(axis=1) <= 0
        pop = np.column_stack([-np.asarray(res.F)[feas, 0], np.asarray(res.F)[feas, 1]])
    allf = front_of(np.array(seen).reshape(-1, 2))
    if res.algorithm.evaluator.n_eval != budget:
        sys.exit(f"pymoo made {res.algorithm.evaluator.n_eval} evaluations, not the budget {budget}")
    return {
        "seed": seed,
        "wall_s": wall,
        "cpu_s": cpu,
        "evaluations": int(res.algorithm.evaluator.n_eval),
        "hv": norm.hv(allf),
        "hv_population": norm.hv(front_of(pop)),
        "front_size": len(allf),
    }


BOUNDS: list[tuple[float, float]] = []


def population_study(cfg: dict[str, Any], populations: list[int], seeds: int,
                     norm: Normalisation, grid_hv: float) -> None:
    """meha alone at each population, seeds 1..seeds, the file's budget."""
    med = statistics.median
    for pop in populations:
        c = {**cfg, "search": {**cfg["search"], "population": pop}}
        rs = [meha_run(seed, c, norm, grid_hv) for seed in range(1, seeds + 1)]
        hv = [r["hv"] / grid_hv for r in rs]
        r99 = [r["reach_99"] for r in rs if r["reach_99"] is not None]
        print(f"population {pop}: {sum(h >= 1 for h in hv)} of {seeds} seeds reach the grid "
              f"front's hypervolume; median {med(hv):.4f} ({min(hv):.4f}-{max(hv):.4f}); 99 % "
              f"reached by {len(r99)}, median at {med(r99) if r99 else None} evaluations; "
              f"median CPU {med(r['cpu_s'] for r in rs):.2f} s; per seed "
              + " ".join(f"{h:.4f}" for h in hv), flush=True)
        print("  ", uptime(), flush=True)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--install", action="store_true", help=f"pip install {PYMOO} into this Python and exit")
    ap.add_argument("--grid", type=Path, default=ROOT / "meha-out" / "grid",
                    help="a grid.toml run directory (its pareto.csv)")
    ap.add_argument("--run-grid", action="store_true", help="run examples/grid.toml --pareto-only into --grid first")
    ap.add_argument("--bandwidth", choices=("off", "on"), default="off",
                    help="the nonlinear bandwidth searches for the grid and meha (default off: "
                    "no objective or constraint uses them, and pymoo's evaluation has none)")
    ap.add_argument("--seeds", type=int, default=5)
    ap.add_argument("--pymoo-seeds", type=int, default=None, help="default: --seeds")
    ap.add_argument("--pymoo-population", type=int, nargs="*", default=None,
                    help="pymoo population sizes to run (default: meha's, and pymoo's own default 100)")
    ap.add_argument("--population-study", type=int, nargs="+", default=None, metavar="P",
                    help="instead of the comparison: meha alone at each population P over seeds "
                    "1..--seeds at the file's budget (how often it reaches the grid front)")
    ap.add_argument("--json", type=Path, default=None, help="write every figure here")
    args = ap.parse_args()
    if args.install:
        subprocess.run([sys.executable, "-m", "pip", "install", PYMOO], check=True)
        return
    import pymoo

    if pymoo.__version__ != "0.6.2":
        sys.exit(f"pymoo {pymoo.__version__} found; this comparison is for 0.6.2 (--install)")
    bandwidth = args.bandwidth == "on"
    print("before:", uptime(), flush=True)
    print(f"nonlinear bandwidth searches (grid and meha): {args.bandwidth}")
    grid_cpu = None
    if args.run_grid:
        cli = ROOT / "target" / "release" / "meha-explore"
        text = GRID.read_text()
        if not bandwidth:
            text = without_bandwidths(text)
        with tempfile.TemporaryDirectory() as tmp:
            grid_file = Path(tmp) / "grid.toml"
            grid_file.write_text(text)
            r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
            subprocess.run([cli, grid_file, "--pareto-only", "--out", args.grid, "--force",
                            "--threads", "2", "-q"], check=True)
            r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
        grid_cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
        print("grid run done:", uptime(), flush=True)
    grid_front = read_front(args.grid, bandwidth)
    grid_summary = json.loads((args.grid / "summary.json").read_text())
    norm = Normalisation(grid_front)
    grid_hv = norm.hv(grid_front)
    print(f"grid front: {len(grid_front)} designs, {grid_summary['simulated']} simulated, "
          f"hypervolume {grid_hv:.5f} (ideal {norm.ideal}, nadir {norm.nadir}, reference 1.1); "
          f"wall {grid_summary['run']['wall_time_s']:.1f} s"
          + (f", CPU {grid_cpu:.1f} s" if grid_cpu is not None else ""))

    cfg = config(OPTIMIZE, bandwidth)
    if args.population_study:
        population_study(cfg, args.population_study, args.seeds, norm, grid_hv)
        print("after:", uptime())
        return
    first = meha_run(1, cfg, norm, grid_hv)
    s = first["summary"]
    names = [v["name"].split(".", 1)[1] for v in s["search"]["variables"]]
    BOUNDS.extend((v["min"], v["max"]) for v in s["search"]["variables"])
    budget, population = s["search"]["evaluations"], s["search"]["population"]
    if s["constraints"] != grid_summary["constraints"] or s["objectives"] != grid_summary["objectives"]:
        sys.exit("optimize.toml and the grid run judge designs differently")
    ev = Evaluator(names, s["constraints"])
    checked = check_evaluator(ev, meha.optimize(cfg, seed=1, threads=2, evaluations=population,
                                                 population=population).designs)
    print(f"pymoo's evaluation reproduces meha's rows on {checked} designs; budget {budget} "
          f"evaluations ({100 * budget / grid_summary['simulated']:.2f} % of the grid's simulated)")

    pops = args.pymoo_population or sorted({population, 100}, reverse=True)
    ours: list[dict[str, Any]] = [first]
    theirs: dict[int, list[dict[str, Any]]] = {p: [] for p in pops}
    n_pymoo = args.pymoo_seeds or args.seeds
    for seed in range(1, max(args.seeds, n_pymoo) + 1):
        if 1 < seed <= args.seeds:
            ours.append(meha_run(seed, cfg, norm, grid_hv))
        line = f"seed {seed}:"
        if seed <= args.seeds:
            m = ours[-1]
            line += (f" meha hv {m['hv'] / grid_hv:.4f} of the grid's, {m['wall_s']:.2f} s "
                     f"(CPU {m['cpu_s']:.2f} s), 99 % at {m['reach_99']}, 100 % at "
                     f"{m['reach_100']}")
        for pop in pops:
            if seed <= n_pymoo:
                p = pymoo_run(seed, ev, budget, pop, norm)
                theirs[pop].append(p)
                line += (f" | pymoo({pop}) hv {p['hv'] / grid_hv:.4f} (population "
                         f"{p['hv_population'] / grid_hv:.4f}), {p['wall_s']:.2f} s "
                         f"(CPU {p['cpu_s']:.2f} s)")
        print(line, flush=True)
        print("  ", uptime(), flush=True)
    med = statistics.median

    def reach(k: str) -> str:
        """The median over the seeds, a seed that never reaches it counted as infinite."""
        v = [r[k] for r in ours]
        m = med(math.inf if x is None else x for x in v)
        per_seed = ", ".join("never" if x is None else str(x) for x in v)
        return (f"{m:g}" if m != math.inf else "not reached by the median seed") + (
            f" (per seed {per_seed})")

    print("after:", uptime())
    wall = med(r["wall_s"] for r in ours)
    cpu = med(r["cpu_s"] for r in ours)
    print(f"meha (population {population}): median hypervolume "
          f"{med(r['hv'] for r in ours) / grid_hv:.4f} of the grid front's "
          f"({min(r['hv'] for r in ours) / grid_hv:.4f}-{max(r['hv'] for r in ours) / grid_hv:.4f}), "
          f"median wall {wall:.2f} s, CPU {cpu:.2f} s, evaluations to 99 %: {reach('reach_99')}, "
          f"to 100 %: {reach('reach_100')}")
    for pop, rs in theirs.items():
        hv = [r["hv"] / grid_hv for r in rs]
        print(f"pymoo (population {pop}): median hypervolume {med(hv):.4f} ({min(hv):.4f}-"
              f"{max(hv):.4f}, all evaluations), {med(r['hv_population'] for r in rs) / grid_hv:.4f} "
              f"(final population), median wall {med(r['wall_s'] for r in rs):.2f} s, CPU "
              f"{med(r['cpu_s'] for r in rs):.2f} s; pymoo / meha: wall "
              f"{med(r['wall_s'] for r in rs) / wall:.1f}x, CPU {med(r['cpu_s'] for r in rs) / cpu:.1f}x")
    if args.json:
        for r in ours:
            r.pop("summary")
        args.json.write_text(json.dumps({"grid_hv": grid_hv, "ideal": norm.ideal, "nadir": norm.nadir,
                                         "bandwidth": args.bandwidth, "grid_cpu_s": grid_cpu,
                                         "grid_wall_s": grid_summary["run"]["wall_time_s"],
                                         "meha": ours, "pymoo": {str(k): v for k, v in theirs.items()}},
                                        indent=1) + "\n")


if __name__ == "__main__":
    main()
