"""One entry point for a run: model + track + speed + settings → Results, any engine."""

from __future__ import annotations

import platform
from dataclasses import asdict, dataclass
from typing import Callable

import numpy as np

from railmbs.equations import Equations
from railmbs.errors import ModelError
from railmbs.integrate import results_from_states, rk4, rk4_step_limit, static_equilibrium
from railmbs.model import Model
from railmbs.results import Results
from railmbs.track import Track

ENGINES = ("equations", "exudyn", "equations-exudyn")
"""``equations``: the hand-derived equations with the built-in RK4;
``exudyn``: the model translated into Exudyn bodies and connectors;
``equations-exudyn``: the hand-derived equations integrated by Exudyn's solver."""


@dataclass
class RunSettings:
    """Settings of a run (recorded in the results).

    Parameters
    ----------
    duration : float, s
        Simulated time.
    dt : float, s
        Integration step.
    output_interval : float, s
        Output every this long (a whole multiple of dt).
    speed : float, m/s
        Vehicle speed V.
    engine : str
        One of :data:`ENGINES`.
    solver : str
        Exudyn solver: ``generalized-alpha`` (default) or ``rk44``; the
        equations engine integrates with ``rk4``.
    start : str
        ``static``: start from the static equilibrium; ``nominal``: from q = 0.
    symbolic : bool
        Exudyn: user functions in C++ (exudyn.symbolic) or plain Python.
    """

    duration: float
    dt: float = 1e-4
    output_interval: float = 1e-3
    speed: float = 0.0
    engine: str = "equations"
    solver: str = "default"
    start: str = "static"
    symbolic: bool = True


INTEGRATOR = "rk4, compiled by LLVM (railmbs.compiled)"
"""What integrates the ``equations`` engine (recorded in the results)."""


def versions() -> dict[str, str]:
    """Versions of railmbs, Python, numpy, llvmlite and (if installed) Exudyn."""
    from railmbs import __version__
    out = {"railmbs": __version__, "python": platform.python_version(),
           "numpy": np.__version__}
    try:
        import llvmlite
        out["llvmlite"] = llvmlite.__version__
    except ImportError:  # pragma: no cover - llvmlite is a dependency
        out["llvmlite"] = "not installed"
    try:
        import exudyn
        out["exudyn"] = exudyn.__version__
    except ImportError:  # pragma: no cover - exudyn is a dependency
        out["exudyn"] = "not installed"
    return out


def metadata(model: Model, track: Track, settings: RunSettings, **extra) -> dict:
    """The record of what produced a run."""
    return {"model": {"name": model.name, "source": model.source, **model.summary()},
            "track": track.describe(), "settings": asdict(settings),
            "versions": versions(), **extra}


def simulate(model: Model, settings: RunSettings, track: Track | None = None,
             progress: Callable[[float], None] | None = None) -> Results:
    """Run a model over a track.

    Parameters
    ----------
    model : Model
        The vehicle.
    settings : RunSettings
        Duration, step, output interval, speed, engine, solver.
    track : Track, optional
        Default: perfect tangent track.
    progress : callable, optional
        Called with the fraction done.

    Raises
    ------
    ModelError
        Bad model or settings.
    SimulationError
        The run went unstable or a solver gave up.
    """
    track = track if track is not None else Track()
    if settings.engine not in ENGINES:
        raise ModelError(f"unknown engine {settings.engine!r}; expected one of "
                         f"{', '.join(ENGINES)}")
    if settings.start not in ("static", "nominal"):
        raise ModelError(f"unknown start {settings.start!r}; expected 'static' or 'nominal'")
    if settings.engine != "equations":
        from railmbs import exudyn_engine
        return exudyn_engine.simulate(model, settings, track, progress)
    if settings.solver not in ("default", "rk4"):
        raise ModelError(f"the equations engine integrates with 'rk4'; got solver "
                         f"{settings.solver!r}")
    eq = Equations(model, settings.speed, track)
    eq.excitation.check(settings.duration)   # a run that would leave the track is refused
    y0 = np.zeros(2 * eq.n_dof)
    extra = {}
    if settings.start == "static":
        st = static_equilibrium(eq)
        y0[: eq.n_dof] = st.q
        extra["statics"] = {"iterations": st.iterations, "residual_N": st.residual,
                            "indeterminate": st.indeterminate}
    limit = rk4_step_limit(eq, y0[: eq.n_dof], settings.output_interval)
    if settings.dt > limit.dt_max:
        raise ModelError(
            f"dt = {settings.dt:g} s is beyond the RK4 stability limit of {model.name!r}, "
            f"{limit.dt_max:.3g} s (the equations linearised at the start; stiffest mode "
            f"λ = {limit.eigenvalue.real:.4g}{limit.eigenvalue.imag:+.4g}j 1/s, mostly "
            f"{limit.coordinate}: dry friction in stick or a stiff contact); the run would "
            f"chatter or diverge. Use dt <= {limit.recommended:g} s")
    extra["rk4_stability"] = limit.describe()
    times, states = rk4(eq, y0, settings.duration, settings.dt, settings.output_interval,
                        progress)
    return results_from_states(eq, times, states,
                               metadata(model, track, settings, integrator=INTEGRATOR,
                                        **extra))
