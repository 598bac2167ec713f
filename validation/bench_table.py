"""The tables validation/bench.py prints from its report (the figures of bench.json)."""

from __future__ import annotations

import math

from bench_cases import COUPLER_FRICTION, COUPLER_SLACK, COUPLER_STIFFNESS, REFERENCE_DT


def _fmt(v, spec=".3g"):
    return "—" if v is None or (isinstance(v, float) and not math.isfinite(v)) else format(v, spec)


def print_tables(report: dict) -> None:
    """Print the cases, the end-to-end command, the dt check, the scaling and the targets."""
    c, dt_check, scaling = report["cases"], report["dt_check"], report["scaling"]
    rk4_dt, exudyn_dt = report["rk4_dt_s"], report["exudyn_dt_s"]
    dt_check_duration, fine = dt_check["duration_s"], dt_check["reference_dt_s"]
    scaling_duration = scaling["duration_s"]
    print()
    print(f"machine: {report['machine']}")
    print(f"steps: Exudyn generalized-alpha dt = {exudyn_dt:g} s (cases a, b, d); RK4 dt = "
          f"{rk4_dt:g} s (case c); wall = simulate() incl. statics, median of the repeats, "
          "each in a fresh process after a first run of another vehicle over one output "
          "interval (its time: 'first run in a process', the one-off loading of compiled "
          "code; the timed run compiles its own model); "
          "memory = peak RSS of that process")
    print()
    hdr = ("| case | dt (s) | runs | wall (s) | first run in a process (s) | setup (s) | "
           "real-time × | real-time × w/o setup | steps/s | peak RSS (MiB) | "
           "worst rel. RMS vs (a) | median rel. RMS | worst / median vs fine RK4 | "
           "Newton it. / Jacobians per step |")
    print(hdr)
    print("|" + "---|" * 14)
    for name, e in c.items():
        ag = e.get("agreement", {})
        runs = f"{e['repeats']}" + ("" if e["repeats"] >= e["repeats_requested"] else
                                    f" (of {e['repeats_requested']}, slow)")
        if "wall_s" not in e:
            print(f"| {e['label']} | {e['dt_s']:g} | 0 | FAILED: {e['errors']} | | | | | | | | | | |")
            continue
        af = e.get("agreement_fine", {})
        vs_fine = (f"{_fmt(af.get('worst_relative_rms'), '.2e')} ({af.get('worst_at', '')}) / "
                   f"{_fmt(af.get('median_relative_rms'), '.2e')}" if af else "—")
        newton = (f"{e['newton_per_step']:.2f} / {e['jacobians_per_step']:.4f}"
                  if "newton_per_step" in e else "—")
        worst = ("reference" if name == "exudyn-symbolic" else
                 f"{_fmt(ag.get('worst_relative_rms'), '.2e')} ({ag.get('worst_at', '')})")
        med = "—" if name == "exudyn-symbolic" else _fmt(ag.get("median_relative_rms"), ".2e")
        print(f"| {e['label']} | {e['dt_s']:g} | {runs} | {e['wall_s']:.2f} | "
              f"{_fmt(e.get('first_run_s'), '.2f')} | {_fmt(e.get('setup_s'), '.2f')} | {e['real_time_factor']:.2f} | "
              f"{_fmt(e.get('real_time_factor_integration'), '.2f')} | {e['steps_per_s']:.0f} | {e['peak_rss_mib']:.0f} | "
              f"{worst} | {med} | {vs_fine} | {newton} |")
    for name, e in c.items():
        if "compile_s" in e:
            print(f"{e['label']}: compilation {e['compile_s']:.2f} s, steps alone "
                  f"{e['integration_s']:.3f} s ({e['real_time_factor_integration']:.0f}× real "
                  f"time)")
    ref_e = report["reference"]
    print(f"fine reference: equations RK4 at {REFERENCE_DT:g} s, "
          + (f"{ref_e['wall_s']:.2f} s" if "wall_s" in ref_e else f"FAILED {ref_e['error']}"))
    sc = report["simulate_command"]
    print(f"end to end: {sc['command']}: " + (
        f"{sc['wall_s']:.2f} s (median of {len(sc['wall_all_s'])}, Python's bytecode cache "
        f"warm, the compiled code cached; the first invocation, compiling, "
        f"{_fmt(sc.get('first_wall_s'), '.2f')} s; "
        f"{_fmt(sc.get('wall_without_bytecode_or_code_cache_s'), '.2f')} s with "
        f"PYTHONDONTWRITEBYTECODE=1 and --no-cache; load {sc.get('load_average')}; "
        f"CPU {_fmt(sc.get('cpu_s'), '.2f')} s; --solver implicit "
        f"{_fmt(sc.get('implicit_wall_s'), '.2f')} s, CPU {_fmt(sc.get('implicit_cpu_s'), '.2f')} "
        f"s; without the bytecode cache, the compiled code cached: " + ", ".join(
            f"{k} {v['wall_s']:.2f} s (CPU {v['cpu_s']:.2f} s)"
            for k, v in sc.get("without_bytecode", {}).items()) + "), wrote "
        f"{', '.join(sc['files'])}" if "wall_s" in sc
        else f"FAILED {sc['error']}"))
    print()
    if "error" in dt_check:
        print(f"dt check: FAILED {dt_check['error']}")
    else:
        print(f"dt check (Exudyn symbolic GA, {dt_check_duration} s): dt = {exudyn_dt:g} s against "
              f"dt = {fine:g} s: worst rel. RMS {dt_check['worst_relative_rms']:.2e} "
              f"({dt_check['worst_at']}), median {dt_check['median_relative_rms']:.2e}")
    print()
    print(f"scaling: train of N cars, {scaling_duration} s simulated (draft gear: bilinear x "
          f"±{COUPLER_SLACK} m slack, {COUPLER_STIFFNESS:.1e} N/m, + dry friction "
          f"{COUPLER_FRICTION[0]}×{COUPLER_FRICTION[1]:.0f} N; estimates)")
    print("| engine | cars | DOF | links | wall (s) | wall per simulated s | peak RSS (MiB) | "
          "steps alone (s) | compilation (s) | Newton it./step | bandwidth |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for name, ent in scaling["engines"].items():
        for r in ent["rows"]:
            if "wall_s" in r:
                print(f"| {name} | {r['cars']} | {r['dof']} | {r['links']} | {r['wall_s']:.2f} | "
                      f"{r['wall_per_sim_s']:.2f} | {r['peak_rss_mib']:.0f} | "
                      f"{_fmt(r.get('integration_s'), '.3f')} | {_fmt(r.get('compile_s'), '.2f')} | "
                      f"{_fmt(r.get('newton_per_step'), '.2f')} | {r.get('bandwidth', '—')} |")
            else:
                print(f"| {name} | {r['cars']} | | | FAILED: {r['error']} | | | | | | |")
        if "ratio" in ent:
            extra = (f"; steps alone {ent['ratio_integration']:.2f}"
                     if "ratio_integration" in ent else "")
            print(f"| {name} | t({ent['ratio_cars']})/t(1) = {ent['ratio']:.2f}{extra} "
                  f"| | | | | | | | | |")
    print()
    print("| target | measured | goal | met |")
    print("|---|---|---|---|")
    for t in report["target_results"]:
        met = "n/a" if t["met"] is None else ("met" if t["met"] else "NOT met")
        print(f"| {t['target']} | {_fmt(t['value'])} | {t['goal']} | {met} |")
    for line in report["limits"]:
        print(f"limit: {line}")
