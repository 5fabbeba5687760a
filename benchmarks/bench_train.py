"""Wall time of train runs on one core: the 100-vehicle benchmark, and the cost of detailed couplings.

Usage::

    python benchmarks/bench_train.py [--set KEY=VALUE ...]          # freight_100_benchmark (lumped)
    python benchmarks/bench_train.py detailed --horizon 0.2         # one detailed coupling vs rig + lumped
    python benchmarks/bench_train.py scaling --horizon 0.05 --out DIR   # cars and detailed couplings: table, plot
    python benchmarks/bench_train.py scaling --horizon 60 --wagons 2 50 --detailed --out DIR   # a subset

``detailed`` runs freight_start_detailed (1 locomotive + 50 wagons, the coupling behind the
locomotive detailed, with its case's own step and friction, as the rig runs it) over a hard start (full notch from t = 0, so the slack runs out inside
short horizons), the rig case of that coupling (freight_detailed at 5 Hz and at 0.5 Hz) over
the same simulated time, and the all-lumped train over the same time; it prints the ratio
train / (rig + lumped train) (target: <= 1.2).  ``scaling`` varies the number of
wagons (one detailed coupling) and the number of detailed couplings (10 wagons), with the train file's
settings of its detailed coupling (its case_overrides: step 1e-4 s since 2026-12-22).  Every line
carries the machine's load average: the machine may be shared, say so next to the numbers.
"""

from __future__ import annotations

import argparse
import json
import os
import time
from pathlib import Path


def _hard_start(wagons: int, horizon_s: float, detailed_positions=(1,), as_the_rig: bool = False) -> dict:
    """Overrides of freight_start_detailed for a hard start; ``as_the_rig``: the detailed coupling with its case's
    own settings (step 2.5e-5 s, the paper's friction regularization), not the train file's case_overrides."""
    over = {"consist": [{"type": "loco"}, {"type": "wagon", "count": wagons}], "couplings.count": wagons,
            "couplings.positions": {p: "aar_e_detailed" for p in detailed_positions},
            "notch_schedule": [{"time_s": 0.0, "notch": 8}], "solver.end_time_s": horizon_s,
            # Exudyn's modified Newton as in the tables of docs/trains.md (the train file's 2 is for its slow start-up)
            "solver.modified_newton_iterations": 8,
            # lumped only: the train's own 0.02 s step, sampled at it
            "solver.output_sample_s": min(0.01, horizon_s / 10) if detailed_positions else 0.02}
    if as_the_rig:
        over["coupling_types.aar_e_detailed.case_overrides"] = {}
    return over


def time_train(name: str, overrides) -> dict:
    """Build and solve a train; wall times of both, and the size of the system."""
    from exudyn_coupler.model.run import run_model
    from exudyn_coupler.model.train import build_train
    from exudyn_coupler.train.schema import TrainConfig

    t0 = time.perf_counter()
    built = build_train(TrainConfig.load(name, overrides))
    t1 = time.perf_counter()
    r = run_model(built)
    return {"train": name, "vehicles": r.meta["vehicles_count"], "detailed": len(built.detailed),
            "simulated_s": r.meta["end_time_s"], "step_s": r.meta["step_s"], "ode2": built.system.mbs.systemData.ODE2Size(),
            "build_s": round(t1 - t0, 3), "solve_s": round(r.meta["wall_time_s"], 3), "status": r.meta["status"],
            "load_average": os.getloadavg()[0]}


def time_rig(case: str, horizon_s: float, frequency_hz: float) -> dict:
    """Solve the rig case for ``horizon_s`` of its sine excitation at ``frequency_hz``."""
    from exudyn_coupler.config.schema import CaseConfig
    from exudyn_coupler.model.rig import build_rig
    from exudyn_coupler.model.run import run_model

    cfg = CaseConfig.load(case, [f"excitation.frequency_hz={frequency_hz}", f"excitation.cycles={horizon_s * frequency_hz}"])
    r = run_model(build_rig(cfg))
    return {"case": case, "frequency_hz": frequency_hz, "simulated_s": horizon_s, "solve_s": round(r.meta["wall_time_s"], 3),
            "status": r.meta["status"], "load_average": os.getloadavg()[0]}


