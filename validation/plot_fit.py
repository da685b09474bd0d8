#!/usr/bin/python3
"""Plots an afmshell fit directory: the data, the fitted model curve and the residuals.

Usage: plot_fit.py DIR      (reads DIR/fit.csv and DIR/fit.json)
Writes DIR/fit.png: top, F against Delta_C (fitted rows black, rows outside the fit grey, the
model F_model(Delta_C + d0) red); bottom, the residual F_model - F with the noise band.
"""
import csv
import json
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def number(text):
    return float(text) if text != "" else None


def main(d):
    meta = json.load(open(os.path.join(d, "fit.json")))
    with open(os.path.join(d, "fit.csv")) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        print("plot_fit: no rows in", d)
        return 1
    x = [float(r["delta_c_m"]) * 1e9 for r in rows]
    F = [float(r["force_N"]) * 1e9 for r in rows]
    model = [number(r["model_N"]) for r in rows]
    fitted = [r["fitted"] == "1" for r in rows]
    fig, (top, bottom) = plt.subplots(2, 1, figsize=(6.4, 6.0), sharex=True,
                                      gridspec_kw={"height_ratios": [3, 1.3]})
    top.plot([a for a, k in zip(x, fitted) if not k], [b for b, k in zip(F, fitted) if not k], ".",
             color="0.7", ms=3, label="data, not fitted")
    top.plot([a for a, k in zip(x, fitted) if k], [b for b, k in zip(F, fitted) if k], "k.", ms=3, label="data")
    mx = [(a, m * 1e9) for a, m in zip(x, model) if m is not None]
    mx.sort()
    if mx:
        top.plot([a for a, _ in mx], [b for _, b in mx], "r-", lw=1.5, label="model (%s)" % meta["status"])
    label = ", ".join("%s = %.4g" % (k, meta[k]["value"]) for k in meta["free"])
    top.set_title(label, fontsize=8)
    top.set_ylabel("F [nN]")
    top.legend(loc="upper left", fontsize=8)
    top.grid(alpha=0.3)
    res = [(a, (m - b * 1e-9) * 1e9) for a, b, m, k in zip(x, F, model, fitted) if m is not None and k]
    bottom.plot([a for a, _ in res], [b for _, b in res], "k.", ms=3)
    bottom.axhline(0.0, color="r", lw=1)
    noise = meta.get("noise_N")
    if noise:
        bottom.axhspan(-noise * 1e9, noise * 1e9, color="r", alpha=0.1, label="noise (%s)" % meta["noise_source"])
        bottom.legend(loc="upper left", fontsize=7)
    bottom.set_xlabel(r"$\Delta_C$ [nm]")
    bottom.set_ylabel("model - data [nN]")
    bottom.grid(alpha=0.3)
    fig.tight_layout()
    fig.savefig(os.path.join(d, "fit.png"), dpi=120)
    return 0


if __name__ == "__main__":
    if len(sys.argv) != 2:
        print(__doc__)
        sys.exit(2)
    sys.exit(main(sys.argv[1]))
