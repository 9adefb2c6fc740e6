"""Free flight (the facade's ``danaus::control``, crate danaus-control): trims, closed-loop
flights and their Monte Carlo.

:func:`trim` trims a scenario's free model (by default the scenario's ``model``, as
``danaus trim``: (63) for the embedded Monarch) for hover or forward flight
(``danaus trim``) into a :class:`TrimResult`: the fields of ``trim.json``, the trimmed
kinematics and a :class:`~danaus.Scenario` that flies the trim open loop.
:func:`fly` flies the closed loop of (62) about a trim (``danaus fly``) into a
:class:`Flight`: the per-wingbeat log of ``wingbeats.csv``, the trajectory and the
fields of ``closed_loop.json``. Both release the GIL.

The trim's options are strings passed through to the facade (``model="thorax"``,
``cost="change"``): a model or cost it cannot trim is its
:class:`~danaus.InvalidInputError`::

    import danaus
    t = danaus.control.trim(model="thorax")             # (62), recorded velocity
    t.residual, t.parameters["mean_stroke"], t.mean_velocity
    f = danaus.control.fly(trim=t, wingbeats=40, perturb={"vx": 0.1, "pitch": 2})
    f.success, f["velocity_error_mps"], f.trajectory["x_m"], f.to_pandas()

:func:`fly_command` flies a command profile (``danaus fly --command``: segments,
turns and waypoints under the scheduled LQR) and returns ``command.json``'s fields.
:func:`monte_carlo` flies perturbed starts about a trim with any ``map`` (Dask, pools);
the result is the same value for value whichever ``map`` ran it, and its
:meth:`MonteCarloResult.to_csv` is the command line's ``monte_carlo.csv``.
"""

from __future__ import annotations

import builtins
from typing import Any, Callable, Dict, Iterable, Optional, Union

from ._danaus import Flight, MonteCarloResult, MonteCarloRun, TrimResult
from ._danaus import fly as fly
from ._danaus import fly_command as fly_command
from ._danaus import trim as trim

__all__ = [
    "Flight",
    "MonteCarloResult",
    "MonteCarloRun",
    "TrimResult",
    "fly",
    "fly_command",
    "monte_carlo",
    "trim",
]


def monte_carlo(
    trim: TrimResult,
    runs: int,
    *,
    controller: str = "lqr",
    wingbeats: int = 200,
    perturb: Union[Dict[str, float], str, None] = None,
    gust: Optional[str] = None,
    wind_sensing: str = "ground",
    success_velocity: float = 1e-4,
    map: Callable[[Callable[[int], Any], Iterable[int]], Iterable[Any]] = builtins.map,
) -> MonteCarloResult:
    """A Monte Carlo of ``runs`` closed-loop flights about ``trim`` (``danaus fly
    --monte-carlo``), one run per call of ``map``.

    Run ``r`` starts from the trim perturbed by the amplitudes of ``perturb`` (as in
    :func:`fly`; None is the command line's default) times uniform samples in ``[-1, 1]``
    drawn from ``r`` alone, so the result does not depend on where, or in which order,
    the runs are flown. ``trim`` is a :class:`TrimResult` of model (62); the other
    options are :func:`fly`'s.

    ``map`` is any ``map``-like callable ``map(f, runs)``: the builtin (serial, default),
    a pool's ``map`` (every run releases the GIL and the run function pickles; an
    unpickled trim trims again, deterministically), or Dask::

        from dask.distributed import Client, LocalCluster
        with Client(LocalCluster(n_workers=2)) as client:
            mc = danaus.control.monte_carlo(
                t, 8, map=lambda f, rs: client.gather(client.map(f, rs)))

    Raises :class:`~danaus.InvalidInputError` (a perturbation or gust the facade rejects,
    a trim of (63)), ``ValueError`` (runs not in [1, 100000], an unknown name), and the
    flights' errors other than divergence (a diverged run is a row with ``success``
    False).
    """
    run = MonteCarloRun(
        trim,
        runs,
        controller=controller,
        wingbeats=wingbeats,
        perturb=perturb,
        gust=gust,
        wind_sensing=wind_sensing,
        success_velocity=success_velocity,
    )
    rows = list(map(run, range(runs)))
    return MonteCarloResult.from_rows(run, rows)