def detailed_cost(horizon_s: float) -> dict:
    """One detailed coupling behind the locomotive against its rig case plus the lumped train."""
    # like with like: the train's detailed coupling as the rig case runs it
    train = time_train("freight_start_detailed", _hard_start(50, horizon_s, as_the_rig=True))
    lumped = time_train("freight_start_detailed", _hard_start(50, horizon_s, ()))
    rigs = {f: time_rig("freight_detailed", horizon_s, f) for f in (5.0, 0.5)}
    return {"train": train, "lumped_train": lumped, "rig": rigs,
            "ratio_to_rig_5Hz_plus_lumped": round(train["solve_s"] / (rigs[5.0]["solve_s"] + lumped["solve_s"]), 3),
            "ratio_to_rig_0.5Hz_plus_lumped": round(train["solve_s"] / (rigs[0.5]["solve_s"] + lumped["solve_s"]), 3)}


def scaling(horizon_s: float, wagons=(2, 10, 25, 50, 100), detailed=(1, 2, 4, 8)) -> list[dict]:
    """Solve time against the number of wagons (one detailed coupling) and of detailed couplings (10 wagons)."""
    rows = [dict(time_train("freight_start_detailed", _hard_start(n, horizon_s)), series="wagons") for n in wagons]
    for k in detailed:
        rows.append(dict(time_train("freight_start_detailed", _hard_start(10, horizon_s, range(1, k + 1))), series="detailed"))
    return rows


def table(rows: list[dict]) -> str:
    """Markdown table of scaling rows."""
    head = "| series | vehicles | detailed | ODE2 coordinates | solve [s] | per simulated s [s] | load |\n|---|---|---|---|---|---|---|"
    lines = [f"| {r['series']} | {r['vehicles']} | {r['detailed']} | {r['ode2']} | {r['solve_s']:.2f} | "
             f"{r['solve_s'] / r['simulated_s']:.1f} | {r['load_average']:.1f} |" for r in rows]
    return "\n".join([head, *lines])


def plot(rows: list[dict], path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(9, 3.5))
    for ax, series, key, label in ((axes[0], "wagons", "vehicles", "vehicles (one detailed coupling)"),
                                   (axes[1], "detailed", "detailed", "detailed couplings (11 vehicles)")):
        sel = [r for r in rows if r["series"] == series]
        ax.plot([r[key] for r in sel], [r["solve_s"] / r["simulated_s"] for r in sel], "o-")
        ax.set(xlabel=label, ylabel="wall s per simulated s", ylim=(0, None))
        ax.grid(alpha=0.3)
    fig.suptitle("train with detailed couplings: cost growth (one core)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def main() -> None:  # pragma: no cover - script
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("mode", nargs="?", default="benchmark", choices=("benchmark", "detailed", "scaling"))
    ap.add_argument("--train", default="freight_100_benchmark")
    ap.add_argument("--set", dest="overrides", action="append", default=[])
    ap.add_argument("--horizon", type=float, default=0.2, help="simulated time of the detailed runs [s]")
    ap.add_argument("--out", default=None, help="scaling: directory for scaling.md, scaling.json, scaling.png")
    ap.add_argument("--wagons", type=int, nargs="*", default=[2, 10, 25, 50, 100],
                    help="scaling: wagon counts of the series with one detailed coupling ([] : none)")
    ap.add_argument("--detailed", type=int, nargs="*", default=[1, 2, 4, 8],
                    help="scaling: detailed coupling counts of the series with 10 wagons ([] : none)")
    a = ap.parse_args()
    if a.mode == "benchmark":
        out = time_train(a.train, a.overrides)
        out.update(load_average_after=os.getloadavg(), cpus=os.cpu_count())
        print(json.dumps(out))
    elif a.mode == "detailed":
        print(json.dumps(detailed_cost(a.horizon), indent=1))
    else:
        rows = scaling(a.horizon, a.wagons, a.detailed)
        print(table(rows))
        if a.out:
            d = Path(a.out)
            d.mkdir(parents=True, exist_ok=True)
            (d / "scaling.md").write_text(table(rows) + "\n")
            (d / "scaling.json").write_text(json.dumps(rows, indent=1))
            plot(rows, d / "scaling.png")


if __name__ == "__main__":  # pragma: no cover
    main()
