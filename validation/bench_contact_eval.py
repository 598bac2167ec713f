"""Cost of one wheel–rail contact evaluation (railmbs.model.wheelrail.contact_forces):
numpy (one call over all the wheels of a vehicle, and batched over many states) and the
compiled equations of one wheelset on its two profile contacts.

Prints the figures (CPU time of this process, best of 7) and writes
``bench_contact_eval.json``; the machine's load average is recorded with them (timings on
a shared machine are upper bounds).

    python3 validation/bench_contact_eval.py [--out validation/report]
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from dataclasses import replace
from pathlib import Path

os.environ.setdefault("EXUDYN_SUPPRESS_UI_WINDOW_OPEN", "1")

import numpy as np  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

import railmbs as rm  # noqa: E402
from railmbs.engines.compiled import (  # noqa: E402
    IR_DECLARATIONS,
    CompiledEquations,
    _Function,
    compile_ir,
    function_ir,
)
from railmbs.engines.ir import IR_OPS, module_constants  # noqa: E402
from railmbs.model.wheelrail import contact_forces  # noqa: E402
from railmbs.engines.equations import Equations  # noqa: E402
from railmbs.engines.statics import static_equilibrium  # noqa: E402

VEHICLE = ROOT / "vehicles" / "gondola_loaded_profiles.yaml"


def _load() -> str:
    a, b, c = os.getloadavg()
    return f"{a:.1f} / {b:.1f} / {c:.1f} (1/5/15 min) on {os.cpu_count()} cores"


def _best(fn, n: int, repeats: int = 7) -> float:
    """Best of ``repeats`` mean CPU times of ``n`` calls (s per call: the process's CPU,
    not wall time, on a shared machine)."""
    best = float("inf")
    for _ in range(repeats):
        t0 = time.process_time()
        for _ in range(n):
            fn()
        best = min(best, (time.process_time() - t0) / n)
    return best


def _wheelset(law) -> rm.Model:
    """One wheelset on the ground on two profile links (the vehicle's law), loaded."""
    m = rm.Model("wheelset")
    m.add_body(rm.Body("ws", "wheelset", 1400.0, (900.0, 100.0, 900.0),
                       (0.0, 0.0, -law.wheel_radius), free=("y", "z", "roll", "yaw")))
    m.add_link(rm.Link("w_R", "ground", "ws", "contact", law, (0.0, 0.79, 0.0)))
    m.add_link(rm.Link("w_L", "ground", "ws", "contact", law, (0.0, -0.79, 0.0)))
    return m


COPIES = 32


def _compiled_contact(law, inputs: np.ndarray):
    """One LLVM function evaluating the right wheel's contact_forces ``COPIES`` times
    (inputs Δ, Δ' of the five channels per copy), its IR instructions per evaluation."""
    fn = _Function()
    p = {"side": 1.0, "lx": 0.0, "ly": 0.79, "lz": 0.0, "wheel_radius": law.wheel_radius}
    cls, cp, cols = type(law.creep_law), law.creep_law.params(), law.columns(1.0)
    stores = []
    for j in range(COPIES):
        x = [fn.load("x", 10 * j + k) for k in range(10)]
        forces, _ = contact_forces(p, cls, cp, cols, tuple(x[:5]), tuple(x[5:]), 20.0,
                                   0.0, 1.0, IR_OPS)
        stores += list(forces)
    per_eval = fn.count / COPIES
    for k, e in enumerate(stores):
        fn.store("out", k, e)
    ir = "\n".join(IR_DECLARATIONS + module_constants([fn]) + function_ir("f", ("x", "out"), fn))
    f = compile_ir(ir, {"f": ("x", "out")}).functions["f"]
    flat = np.ascontiguousarray(inputs[:COPIES].ravel())
    out = np.zeros(len(stores))
    return (lambda: f(flat.ctypes.data, out.ctypes.data)), per_eval


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=str(ROOT / "validation" / "report"))
    args = ap.parse_args(argv)
    model = rm.load(VEHICLE)
    eq = Equations(model, 20.0)
    q = static_equilibrium(eq).q
    rng = np.random.default_rng(1)
    qd = rng.normal(0.0, 0.01, eq.n_dof)
    groups = eq.contacts
    seen = []                      # the contact groups' inputs of one state
    for g in groups:
        def spy(eq_, t, d, r, f, ud, creep, _g=g, _f=g.evaluate):
            seen.append((d.copy(), r.copy(), None if ud is None else ud.copy()))
            _f(eq_, t, d, r, f, ud, creep)
        g.evaluate = spy
    eq.link_state(0.0, q, qd)
    for g in groups:
        del g.evaluate
    delta, rate, ud = seen[0]
    links = sum(len(g.names) for g in groups)
    force = np.zeros_like(delta)

    def numpy_one():
        for g in groups:
            g.evaluate(eq, 0.0, delta.copy(), rate, force, ud, True)

    states = 1000
    db = np.repeat(delta[None], states, axis=0) + rng.normal(0.0, 1e-5, (states, delta.size))
    rb = np.repeat(rate[None], states, axis=0)
    fb = np.zeros_like(db)
    udb = None if ud is None else np.repeat(ud[None], states, axis=0)

    def numpy_batch():
        for g in groups:
            g.evaluate(eq, 0.0, db.copy(), rb, fb, udb, True)

    t_one = _best(numpy_one, 200)
    t_batch = _best(numpy_batch, 5)
    law = replace(next(l.law for l in model.links if l.is_contact), vertical_rail=None)
    ws = Equations(_wheelset(law), 20.0)
    ce = CompiledEquations(ws)
    qw = np.zeros(ws.n_dof)
    qw[ws.dof_index("ws", "z")] = 1e-4
    qw[ws.dof_index("ws", "y")] = 3.3e-3
    qdw = rng.normal(0.0, 0.01, ws.n_dof)
    t_comp = _best(lambda: ce.generalized_forces(0.0, qw, qdw), 20000)
    columns = len(law.columns(1.0))
    chans = groups[0].channels[0]
    row = np.concatenate([delta[chans], rate[chans]])
    inputs = np.repeat(row[None], COPIES, axis=0)
    inputs[:, 1] += np.linspace(-2e-3, 9e-3, COPIES)      # y across the takeover
    call, instructions = _compiled_contact(law, inputs)
    t_ir = _best(call, 2000) / COPIES
    out = {
        "vehicle": VEHICLE.name, "wheels": links, "columns_per_wheel": columns,
        "numpy_one_state_us_per_wheel": t_one / links * 1e6,
        "numpy_batched_us_per_wheel_state": t_batch / (links * states) * 1e6,
        "compiled_wheelset_us_per_wheel": t_comp / 2 * 1e6,
        "compiled_contact_us": t_ir * 1e6,
        "compiled_contact_instructions": instructions,
        "load": _load(),
    }
    for k, v in out.items():
        print(f"{k}: {v:.3g}" if isinstance(v, float) else f"{k}: {v}")
    Path(args.out).mkdir(parents=True, exist_ok=True)
    (Path(args.out) / "bench_contact_eval.json").write_text(json.dumps(out, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
