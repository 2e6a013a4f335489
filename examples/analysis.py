"""Sweep the lever length around the thesis prototype and plot the trade-off it controls:
power density (sizing) against 3 Hz tracking error (closed-loop simulation).

    python examples/analysis.py [--out meha-out/analysis.png] [--points 29]

Needs the `meha` package (see docs/PYTHON.md) and matplotlib. The lever length l_l enters
the reduction ratio N (eq. 3-2) and the envelope: the plot shows how power density and the
worst-mode tracking error trade off as it changes, and which lengths violate a sizing limit
(shaded). Everything else is the prototype's.
"""

from __future__ import annotations

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")  # no display needed
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import meha  # noqa: E402

MODES = ("active-active", "active-damped")


def sweep(levers_mm: np.ndarray) -> dict[str, np.ndarray]:
    """Power density, feasibility and worst-mode RMS tracking error per lever length."""
    sizing = meha.size_many({"lever_mm": levers_mm})
    rms = np.full(len(levers_mm), np.nan)
    proto = meha.Design.prototype()
    for i, lever in enumerate(levers_mm):
        design = proto.replace(lever_mm=float(lever))
        worst = -np.inf
        try:
            for mode in MODES:
                rms_mode = meha.simulate(design, "sine", mode=mode, trace=False).metrics[
                    "rms_error_deg"
                ]
                if rms_mode is not None:
                    worst = max(worst, rms_mode)
        except meha.MehaError as e:  # a geometry the plant cannot run: leave NaN
            print(f"lever {lever:.2f} mm: {e}")
            continue
        rms[i] = worst
    return {
        "lever_mm": levers_mm,
        "power_density_w_per_m3": sizing["power_density_w_per_m3"],
        "feasible": sizing["feasible"],
        "rms_error_deg": rms,
    }


def plot(data: dict[str, np.ndarray], out: Path) -> None:
    lever = data["lever_mm"]
    feasible = data["feasible"]
    proto = meha.Design.prototype().lever_mm
    fig, ax1 = plt.subplots(figsize=(7.5, 4.5), layout="constrained")
    ax1.plot(lever, data["power_density_w_per_m3"] / 1e3, color="tab:blue", label="power density")
    ax1.set_xlabel("lever length l_l (mm)")
    ax1.set_ylabel("power density (kW/m³)", color="tab:blue")
    ax2 = ax1.twinx()
    ax2.plot(lever, data["rms_error_deg"], color="tab:red", label="RMS tracking error")
    ax2.set_ylabel("RMS tracking error at ±20°/3 Hz, worst mode (deg)", color="tab:red")
    for x, ok in zip(lever, feasible):
        if not ok:
            ax1.axvspan(x - 0.5 * np.diff(lever).min(), x + 0.5 * np.diff(lever).min(),
                        color="0.9", zorder=0, linewidth=0)
    ax1.axvline(proto, color="0.3", linestyle="--", linewidth=1)
    ax1.annotate("prototype", (proto, ax1.get_ylim()[1]), ha="left", va="top",
                 xytext=(3, -3), textcoords="offset points")
    ax1.set_title("MEHA lever-length sweep (grey: a sizing limit violated)")
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=120)
    plt.close(fig)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", type=Path, default=Path("meha-out/analysis.png"))
    ap.add_argument("--points", type=int, default=29)
    ap.add_argument("--min-mm", type=float, default=16.0)
    ap.add_argument("--max-mm", type=float, default=30.0)
    args = ap.parse_args()
    levers = np.linspace(args.min_mm, args.max_mm, args.points)
    data = sweep(levers)
    plot(data, args.out)
    best = np.nanargmin(np.where(data["feasible"], data["rms_error_deg"], np.nan))
    print(f"wrote {args.out}; best feasible tracking at lever {levers[best]:.2f} mm "
          f"({data['rms_error_deg'][best]:.3f} deg RMS, "
          f"{data['power_density_w_per_m3'][best] / 1e3:.1f} kW/m³)")


if __name__ == "__main__":
    main()
