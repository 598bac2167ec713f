#!/usr/bin/env python3
"""One case of validation/bench.py in a fresh process (its figures as a JSON line), and
the agreement of two saved runs. Run by :func:`run_worker`::

    python3 validation/bench_worker.py SPEC_JSON
"""

from __future__ import annotations

import json
import os
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path
from types import SimpleNamespace

os.environ.setdefault("EXUDYN_SUPPRESS_UI_WINDOW_OPEN", "1")
os.environ.setdefault("MPLBACKEND", "Agg")

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))

from bench_cases import SPEED, TRACK, VEHICLE, WARM_UP_VEHICLE, build_train  # noqa: E402
from bench_measure import capture_exudyn_models  # noqa: E402


def _rss_mib() -> float:
    """Peak resident memory of this process so far (MiB; Linux ru_maxrss is KiB)."""
    kib = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return kib / 1024.0 if sys.platform != "darwin" else kib / 2 ** 20


def worker(spec: dict) -> dict:
    """Run one case in this (fresh) process; return its figures."""
    import numpy as np

    import railmbs
    from railmbs import RunSettings, load_track, simulate

    rss_imports = _rss_mib()
    model = (build_train(spec["cars"]) if spec.get("cars") else
             railmbs.load(ROOT / "vehicles" / spec["vehicle"]) if spec.get("vehicle") else
             railmbs.load(VEHICLE))
    track = load_track(TRACK)
    settings = RunSettings(spec["duration"], spec["dt"], spec["output_interval"], SPEED,
                           spec["engine"], solver=spec.get("solver", "default"),
                           symbolic=spec["symbolic"])
    captured: dict = {}
    if spec.get("profile") and spec["engine"] == "exudyn":
        captured, _ = capture_exudyn_models()
    out: dict = {"case": spec["case"], "bodies": len(model.bodies), "links": len(model.links),
                 "dof": len(model.dof_names())}
    if spec.get("warm_up"):
        # one output interval of another vehicle first: what a process pays once
        # (imports, LLVM's and Exudyn's set-up), reported apart; the timed run still
        # builds and compiles its own model
        from dataclasses import replace
        t0 = time.perf_counter()
        simulate(railmbs.load(WARM_UP_VEHICLE),
                 replace(settings, duration=spec["output_interval"]), track)
        out["first_run_s"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    res = simulate(model, settings, track)
    wall = time.perf_counter() - t0
    if spec.get("setup"):
        # the same run over one output interval: model build + statics, no integration to speak of
        from dataclasses import replace
        t0 = time.perf_counter()
        simulate(model, replace(settings, duration=spec["output_interval"]), track)
        out["setup_s"] = time.perf_counter() - t0
    q = np.asarray(res.coordinates)
    out["max_dynamic_m_rad"] = float(np.max(np.abs(q - q[0]))) if np.all(np.isfinite(q)) \
        else float("inf")
    steps = int(round(spec["duration"] / spec["dt"]))
    out.update(wall_s=wall, steps=steps, rss_imports_mib=rss_imports, rss_peak_mib=_rss_mib(),
               connectors=(res.metadata.get("exudyn") or {}).get("connectors"),
               implicit=res.metadata.get("implicit"))
    if "xm" in captured:
        solver = captured["xm"].mbs.sys.get("dynamicSolver")
        if solver is not None:
            it = solver.it
            out["newton"] = {"steps": steps, "newton_iterations": it.newtonStepsCount,
                             "jacobians": it.newtonJacobiCount,
                             "per_step": it.newtonStepsCount / max(steps, 1)}
    if spec.get("save"):
        np.savez(spec["save"], time=res.time, coordinates=res.coordinates,
                 bodies=np.array(res.bodies))
    return out


def rk4_limit(output_interval: float):
    """RK4 stability limit of the loaded gondola's equations at statics."""
    import railmbs
    from railmbs import load_track
    from railmbs.engines.equations import Equations
    from railmbs.engines.integrate import rk4_step_limit, static_equilibrium
    eq = Equations(railmbs.load(VEHICLE), SPEED, load_track(TRACK))
    return rk4_step_limit(eq, static_equilibrium(eq).q, output_interval)


def run_worker(spec: dict) -> dict:
    """Run a case in a fresh Python process."""
    cmd = [sys.executable, str(Path(__file__).resolve()), json.dumps(spec)]
    # every case compiles its model (the compiled-code cache off: its compilation is timed)
    p = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT,
                       env=dict(os.environ, RAILMBS_NO_CACHE="1"))
    if p.returncode != 0:
        return {"case": spec["case"], "error": (p.stderr.strip().splitlines() or ["?"])[-1]}
    return json.loads(p.stdout.strip().splitlines()[-1])


def load_saved(path: str):
    import numpy as np
    d = np.load(path)
    return SimpleNamespace(time=d["time"], coordinates=d["coordinates"],
                           bodies=[str(b) for b in d["bodies"]])


def agreement(ref_path: str, other_path: str) -> dict:
    """Worst and median relative RMS of the dynamic part, every free coordinate."""
    import railmbs
    from railmbs.analysis.crosscheck import compare
    model = railmbs.load(VEHICLE)
    free = {b.name: b.free for b in model.bodies}
    rows = compare(load_saved(ref_path), load_saved(other_path), free=free)
    worst = max(rows, key=lambda r: r.relative)
    return {"worst_relative_rms": worst.relative, "worst_at": f"{worst.body}.{worst.coordinate}",
            "median_relative_rms": statistics.median(r.relative for r in rows),
            "coordinates": len(rows)}


if __name__ == "__main__":
    print(json.dumps(worker(json.loads(sys.argv[1]))))
