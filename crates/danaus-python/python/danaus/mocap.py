"""Motion capture (paper section V.B): a VICON trial to per-frame attitudes, wing angles,
the stroke plane and the fitted Fourier kinematics.

:func:`process` reads VICON CSV, XLSX or C3D (the format is read from the content) and
returns a :class:`MocapResult` whose per-frame table has the columns of the command
line's ``frames.csv``. :func:`write_synthetic_trial` writes the synthetic stand-in for
trial 196 (as ``danaus synthetic-trial``); :func:`convert` rewrites a trial as VICON CSV
or C3D.
"""

from ._danaus import MocapResult
from ._danaus import convert as convert
from ._danaus import process as process
from ._danaus import write_synthetic_trial as write_synthetic_trial

__all__ = ["MocapResult", "convert", "process", "write_synthetic_trial"]
