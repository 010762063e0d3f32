"""shakebox.run: the CLI's run, its summary and its errors."""
import json
import os

import pytest

import shakebox
from conftest import SMALL, cli


def test_import_and_version_match_the_cli():
    lines = cli("--version").stdout.strip().splitlines()
    assert lines[0] == f"shakebox {shakebox.__version__} ({shakebox.git_version})"
    # The second line says whether MPI is built in (docs/mpi.md).
    assert lines[1].startswith("MPI: ")


def test_run_from_a_dict_returns_the_summary(tmp_path):
    out = tmp_path / "dict.h5"
    summary = shakebox.run(SMALL, out)
    assert out.exists()
    assert summary["output"] == str(out)
    assert summary["grains"] == 60
    assert summary["intruder"] is True
    assert summary["particles"] == summary["grains"] + 1 + summary["walls"]
    # 2 s at 3 Hz, 4 frames a period, the first at t = 0.
    assert summary["frames"] == 25
    assert summary["shake_steps"] == 40000
    assert summary["failure"] == ""
    assert not summary["interrupted"]


def test_dict_and_toml_give_the_same_bytes(tmp_path, small_toml):
    a, b = tmp_path / "a.h5", tmp_path / "b.h5"
    shakebox.run(SMALL, a)
    shakebox.run(small_toml, b)
    ta, tb = shakebox.Trajectory(a), shakebox.Trajectory(b)
    assert ta.position[-1].tobytes() == tb.position[-1].tobytes()


def test_summary_has_the_keys_and_values_of_run_json(tmp_path, small_toml):
    py_out, cli_out = tmp_path / "py.h5", tmp_path / "cli.h5"
    summary = shakebox.run(small_toml, py_out, {"run.duration_s": 0.5})
    printed = cli("run", small_toml, "-o", cli_out, "--set", "run.duration_s=0.5", "--json")
    cli_summary = json.loads(printed.stdout)
    assert set(cli_summary) == set(summary)
    for key in ("particles", "grains", "walls", "frames", "shake_steps", "settle_steps",
                "settled", "max_overlap_ratio", "wall_work_erg", "balance_error_erg"):
        assert cli_summary[key] == summary[key], key


def test_overrides_apply_as_set_does(tmp_path, small_toml):
    summary = shakebox.run(small_toml, tmp_path / "o.h5",
                           {"run.duration_s": 1.0, "output.forces": False, "grains.count": 50})
    assert summary["grains"] == 50
    assert summary["frames"] == 13
    t = shakebox.Trajectory(tmp_path / "o.h5")
    with pytest.raises(shakebox.TrajectoryError, match="force"):
        t.force


def cli_error(*args):
    """The message the CLI prints for bad input (exit 2), without its prefix."""
    result = cli(*args, check=False)
    assert result.returncode == 2, result.stderr
    line = [l for l in result.stderr.splitlines() if "error:" in l][-1]
    return line.split("error: ", 1)[1]


@pytest.mark.parametrize("toml, overrides, sets", [
    ("[box]\nfrequency = 3.0\n", {}, []),
    ("[grains]\ncount = 1000000000\n", {}, []),
    ("[box]\nwidth_cm = 'wide'\n", {}, []),
    ("[box\n", {}, []),
    ("", {"box.width_cm": -3.0}, ["--set", "box.width_cm=-3.0"]),
    ("", {"box.frequencyhz": 3.0}, ["--set", "box.frequencyhz=3.0"]),
    ("", {"width_cm": 3.0}, ["--set", "width_cm=3.0"]),
])
def test_bad_config_raises_the_cli_message(tmp_path, toml, overrides, sets):
    config = tmp_path / "bad.toml"
    config.write_text(toml)
    out = tmp_path / "never.h5"
    expected = cli_error("run", config, "-o", out, *sets)
    with pytest.raises(shakebox.ConfigError) as error:
        shakebox.run(config, out, overrides)
    assert str(error.value) == expected
    assert isinstance(error.value, ValueError)
    assert not out.exists()


def test_missing_config_and_unwritable_output_raise_the_cli_message(tmp_path, small_toml):
    missing = tmp_path / "nowhere.toml"
    with pytest.raises(shakebox.ConfigError) as error:
        shakebox.run(missing, tmp_path / "x.h5")
    assert str(error.value) == cli_error("run", missing, "-o", tmp_path / "x.h5")
    unwritable = tmp_path / "no_folder" / "x.h5"
    with pytest.raises(shakebox.Error) as error:
        shakebox.run(small_toml, unwritable)
    assert str(error.value) == cli_error("run", small_toml, "-o", unwritable)


def test_a_dict_entry_toml_cannot_hold_names_it(tmp_path):
    with pytest.raises(shakebox.ConfigError, match=r"\[box\] width_cm.*list"):
        shakebox.run({"box": {"width_cm": [1, 2]}}, tmp_path / "x.h5")
    with pytest.raises(shakebox.ConfigError, match="'box' must be a section"):
        shakebox.run({"box": 3}, tmp_path / "x.h5")
    with pytest.raises(shakebox.ConfigError, match="unknown key 'frequency' in \\[box\\]"):
        shakebox.run({"box": {"frequency": 3.0}}, tmp_path / "x.h5")


def test_a_run_that_goes_wrong_raises_run_failure_with_the_summary(tmp_path):
    # 2e5 cm/s covers 10 cm a step: the grain jumps over the wall.
    csv = tmp_path / "escape.csv"
    csv.write_text("5,5,0,0,0,1.0,grain\n7,5,200000,0,0,1.0,grain\n")
    config = {"box": {"width_cm": 10.0}, "grains": {"count": 2},
              "run": {"settle_s": 0.0, "duration_s": 0.1}, "initial": {"csv": str(csv)}}
    out = tmp_path / "escape.h5"
    with pytest.raises(shakebox.RunFailure, match="left the box") as error:
        shakebox.run(config, out)
    assert "left the box" in error.value.summary["failure"]
    # The trajectory is closed and readable up to the failure.
    assert shakebox.Trajectory(out).n_frames == error.value.summary["frames"]


def test_an_exception_in_progress_stops_the_run_and_is_raised(tmp_path):
    def stop(p):
        if p["stage"] == "shaking":
            raise KeyboardInterrupt
    out = tmp_path / "stopped.h5"
    with pytest.raises(KeyboardInterrupt):
        shakebox.run(SMALL, out, {"run.duration_s": 5.0}, progress=stop)
    t = shakebox.Trajectory(out)
    assert 0 < t.n_frames < 61
    assert t.file_state["closed_by_writer"]
