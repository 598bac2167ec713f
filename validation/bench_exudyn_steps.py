#!/usr/bin/env python3
"""Exudyn's step chosen by accuracy (issue 20): the ``exudyn`` engine (symbolic user
functions, generalized-alpha) at each step of :data:`STEPS` against a fine RK4
reference, and ``railmbs simulate --engine exudyn`` of the bench case end to end at
the default step.

::

    python3 validation/bench_exudyn_steps.py [--duration 2] [--json out.json]

Case: the loaded gondola at 20 m/s on ORE B176 low (validation/bench.py's case),
``--duration`` simulated (default 2 s, the bench's dt-check window: the run starts from
the static equilibrium, so its first seconds hold the largest transients), output
every 1 ms (2 ms for the 2 ms step; the references are compared at its output times).
References:

* ``equations-rk4``: the fine RK4 reference of bench.py, the hand-derived equations at
  2.5e-5 s: Exudyn's step error plus the difference of the two formulations, whose
  floor (worst 2.2e-2 on ws1.x over 2 s, the same at every step from 1e-4 to 1e-3 s;
  7e-2 over the bench's 10 s) no Exudyn step can pass below;
* ``exudyn-ga-fine``: Exudyn's generalized-alpha at :data:`EXUDYN_REFERENCE_DT` on the
  same Exudyn model, the same formulation: the error of the step alone, the
  criterion of the default (worst relative RMS <= :data:`WORST`).

Exudyn's own RK44 is no reference: at 5e-5 s over these 2 s it differed from both by
order one (worst 40.7 on ws1.x against the equations' RK4, 1.15 on ws2.y against its
generalized-alpha at 1e-3 s), at its default 1e-4 s worst 113 on ws3.x, median 0.20
(2.97 worst against itself at 5e-5 s): the longitudinal and lateral motions wander
(ws1.x 13 mm against 0.3 mm), the vertical ones agree. Measured 2026-12-21 before the
cause was found: Exudyn's explicit solver moves the locked coordinates inside a step
(a track node's locked x, 1 kg, under the creep damper f11/V: an eigenvalue of
-5.2e5 1/s) and zeroes them only at its end; every locked coordinate now carries a
phantom mass (railmbs.engines.exudyn.locks.LOCKED_MASS), and RK44 at 1e-4 s agrees
with the equations as generalized-alpha does (0.5 s over ORE B176 low: worst 0.056
against 184 before). The figures above are those of the former translation.

Relative RMS as in bench.py (:func:`bench.agreement`: the dynamic part of each of the
72 free coordinates, :func:`railmbs.analysis.crosscheck.compare`). Every run is a fresh
process; wall and CPU times state the load.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "validation"))

import bench  # noqa: E402

STEPS = (2e-3, 1e-3, 5e-4, 2e-4, 1e-4)
"""s: Exudyn generalized-alpha steps measured."""
EXUDYN_REFERENCE_DT = 5e-5
"""s: Exudyn generalized-alpha reference step (second order: its error is ~1/100 of the
step 5e-4 s's)."""
WORST = 1e-2
"""Worst relative RMS the default step must meet against the same-formulation reference."""


def _run(spec: dict) -> dict:
    spec = dict(spec, symbolic=True, output_interval=max(1e-3, spec["dt"]))
    return bench.run_worker(spec)


def _agreement(ref_path: str, other_path: str) -> dict:
    """:func:`bench.agreement` at the other run's output times (the reference's rows at
    those times)."""
    import numpy as np

    import railmbs
    from railmbs.analysis.crosscheck import compare
    ref, other = bench.load_saved(ref_path), bench.load_saved(other_path)
    rows = np.searchsorted(ref.time, other.time - 1e-9)
    ref.time, ref.coordinates = ref.time[rows], ref.coordinates[rows]
    free = {b.name: b.free for b in railmbs.load(bench.VEHICLE).bodies}
    out = compare(ref, other, free=free)
    worst = max(out, key=lambda r: r.relative)
    return {"worst_relative_rms": worst.relative, "worst_at": f"{worst.body}.{worst.coordinate}",
            "median_relative_rms": statistics.median(r.relative for r in out),
            "coordinates": len(out)}


def study(duration: float, tmp: str) -> dict:
    """Every step of :data:`STEPS` against both references (see the module docstring)."""
    out: dict = {"duration_s": duration, "load_average_at_start": list(os.getloadavg())}
    ref_exu = os.path.join(tmp, "exudyn_ga_fine.npz")
    ref_eq = os.path.join(tmp, "equations_rk4.npz")
    r = _run({"case": "exudyn-ga-reference", "engine": "exudyn", "solver": "generalized-alpha",
              "duration": duration, "dt": EXUDYN_REFERENCE_DT, "save": ref_exu})
    out["exudyn_reference"] = {"solver": "generalized-alpha", "dt_s": EXUDYN_REFERENCE_DT,
                               **({"error": r["error"]} if "error" in r else
                                  {"wall_s": r["wall_s"]})}
    print(f"  Exudyn generalized-alpha reference at {EXUDYN_REFERENCE_DT:g} s: "
          f"{r.get('wall_s', r.get('error'))}", flush=True)
    r = _run({"case": "equations-rk4-reference", "engine": "equations", "solver": "rk4",
              "duration": duration, "dt": bench.REFERENCE_DT, "save": ref_eq})
    out["equations_reference"] = {"solver": "rk4", "dt_s": bench.REFERENCE_DT,
                                  **({"error": r["error"]} if "error" in r else
                                     {"wall_s": r["wall_s"]})}
    rows = []
    for dt in STEPS:
        path = os.path.join(tmp, f"ga_{dt:g}.npz")
        load = os.getloadavg()[0]
        r = _run({"case": f"exudyn-ga-{dt:g}", "engine": "exudyn", "solver": "generalized-alpha",
                  "duration": duration, "dt": dt, "save": path})
        row: dict = {"dt_s": dt, "load_average": load}
        if "error" in r:
            row["error"] = r["error"]
        else:
            row.update(wall_s=r["wall_s"], real_time_factor=duration / r["wall_s"])
            for key, ref in (("vs_exudyn_fine", ref_exu), ("vs_equations_rk4", ref_eq)):
                if os.path.exists(ref):
                    row[key] = _agreement(ref, path)
        rows.append(row)
        e = row.get("vs_exudyn_fine", {})
        q = row.get("vs_equations_rk4", {})
        print(f"  Exudyn GA dt = {dt:g} s: worst / median vs Exudyn GA {EXUDYN_REFERENCE_DT:g} s "
              f"{bench._fmt(e.get('worst_relative_rms'))} ({e.get('worst_at')}) / "
              f"{bench._fmt(e.get('median_relative_rms'))}; vs equations RK4 "
              f"{bench._fmt(q.get('worst_relative_rms'))} / "
              f"{bench._fmt(q.get('median_relative_rms'))}; {row.get('wall_s', 0):.2f} s "
              f"(load {load:.1f})", flush=True)
    out["rows"] = rows
    ok = [r["dt_s"] for r in rows
          if r.get("vs_exudyn_fine", {}).get("worst_relative_rms", 1.0) <= WORST]
    out["largest_step_meeting_worst_s"] = max(ok) if ok else None
    out["worst_criterion"] = WORST
    return out


def simulate_command(duration: float, repeats: int, tmp: str) -> dict:
    """``railmbs simulate --engine exudyn`` of the bench case at the engine's default step,
    end to end (bytecode and compiled-code caches warm after a first invocation)."""
    cmd = [sys.executable, "-m", "railmbs.cli", "simulate", str(bench.VEHICLE.relative_to(ROOT)),
           "--track", str(bench.TRACK.relative_to(ROOT)), "--speed", f"{bench.SPEED:g}",
           "--duration", f"{duration:g}", "--engine", "exudyn"]
    env = {k: v for k, v in os.environ.items()
           if k not in ("PYTHONDONTWRITEBYTECODE", "RAILMBS_NO_CACHE")}
    env["PYTHONPATH"] = str(ROOT)
    env["RAILMBS_CACHE_DIR"] = os.path.join(tmp, "cache")
    walls, cpus, loads, error = [], [], [], None
    for i in range(repeats + 1):
        loads.append(os.getloadavg()[0])
        t0, c0 = time.perf_counter(), os.times()
        p = subprocess.run(cmd + ["--out", os.path.join(tmp, f"cli{i}")], capture_output=True,
                           text=True, cwd=ROOT, env=env)
        c1 = os.times()
        if p.returncode != 0:
            error = (p.stderr.strip().splitlines() or ["?"])[-1]
            break
        if i > 0:
            walls.append(time.perf_counter() - t0)
            cpus.append(c1.children_user - c0.children_user + c1.children_system
                        - c0.children_system)
    from railmbs.engines.base import get_engine
    dt = get_engine("exudyn").default_dt("default")
    out = {"command": " ".join(["railmbs"] + cmd[3:] + ["--out", "DIR"]), "dt_s": dt,
           "duration_s": duration, "load_averages": loads}
    if error:
        out["error"] = error
    else:
        out.update(wall_s=statistics.median(walls), wall_all_s=walls,
                   cpu_s=statistics.median(cpus), cpu_all_s=cpus,
                   real_time_factor=duration / statistics.median(walls),
                   real_time_factor_cpu=duration / statistics.median(cpus))
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--duration", type=float, default=2.0, help="simulated time of the study (s)")
    ap.add_argument("--cli-duration", type=float, default=10.0,
                    help="simulated time of the end-to-end command (s)")
    ap.add_argument("--repeats", type=int, default=2, help="timed invocations of the command")
    ap.add_argument("--no-study", action="store_true", help="only the end-to-end command")
    ap.add_argument("--json", default=None, help="write the figures here")
    args = ap.parse_args(argv)
    report: dict = {}
    with tempfile.TemporaryDirectory(prefix="railmbs_exudyn_steps_") as tmp:
        if not args.no_study:
            report["study"] = study(args.duration, tmp)
            print(f"largest step with worst <= {WORST:g} vs Exudyn's fine generalized-alpha: "
                  f"{report['study']['largest_step_meeting_worst_s']}")
        sc = simulate_command(args.cli_duration, args.repeats, tmp)
        report["simulate_command"] = sc
        print(f"{sc['command']} (dt {sc['dt_s']:g} s): " +
              (f"{sc['wall_s']:.2f} s wall ({sc['real_time_factor']:.2f}x real time), "
               f"{sc['cpu_s']:.2f} s CPU ({sc['real_time_factor_cpu']:.2f}x), load "
               f"{sc['load_averages']}" if "wall_s" in sc else f"FAILED {sc['error']}"))
    report["load_average_at_end"] = list(os.getloadavg())
    if args.json:
        Path(args.json).write_text(json.dumps(report, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
