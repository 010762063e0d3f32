"""examples/flux.py runs end to end (on a small box, to stay quick)."""
import os
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_flux_example_draws_the_curve(tmp_path):
    out = tmp_path / "flux-out"
    result = subprocess.run(
        [sys.executable, str(ROOT / "examples" / "flux.py"), "-o", str(out), "--grains", "120",
         "--width-cm", "20", "--settle-s", "0.5", "--skip", "1", "--periods", "3"],
        capture_output=True, text=True, env=os.environ)
    assert result.returncode == 0, result.stderr
    assert "peak Φ" in result.stdout
    png = out / "flux_f3.0.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert png.stat().st_size > 10000
