"""shakebox.Trajectory: lazy frames, per-particle data, observables, the
stored config, and files cut short or never closed."""
import shutil
import tomllib

import numpy as np
import pytest

import shakebox
from conftest import cli


@pytest.fixture(scope="module")
def t(cli_trajectory):
    return shakebox.Trajectory(cli_trajectory)


def test_shapes_and_lazy_indexing(t):
    n = t.n_particles
    assert len(t) == t.n_frames == 25
    assert t.position.shape == (25, n, 2)
    assert t.position[0].shape == (n, 2)
    assert t.position[3:7].shape == (4, n, 2)
    assert t.omega[2].shape == (n,)
    assert t.omega[::6].shape == (5, n)
    assert np.array_equal(t.position[3:7][1], t.position[4])
    assert np.array_equal(t.position[-1], t.position[24])
    assert np.array_equal(t.velocity[[0, 24, 3]][2], t.velocity[3])
    assert np.array_equal(t.force[np.int64(5)], t.force[5])
    assert np.asarray(t.angle).shape == (25, n)
    with pytest.raises(IndexError, match="frame 25 is out of range.*25 complete frames"):
        t.position[25]
    assert t.time.shape == (25,) and t.step.shape == (25,)
    assert t.time[0] == 0.0
    assert t.time[4] == pytest.approx(1.0 / 3.0, abs=1e-4)  # 4 frames a period at 3 Hz


def test_particles_config_and_observables(t, small_toml):
    n = t.n_particles
    assert t.radius.shape == (n,) and t.species.shape == (n,) and t.mass.shape == (n,)
    assert set(np.unique(t.species)) == {0, 1, 2}
    assert t.frames_per_period == 4
    assert t.box_width_cm == 16.0
    assert t.dt == 5e-5 and t.seed == 7
    assert t.config == tomllib.loads(t.config_toml)
    assert t.config["box"]["frequency_hz"] == 3.0
    assert t.config["grains"]["count"] == 60
    obs = t.observables
    for name in ("box_offset", "box_velocity", "drive_phase", "drive_frequency",
                 "intruder_position", "kinetic_energy", "potential_energy", "energy_audit"):
        assert name in obs, name
    assert obs["box_offset"]["value"].shape == (25,)
    assert obs["box_offset"]["unit"] == "cm"
    assert obs["intruder_position"]["value"].shape[1] == 2
    assert np.array_equal(t.observable("drive_frequency")["value"], obs["drive_frequency"]["value"])
    with pytest.raises(KeyError, match="known: box_offset"):
        t.observable("nope")
    assert t.file_state["closed_by_writer"] and not t.file_state["cut_short"]


def test_the_frames_are_those_inspect_counts(t, cli_trajectory):
    out = cli("inspect", cli_trajectory).stdout
    assert "25 frames" in out or "frames: 25" in out, out


def test_a_file_cut_short_reads_up_to_its_last_complete_frame(t, cli_trajectory, tmp_path):
    cut = tmp_path / "cut.h5"
    shutil.copy(cli_trajectory, cut)
    size = cut.stat().st_size
    with open(cut, "r+b") as f:
        f.truncate(int(size * 0.6))
    c = shakebox.Trajectory(cut)
    assert c.file_state["cut_short"]
    assert 0 < c.n_frames < t.n_frames
    k = c.n_frames - 1
    assert np.array_equal(c.position[k], t.position[k])
    assert np.array_equal(c.position[:], t.position[: c.n_frames])
    with pytest.raises(IndexError):
        c.position[c.n_frames]


def test_a_killed_run_reads_back(tmp_path, small_toml):
    import subprocess, time, os, signal
    from conftest import BINARY
    out = tmp_path / "killed.h5"
    proc = subprocess.Popen([BINARY, "run", str(small_toml), "-o", str(out), "-q",
                             "--set", "run.duration_s=100"])
    deadline = time.time() + 60
    while time.time() < deadline:
        time.sleep(0.2)
        if out.exists():
            try:
                if shakebox.Trajectory(out).n_frames >= 3:
                    break
            except shakebox.TrajectoryError:
                pass
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    k = shakebox.Trajectory(out)
    assert not k.file_state["closed_by_writer"]
    assert k.n_frames >= 3
    assert k.position[k.n_frames - 1].shape == (k.n_particles, 2)


def test_unreadable_files_raise_trajectory_error(tmp_path):
    junk = tmp_path / "junk.h5"
    junk.write_text("not hdf5")
    with pytest.raises(shakebox.TrajectoryError, match="junk.h5"):
        shakebox.Trajectory(junk)
    with pytest.raises(OSError):
        shakebox.Trajectory(tmp_path / "missing.h5")
