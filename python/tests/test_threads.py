"""Runs on two threads give the bytes of one (ctest gives this file two cores:
the engine's threads spin while they wait for each other)."""
import pytest

import shakebox
from conftest import SMALL


@pytest.fixture(scope="module")
def trajectory(cli_trajectory):
    return shakebox.Trajectory(cli_trajectory)


def test_progress_is_called_and_threads_do_not_change_the_bytes(tmp_path):
    seen = []
    one, two = tmp_path / "one.h5", tmp_path / "two.h5"
    shakebox.run(SMALL, one, {"run.duration_s": 0.5}, threads=1, progress=seen.append)
    assert {p["stage"] for p in seen} == {"settling", "shaking"}
    assert seen[-1]["time_s"] == pytest.approx(0.5, abs=0.05)
    shakebox.run(SMALL, two, {"run.duration_s": 0.5}, threads=2)
    t1, t2 = shakebox.Trajectory(one), shakebox.Trajectory(two)
    assert t1.position[-1].tobytes() == t2.position[-1].tobytes()


def test_a_dict_config_and_threads_give_the_same_bytes(trajectory):
    sim = shakebox.Simulation(SMALL, threads=2)
    sim.step(int(trajectory.step[3]))
    assert sim.threads == 2
    assert sim.positions.tobytes() == trajectory.position[3].tobytes()
