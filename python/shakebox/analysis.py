"""Measurements of SPEC §5 on a trajectory, made by shakebox's C++ analysis
(the code behind `shakebox analyze`), returned as dicts of numpy arrays.
Reference: docs/python.md."""
from ._shakebox.analysis import (  # noqa: F401
    analyze,
    flux,
    force_ring,
    intruder,
    ramp,
    read,
    velocity_field,
)

__all__ = ["analyze", "read", "velocity_field", "flux", "intruder", "force_ring", "ramp"]
