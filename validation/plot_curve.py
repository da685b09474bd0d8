#!/usr/bin/python3
"""Plots an afmshell curve directory: F against Delta_C with the asymptotes of the paper
(Reissner eqn 13b, pressure-dominated eqn 17b, and for a shell with a thickness Pogorelov eqn 14
and the buckling point of eqn 15), afmshell's buckling point, and the shapes.

Usage: plot_curve.py DIR      (reads DIR/curve.csv, DIR/asymptotes.csv, DIR/metadata.json, DIR/shapes/*.csv)
Writes DIR/curve.png and, when shapes exist, DIR/shapes.png.
"""
import csv
import glob
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: [float(r[k]) for r in rows] for k in rows[0]} if rows else {}


def main(d):
    meta = json.load(open(os.path.join(d, "metadata.json")))
    c = read_csv(os.path.join(d, "curve.csv"))
    if not c:
        print("plot_curve: no points in", d)
        return 1
    shell = meta["case"]["shell"]
    dc = [x * 1e9 for x in c["delta_c_m"]]
    F = [x * 1e9 for x in c["force_N"]]
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    ax.plot(dc, F, "k-", lw=2, label="afmshell (%s)" % meta["solver"]["name"])
    # the laws at the curve's points, evaluated by afmshell (src/model/asymptotes.cpp)
    apath = os.path.join(d, "asymptotes.csv")
    a = read_csv(apath) if os.path.exists(apath) else {}
    if a:
        ad = [x * 1e9 for x in a["delta_c_m"]]
        ax.plot(ad, [x * 1e9 for x in a["reissner_13b_N"]], "b--", lw=1, label="Reissner, eqn (13b)")
        ax.plot(ad, [x * 1e9 for x in a["reissner_cubic_17b_N"]], "g:", lw=1.5, label="Reissner + cubic, eqn (17b)")
    else:
        print("plot_curve: no asymptotes.csv in", d, "(an older afmshell): asymptotes not drawn")
    h = shell.get("thickness_m") or 0.0
    if h > 0 and a:  # eqn (14), Pogorelov, and eqn (15), buckling at Delta = 2.5 h (Delta_C = 5 h)
        ax.plot(ad, [x * 1e9 for x in a["pogorelov_14_N"]], "r--", lw=1, label="Pogorelov, eqn (14)")
        dc15 = meta["asymptotes"]["buckling_delta_c_15_m"] * 1e9
        if dc15 <= max(dc):
            ax.axvline(dc15, color="r", ls=":", lw=0.8, label=r"eqn (15): $\Delta = 2.5\,h$")
    b = meta.get("buckling")
    if b:
        ax.plot([b["delta_c_m"] * 1e9], [b["force_N"] * 1e9], "ro", label="buckling")
    ax.set_ylim(min(0.0, min(F)), 1.3 * max(F))
    ax.set_xlabel(r"$\Delta_C$ [nm]")
    ax.set_ylabel("F [nN]")
    ax.set_title(meta["case"]["name"])
    ax.legend(loc="upper left", fontsize=8)
    ax.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "curve.png"), dpi=120)

    shapes = sorted(glob.glob(os.path.join(d, "shapes", "shape_*.csv")))
    if shapes:
        fig, (a1, a2) = plt.subplots(1, 2, figsize=(9.6, 4.4))
        for s in shapes:
            p = read_csv(s)
            lab = os.path.basename(s)[6:-4].replace("nm", " nm")
            r = [x * 1e6 for x in p["r_m"]]
            z = [x * 1e6 for x in p["z_m"]]
            a1.plot(r + [-x for x in reversed(r)], z + list(reversed(z)), lw=1, label=lab)
            n = len(p["s0"]) // 2 + 1
            a2.plot(r[:n], p["Pi_cantilever_hat"][:n], lw=1, label=lab)
        a1.set_aspect("equal")
        a1.set_xlabel(r"$\sigma$ [$\mu$m]")
        a1.set_ylabel(r"z [$\mu$m]")
        a1.legend(fontsize=7)
        a2.set_xlabel(r"$\sigma$ [$\mu$m]")
        a2.set_ylabel(r"$\hat\Pi$ (cantilever)")
        a2.set_xlim(0, 0.5 * max(r) if r else 1)
        fig.tight_layout()
        fig.savefig(os.path.join(d, "shapes.png"), dpi=120)
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print(__doc__)
        sys.exit(2)
    sys.exit(main(sys.argv[1]))
