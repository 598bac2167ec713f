"""``railmbs simulate`` of validation/bench.py's case timed end to end as a command: Python's
bytecode cache warm and the compiled code cached, the first (compiling) invocation, without
the bytecode cache, and with neither cache; the default solver and ``--solver implicit``."""

from __future__ import annotations

import os
import statistics
import sys
import tempfile

from bench_cases import ROOT, SPEED, TRACK, VEHICLE
from bench_measure import timed_run


def simulate_command(duration: float, repeats: int) -> dict:
    """The ``simulate_command`` section of the report.

    Parameters
    ----------
    duration : float
        Simulated time of each run (s).
    repeats : int
        Timed invocations per solver, after a first one that compiles (timed apart).
    """
    with tempfile.TemporaryDirectory(prefix="railmbs_bench_cli_") as d:
        cmd = [sys.executable, "-m", "railmbs.cli", "simulate", str(VEHICLE.relative_to(ROOT)),
               "--track", str(TRACK.relative_to(ROOT)), "--speed", f"{SPEED:g}", "--duration",
               f"{duration:g}", "--out", os.path.join(d, "run")]
        # Python's default: modules compiled to bytecode once and cached (__pycache__); a
        # first, untimed invocation writes the cache. PYTHONDONTWRITEBYTECODE (set in some
        # sandboxes) would compile every module from source at every start; that case is
        # timed too, apart.
        # The compiled-code cache (railmbs.engines.cache) in a directory of its own, empty:
        # the first invocation compiles and writes it (timed apart, "first_wall_s"), the
        # repeats load the machine code from it.
        env = {k: v for k, v in os.environ.items()
               if k not in ("PYTHONDONTWRITEBYTECODE", "RAILMBS_NO_CACHE")}
        env["PYTHONPATH"] = str(ROOT)
        env["RAILMBS_CACHE_DIR"] = os.path.join(d, "cache")
        walls, cpus, p, first_s = [], [], None, None
        implicit_walls, implicit_cpus = [], []
        for i in range(repeats + 1):
            for solver in ("default", "implicit"):      # --solver implicit too (issue 20)
                out_dir = os.path.join(d, f"run{i}{solver}")
                extra = [] if solver == "default" else ["--solver", "implicit"]
                p, wall, cpu = timed_run(cmd[:-1] + [out_dir] + extra, env)
                if i == 0 and solver == "default":
                    first_s = wall
                elif i > 0:
                    (walls if solver == "default" else implicit_walls).append(wall)
                    (cpus if solver == "default" else implicit_cpus).append(cpu)
                if p.returncode != 0:
                    break
            if p.returncode != 0:
                break
        # without Python's bytecode cache (as in this sandbox), the compiled code cached
        no_bytecode = {}
        for solver in ("default", "implicit"):
            extra = [] if solver == "default" else ["--solver", "implicit"]
            q, wall, cpu = timed_run(cmd[:-1] + [os.path.join(d, f"nobytecode{solver}")] + extra,
                                     dict(env, PYTHONDONTWRITEBYTECODE="1"))
            if q.returncode == 0:
                no_bytecode[solver] = {"wall_s": wall, "cpu_s": cpu}
        no_cache, wall, _ = timed_run(cmd[:-1] + [os.path.join(d, "nocache")],
                                      dict(env, PYTHONDONTWRITEBYTECODE="1", RAILMBS_NO_CACHE="1"))
        no_cache_s = wall if no_cache.returncode == 0 else None
        return {
            "command": " ".join(["railmbs"] + cmd[3:-1] + ["DIR"]),
            **({"error": (p.stderr.strip().splitlines() or ["?"])[-1]} if p.returncode else
               {"wall_s": statistics.median(walls), "wall_all_s": walls,
                "cpu_s": statistics.median(cpus), "cpu_all_s": cpus,
                "implicit_wall_s": statistics.median(implicit_walls),
                "implicit_cpu_s": statistics.median(implicit_cpus),
                "first_wall_s": first_s, "load_average": list(os.getloadavg()),
                "wall_without_bytecode_or_code_cache_s": no_cache_s,
                "without_bytecode": no_bytecode,
                "files": sorted(os.listdir(out_dir))})}
