"""shakebox: granular dynamics in a vibrated box (Pöschel & Herrmann 1995).

    run(config, output, overrides={}, threads=1)  -> summary dict (as `shakebox run --json`)
    Simulation(config, overrides={}, threads=1)   -> step(n), advance(seconds), numpy state
    Trajectory(path)                              -> lazy frames: t.position[k], t.position[a:b]
    shakebox.analysis                             -> velocity_field, flux, intruder, force_ring, ...

Reference: docs/python.md.
"""
from ._shakebox import (  # noqa: F401
    AnalysisError,
    ConfigError,
    Error,
    FrameSeries,
    RunFailure,
    Simulation,
    Trajectory,
    TrajectoryError,
    __version__,
    engine_revision,
    git_version,
    run,
)
from . import analysis  # noqa: F401

__all__ = [
    "run", "Simulation", "Trajectory", "FrameSeries", "analysis",
    "Error", "ConfigError", "TrajectoryError", "AnalysisError", "RunFailure",
]
