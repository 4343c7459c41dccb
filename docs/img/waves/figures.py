"""The figures of docs/ENVIRONMENT.md's waves section, from fathom's own outputs.

    cargo build --release -p fathom-cli
    python docs/img/waves/figures.py          # needs numpy and matplotlib

1. spectrum.svg: the JONSWAP spectrum of scenes/missions/remus100_waves_depth.toml
   (Hs 1.5 m, Tp 8 s, gamma 3.3), as `fathom gnc wave-spectrum` computes it (MSS's
   waveSpectrum type 7).
2. elevation.svg: that scene's first 120 s under PID: the elevation above the vehicle and
   the wave heave load on it (the CSV's wave_elevation and wave_Z), and the depth.
"""
import csv
import math
import pathlib
import subprocess
import tempfile

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parents[2]
FATHOM = ROOT / "target" / "release" / "fathom"


def spectrum(tmp):
    w0 = 2 * math.pi / 8.0
    inp = tmp / "in.csv"
    with inp.open("w") as f:
        f.write("type,p1,p2,p3,w,S\n")
        for i in range(400):
            f.write(f"7,1.5,{w0!r},3.3,{0.05 + i * 2.95 / 399!r},0\n")
    out = subprocess.run([FATHOM, "gnc", "wave-spectrum", "--input", inp],
                         capture_output=True, text=True, check=True).stdout
    rows = list(csv.DictReader(out.splitlines()))
    w = [float(r["w"]) for r in rows]
    s = [float(r["S"]) for r in rows]
    m0 = sum(0.5 * (s[i] + s[i + 1]) * (w[i + 1] - w[i]) for i in range(len(w) - 1))
    fig, ax = plt.subplots(figsize=(6, 3.2))
    ax.plot(w, s, color="#2878dc")
    ax.axvline(w0, color="grey", lw=0.8, ls="--")
    ax.set_xlabel("w (rad/s)")
    ax.set_ylabel("S(w) (m^2 s)")
    ax.set_title(f"JONSWAP, Hs 1.5 m, Tp 8 s, gamma 3.3: 4 sqrt(m0) = {4 * math.sqrt(m0):.3f} m")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(HERE / "spectrum.svg")


def elevation(tmp):
    out = tmp / "run.csv"
    subprocess.run([FATHOM, "run", ROOT / "scenes/missions/remus100_waves_depth.toml",
                    "--controllers", "pid", "--duration", "120", "--quiet",
                    "-o", tmp / "run.rrd", "--metrics", tmp / "run.json", "--csv", out],
                   check=True)
    rows = list(csv.DictReader(out.open()))
    t = [float(r["t"]) for r in rows]
    col = lambda k: [float(r[k]) for r in rows]  # noqa: E731
    fig, axes = plt.subplots(3, 1, figsize=(6, 5.5), sharex=True)
    for ax, (k, label, colour) in zip(axes, [
        ("wave_elevation", "elevation (m)", "#2878dc"),
        ("wave_Z", "heave load Z (N)", "#e6781e"),
        ("vehicle_z", "depth z (m)", "#3caa50"),
    ]):
        ax.plot(t, col(k), color=colour, lw=1)
        ax.set_ylabel(label, fontsize=8)
        ax.grid(alpha=0.3)
    axes[2].invert_yaxis()
    axes[2].set_xlabel("t (s)")
    axes[0].set_title("REMUS 100 at 3 m, 1.5 m/s, PID: the sea and its loads", fontsize=10)
    fig.tight_layout()
    fig.savefig(HERE / "elevation.svg")


with tempfile.TemporaryDirectory() as d:
    spectrum(pathlib.Path(d))
    elevation(pathlib.Path(d))
print("wrote", HERE / "spectrum.svg", HERE / "elevation.svg")
