"""Species files (``data/species/*.toml``): a morphology TOML (danaus-morphology's format)
with any number of mirror wing pairs (``[wing]`` and ``[[wing_pairs]]``) and an optional
``[aero]`` table, the species' own aerodynamic options (coefficient model, pitching axis,
...), which a scenario's ``[dynamics.aero]`` overrides key by key.

:func:`load` reads one into a :class:`~danaus.Morphology`::

    import danaus
    m = danaus.species.load("data/species/dragonfly_like.toml")
    m.wing_pair_count, [p["name"] for p in m.wing_pairs()]
    m.wing_pairs()[1]["parameters"]["area_moments"]     # the hind pair's S1, S2, S3
    m.aero                                              # the [aero] table, or None

A scenario naming a species file (``morphology = { file = ... }``) runs with its
``[aero]`` table: ``danaus.Scenario.load("data/scenarios/fruit_fly_hover.toml")``, then
``danaus.loads(scenario)`` for the tethered loads of every wing.
"""

from __future__ import annotations

import os
from typing import Union

from ._danaus import Morphology

__all__ = ["load"]


def load(path: Union[str, "os.PathLike[str]"]) -> Morphology:
    """Reads the species file at ``path`` (every wing pair, the ``[aero]`` table).

    Raises :class:`~danaus.MorphologyError` naming the file (and the key when the
    content is wrong: unknown, mistyped or out of range).
    """
    return Morphology.load(os.fspath(path))
