"""shakebox.analysis: the C++ analysis on a trajectory, the same numbers as
`shakebox analyze` writes."""
import numpy as np
import pytest

import shakebox
from conftest import cli

WINDOW = {"from_period": 1, "periods": 4}


@pytest.fixture(scope="module")
def cli_analysis(cli_trajectory, tmp_path_factory):
    out = tmp_path_factory.mktemp("analysis") / "small_analysis.h5"
    cli("analyze", cli_trajectory, "-o", out, "--from-period", 1, "--periods", 4, "-q")
    return shakebox.analysis.read(out)


def test_velocity_field_is_the_clis(cli_trajectory, cli_analysis):
    v = shakebox.analysis.velocity_field(cli_trajectory, **WINDOW)
    ref = cli_analysis["velocity_field"]
    ny, nx = len(v["y_edges_cm"]) - 1, len(v["x_edges_cm"]) - 1
    assert v["vx_cm_per_s"].shape == (ny, nx)
    assert v["mask"].dtype == bool
    for key in ("x_edges_cm", "y_edges_cm", "vx_cm_per_s", "vy_cm_per_s", "count", "mask"):
        assert np.array_equal(v[key], ref[key]), key
    assert v["window"]["periods"] == 4 and v["window"]["first_period"] == 1
    assert np.any(v["count"] > 0)


def test_flux_is_the_clis(cli_trajectory, cli_analysis):
    f = shakebox.analysis.flux(cli_trajectory, **WINDOW)
    ref = cli_analysis["flux"]
    assert f["height_cm"].shape == (80,)
    assert np.array_equal(f["phi_particles_per_period"], ref["phi_particles_per_period"])
    assert np.array_equal(f["j_centre_count"], ref["j_centre_count"])
    assert f["surface"]["mean_cm"] == ref["surface"]["mean_cm"] > 0.0
    assert f["periods"] == 4


def test_flux_says_how_its_bands_were_drawn(cli_trajectory, small_toml, tmp_path):
    walls = shakebox.analysis.flux(cli_trajectory, **WINDOW)
    assert walls["bands_by_flow"] is False and walls["centre_half_width_cm"] > 0.0
    periodic = tmp_path / "periodic.h5"
    cli("run", small_toml, "-o", periodic, "-q", "--set", "box.sides=periodic")
    f = shakebox.analysis.flux(periodic, **WINDOW)
    assert f["bands_by_flow"] is True and f["flow_column_cm"] > 0.0
    out = tmp_path / "periodic_analysis.h5"
    cli("analyze", periodic, "-o", out, "--from-period", 1, "--periods", 4, "-q")
    ref = shakebox.analysis.read(out)["flux"]
    assert ref["bands_by_flow"] is True and ref["flow_column_cm"] == f["flow_column_cm"]


def test_intruder_and_force_ring(cli_trajectory, cli_analysis):
    h = shakebox.analysis.intruder(cli_trajectory, **WINDOW)
    ref = cli_analysis["intruder"]
    assert np.array_equal(h["height_cm"], ref["height_cm"])
    assert h["source"] == "track"
    assert h["rose"] == ref["rose"]
    assert (h["waiting_time_s"] is None) == (not h["rose"])
    ring = shakebox.analysis.force_ring(cli_trajectory, **WINDOW)
    assert ring["whole"]["mean_force_dyn"] == cli_analysis["force_ring"]["whole"]["mean_force_dyn"]
    assert ring["whole"]["mean_force_dyn"] > 0.0
    assert ring["mean_force_dyn"].shape == ring["time_s"].shape


def test_analyze_writes_the_file_and_returns_everything(cli_trajectory, tmp_path):
    out = tmp_path / "a.h5"
    r = shakebox.analysis.analyze(cli_trajectory, out, **WINDOW)
    assert out.exists()
    assert r["ramp"] is None and any("ramp skipped" in n for n in r["notes"])
    assert r["velocity_field"] is not None and r["force_ring"] is not None
    assert r["source_config"]["grains"]["count"] == 60
    again = shakebox.analysis.read(out)
    assert np.array_equal(again["flux"]["phi_particles_per_period"],
                          r["flux"]["phi_particles_per_period"])
    assert r["summary"] and isinstance(r["summary"][0], str)


def test_errors(cli_trajectory, tmp_path):
    with pytest.raises(TypeError, match="unknown analysis option 'period'"):
        shakebox.analysis.flux(cli_trajectory, period=3)
    with pytest.raises(shakebox.AnalysisError, match="unknown measurement 'fluxes'"):
        shakebox.analysis.analyze(cli_trajectory, only="fluxes")
    with pytest.raises(shakebox.AnalysisError, match="ramp"):
        shakebox.analysis.ramp(cli_trajectory)
    with pytest.raises(shakebox.AnalysisError, match="missing.h5"):
        shakebox.analysis.flux(tmp_path / "missing.h5")
