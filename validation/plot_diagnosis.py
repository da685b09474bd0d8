#!/usr/bin/env python3
"""Draws DIR/diagnosis.png from DIR/diagnosis.csv and diagnosis.json (afmshell diagnose)."""
import csv
import json
import os
import sys

import matplotlib
matplotlib.use("Agg")
import matplotlib.pyplot as plt


def column(rows, name):
    return [float(r[name]) if r[name] != "" else float("nan") for r in rows]


def main(folder):
    with open(os.path.join(folder, "diagnosis.csv")) as f:
        rows = list(csv.DictReader(f))
    with open(os.path.join(folder, "diagnosis.json")) as f:
        info = json.load(f)
    x = [v * 1e9 for v in column(rows, "delta_c_m")]
    F, base, corr = column(rows, "force_N"), column(rows, "base_N"), column(rows, "corrected_N")
    nN = lambda v: [u * 1e9 for u in v]
    top = next((r["effect"] for r in info["ranking"] if r.get("status") not in ("skipped", "failed")), "top candidate")
    label = info["verdict"] if info["verdict"] not in ("none", "unexplained") else top
    fig, (a, b) = plt.subplots(2, 1, figsize=(7, 7), sharex=True, gridspec_kw={"height_ratios": [2, 1]})
    a.plot(x, nN(F), ".", ms=3, color="0.4", label="data")
    a.plot(x, nN(base), "-", color="C0", label="base fit")
    a.plot(x, nN(corr), "--", color="C3", label="with " + label)
    a.set_ylabel("F [nN]")
    a.legend()
    a.set_title("verdict: " + info["verdict"])
    b.plot(x, [(f - m) * 1e9 for f, m in zip(F, base)], ".", ms=3, color="C0", label="base")
    b.plot(x, [(f - m) * 1e9 for f, m in zip(F, corr)], ".", ms=3, color="C3", label=label)
    s = info.get("noise_floor_N") or 0
    b.axhspan(-s * 1e9, s * 1e9, color="0.9", label="noise floor")
    gap = info["gap"]
    if gap.get("onset_m") is not None:
        b.axvspan(gap["range_m"][0] * 1e9, gap["range_m"][1] * 1e9, color="C1", alpha=0.15, label="gap")
        a.axvspan(gap["range_m"][0] * 1e9, gap["range_m"][1] * 1e9, color="C1", alpha=0.15)
    b.set_xlabel("Delta_C [nm]")
    b.set_ylabel("residual [nN]")
    b.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(folder, "diagnosis.png"), dpi=110)


if __name__ == "__main__":
    main(sys.argv[1])
