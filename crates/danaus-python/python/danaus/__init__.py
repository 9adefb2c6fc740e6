"""Danaus: flight dynamics of flapping-wing flyers (the Monarch butterfly first).

The Rust workspace's facade from Python. SI units everywhere (angles in radians unless a
name ends in ``_deg``), vectors in the inertial NED frame unless a name says otherwise.

Quick start::

    import danaus
    scenario = danaus.Scenario.default()      # the paper's Fig. 12 run, model (63)
    scenario.wingbeats = 2
    trajectory = scenario.simulate()          # numpy columns, no per-sample objects
    trajectory["x_m"], trajectory.position    # (n,) and (n, 3) arrays
    trajectory.write("out")                   # trajectory.csv, .mcap, scenario.toml, ...

Contents:

- :class:`Scenario`, :class:`Trajectory`: one run and its result.
- :mod:`danaus.mocap`: :func:`danaus.mocap.process` a VICON CSV / XLSX / C3D trial.
- :class:`Morphology`, :mod:`danaus.aero` (:class:`danaus.aero.QuasiSteady`): the insect
  and the aerodynamic load of one wing at arrays of states.
- :func:`floquet`, :func:`abdomen_study`: the analyses of the paper's sections V.D-V.E.
- :func:`sweep`, :class:`SweepSpec`: parameter sweeps with any ``map`` (Dask, pools).
- :mod:`danaus.control`: :func:`danaus.control.trim`, :func:`danaus.control.fly` (free
  flight: trims, the closed loop of (62), Monte Carlo).
- :func:`loads` (:class:`TetheredLoads`): the tethered loads of every wing on a held body.
- :func:`identify`: the model's coefficient scales and start state fitted to a recorded
  trial, with standard errors (``danaus identify``).
- :mod:`danaus.species`: :func:`danaus.species.load` a species file (wing pairs, ``[aero]``).
- :class:`DanausError` and its subclasses: the typed errors, with the command line's
  one-line messages.
"""

from __future__ import annotations

import builtins
from typing import Any, Callable, Iterable, Optional, Union
import os

from . import _danaus
from ._danaus import (
    AbdomenStudy,
    AeroError,
    AnalysisError,
    DanausError,
    DynamicsError,
    FloquetResult,
    IntegrationError,
    InvalidInputError,
    KinematicsError,
    MocapError,
    Morphology,
    MorphologyError,
    ReadError,
    Scenario,
    ScenarioError,
    SweepPoint,
    SweepResult,
    SweepSpec,
    TetheredLoads,
    Trajectory,
    WriteError,
    __version__,
    abdomen_study,
    floquet,
    identify,
    loads,
)
from . import aero, control, mocap, species

__all__ = [
    "AbdomenStudy",
    "AeroError",
    "AnalysisError",
    "DanausError",
    "DynamicsError",
    "FloquetResult",
    "IntegrationError",
    "InvalidInputError",
    "KinematicsError",
    "MocapError",
    "Morphology",
    "MorphologyError",
    "ReadError",
    "Scenario",
    "ScenarioError",
    "SweepPoint",
    "SweepResult",
    "SweepSpec",
    "TetheredLoads",
    "Trajectory",
    "WriteError",
    "__version__",
    "abdomen_study",
    "aero",
    "control",
    "floquet",
    "identify",
    "loads",
    "mocap",
    "species",
    "sweep",
]


def _as_spec(spec: Union[SweepSpec, str, "os.PathLike[str]"]) -> SweepSpec:
    if isinstance(spec, SweepSpec):
        return spec
    if isinstance(spec, os.PathLike) or (isinstance(spec, str) and "\n" not in spec):
        return SweepSpec.load(os.fspath(spec))
    if isinstance(spec, str):
        return SweepSpec.from_toml(spec)
    raise TypeError(
        f"spec: expected a SweepSpec, a path or TOML text, got {type(spec).__name__}"
    )


def sweep(
    spec: Union[SweepSpec, str, "os.PathLike[str]"],
    scenario: Union[Scenario, str, "os.PathLike[str]", None] = None,
    *,
    map: Callable[[Callable[[int], Any], Iterable[int]], Iterable[Any]] = builtins.map,
) -> SweepResult:
    """Runs a parameter sweep (grid or Latin hypercube), one point per call of ``map``.

    ``spec`` is a :class:`SweepSpec`, the path of a sweep TOML file or its text (the
    format of ``danaus sweep``). ``scenario`` (a :class:`Scenario`, a path or None for the
    embedded Monarch) gives the insect, kinematics, ``[dynamics]`` and ``[integrator]``
    the points modify.

    ``map`` is any ``map``-like callable ``map(f, points)``: the builtin (serial,
    default), ``concurrent.futures.ThreadPoolExecutor().map`` or
    ``ProcessPoolExecutor().map`` (every point releases the GIL, and the point function
    pickles), or Dask::

        from dask.distributed import Client
        with Client(processes=False) as client:
            result = danaus.sweep(spec, map=lambda f, ks: client.gather(client.map(f, ks)))

    The result is the same, value for value, whichever ``map`` ran it, and its
    :meth:`SweepResult.to_csv` is the command line's ``sweep.csv``.

    Raises :class:`AnalysisError` (a bad spec, a failing point: the message names the
    point and its parameters), :class:`ReadError` and the scenario's errors.
    """
    spec = _as_spec(spec)
    if scenario is not None and not isinstance(scenario, Scenario):
        scenario = Scenario.load(os.fspath(scenario))
    point = SweepPoint(spec, scenario)
    rows = list(map(point, range(spec.total_points)))
    return SweepResult.from_rows(spec, rows)
