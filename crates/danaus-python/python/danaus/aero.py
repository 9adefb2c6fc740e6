"""Quasi-steady blade-element aerodynamics of one wing (paper section III).

:class:`QuasiSteady` evaluates the load of one wing at arrays of states at once (numpy
in, numpy out, the GIL released while it computes)::

    import numpy as np, danaus
    aero = danaus.aero.QuasiSteady()                     # the Monarch's wing
    n = 1000
    Q = np.broadcast_to(np.eye(3), (n, 3, 3))            # wing attitudes Q_R (F_R -> F_B)
    w = np.zeros((n, 3)); w[:, 0] = 20.0                 # Omega_R (rad/s, F_R)
    load = aero.wing_load("right", Q, w, thorax_velocity=[1.0, 0.0, 0.0])
    load["force"].shape                                  # (1000, 3), N, in F_R
"""

from ._danaus import QuasiSteady

__all__ = ["QuasiSteady"]
