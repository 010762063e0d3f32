#!/usr/bin/python3
"""Fig. 3's 3.0 Hz curve from Python: the convective flux Φ(D) of the paper's
box (950 grains, W = 60 cm, A = 2 cm) shaken at f = 3.0 Hz without the
intruder, averaged over `--periods` periods after `--skip`, drawn with
matplotlib. The run and the measurement are shakebox's own (shakebox.run,
shakebox.analysis.flux); this script only sets them up and plots.

    PYTHONPATH=build/python /usr/bin/python3 examples/flux.py -o flux-out

Defaults are the quick profile's window (5 periods skipped, 15 averaged; one
seed, so read the curve as one run, not an ensemble). About a minute on one
core of a 2-core machine.
"""
import argparse
import os
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")  # files, no display
import matplotlib.pyplot as plt  # noqa: E402

import shakebox  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parent.parent
BASE = ROOT / "figures" / "recipes" / "base.toml"  # the paper's system


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("-o", "--output", default="flux-out", help="folder for the trajectory and plot")
    p.add_argument("--frequency-hz", type=float, default=3.0)
    p.add_argument("--skip", type=int, default=5, help="periods skipped as transient")
    p.add_argument("--periods", type=int, default=15, help="periods averaged")
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--threads", type=int, default=1)
    # Only to try the script quickly on a smaller box (not the paper's).
    p.add_argument("--grains", type=int, help=argparse.SUPPRESS)
    p.add_argument("--width-cm", type=float, help=argparse.SUPPRESS)
    p.add_argument("--settle-s", type=float, help=argparse.SUPPRESS)
    a = p.parse_args()

    out = pathlib.Path(a.output)
    out.mkdir(parents=True, exist_ok=True)
    f = a.frequency_hz
    overrides = {
        "box.frequency_hz": f,
        "run.seed": a.seed,
        # One period more than the window: the flux counts crossings between strobes.
        "run.duration_s": (a.skip + a.periods + 1) / f,
        "output.frames_per_period": 8,
    }
    if a.grains:
        overrides["grains.count"] = a.grains
    if a.width_cm:
        overrides["box.width_cm"] = a.width_cm
    if a.settle_s is not None:
        overrides["run.settle_s"] = a.settle_s
    trajectory = out / f"f{f:.1f}.h5"
    print(f"flux.py: running {BASE.name} at f = {f} Hz for {overrides['run.duration_s']:.2f} s "
          f"-> {trajectory}", file=sys.stderr)
    summary = shakebox.run(BASE, trajectory, overrides, threads=a.threads)
    print(f"flux.py: {summary['grains']} grains, {summary['frames']} frames, "
          f"{summary['wall_seconds']:.1f} s wall", file=sys.stderr)

    flux = shakebox.analysis.flux(trajectory, from_period=a.skip, periods=a.periods)
    d = flux["height_cm"]
    phi = flux["phi_particles_per_period"]
    err = flux["phi_stderr_particles_per_period"]
    peak = phi.argmax()
    print(f"flux.py: peak Φ = {phi[peak]:.3g} ± {err[peak]:.2g} particles/period at D = "
          f"{d[peak]:.1f} cm (surface {flux['surface']['mean_cm']:.1f} cm; "
          f"{flux['periods']} periods, one run)")

    fig, ax = plt.subplots(figsize=(7, 4), dpi=120)
    ax.axhline(0.0, color="0.6", lw=0.8)
    if flux["has_stderr"]:
        ax.fill_between(d, phi - err, phi + err, color="C0", alpha=0.25, lw=0,
                        label=f"standard error over {flux['blocks']} blocks")
    ax.plot(d, phi, color="C0", lw=1.6, label="no intruder")
    ax.axvline(flux["surface"]["mean_cm"], color="0.5", ls="--", lw=0.8, label="surface")
    ax.set_xlabel("D (cm)")
    ax.set_ylabel("Φ (particles/period)")
    ax.set_title(f"Fig. 3, f = {f:.1f} Hz: convective flux Φ(D) "
                 f"({flux['periods']} periods after {a.skip})")
    ax.legend(frameon=False, fontsize=8)
    fig.tight_layout()
    png = out / f"flux_f{f:.1f}.png"
    fig.savefig(png)
    print(f"flux.py: -> {png}")


if __name__ == "__main__":
    main()
