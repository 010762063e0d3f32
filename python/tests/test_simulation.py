"""shakebox.Simulation: the CLI's engine stepped from Python, to the bit."""
import numpy as np
import pytest

import shakebox
from conftest import SMALL


@pytest.fixture(scope="module")
def trajectory(cli_trajectory):
    return shakebox.Trajectory(cli_trajectory)


def test_states_are_the_cli_trajectorys_bytes(trajectory, small_toml):
    sim = shakebox.Simulation(small_toml)
    assert sim.step_count == 0 and sim.time == 0.0
    for k in (0, 1, 5, 24):
        sim.step(int(trajectory.step[k]) - sim.step_count)
        assert sim.time == trajectory.time[k]
        assert sim.positions.tobytes() == trajectory.position[k].tobytes(), k
        assert sim.velocities.tobytes() == trajectory.velocity[k].tobytes(), k
        assert sim.omegas.tobytes() == trajectory.omega[k].tobytes(), k
        assert sim.angles.tobytes() == trajectory.angle[k].tobytes(), k
        assert sim.contact_forces.tobytes() == trajectory.force[k].tobytes(), k
        assert sim.box_offset == trajectory.observables["box_offset"]["value"][k]


def test_particle_arrays(trajectory, small_toml):
    sim = shakebox.Simulation(small_toml, {"run.settle_s": 0.0})
    n = sim.n_particles
    assert n == trajectory.n_particles
    assert sim.positions.shape == (n, 2) and sim.positions.dtype == np.float64
    assert sim.omegas.shape == (n,)
    assert np.array_equal(sim.radii, trajectory.radius)
    assert np.array_equal(sim.species, trajectory.species)
    assert sim.species.dtype == np.int32
    assert np.count_nonzero(sim.species == 1) == 1
    assert sim.settle["steps"] == 0
    assert sim.config["box"]["width_cm"] == 16.0
    # Copies: changing one does not change the simulation.
    p = sim.positions
    p[:] = 0.0
    assert np.any(sim.positions != 0.0)


def test_advance_takes_whole_steps_and_the_box_moves(small_toml):
    sim = shakebox.Simulation(small_toml, {"run.settle_s": 0.0})
    assert sim.advance(0.25 / 3.0) == 1667  # a quarter period at dt = 5e-5 s
    assert sim.step_count == 1667
    assert sim.time == pytest.approx(1667 * 5e-5)
    # y_box = A sin(2 pi f t): near the top of its stroke.
    assert sim.box_offset == pytest.approx(2.0 * np.sin(2 * np.pi * 3.0 * sim.time))
    assert sim.box_offset > 1.99
    e = sim.energies
    assert e["kinetic_translational_erg"] > 0.0


def test_bad_input(small_toml):
    with pytest.raises(shakebox.ConfigError, match="grains.count"):
        shakebox.Simulation(small_toml, {"grains.count": -1})
    sim = shakebox.Simulation(small_toml, {"run.settle_s": 0.0})
    with pytest.raises(ValueError, match="steps must be >= 0"):
        sim.step(-1)
    with pytest.raises(ValueError, match="seconds"):
        sim.advance(float("nan"))
