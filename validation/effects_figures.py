#!/usr/bin/env python3
"""Figures of the effect library (docs/effects.md): for every teaching case of an effect, the
base curve (the effect off) against the effect at the case's strength and at a second one.

    /usr/bin/python3 validation/effects_figures.py [--afmshell build/afmshell] [--work /tmp/afm_effects]

Writes docs/figures/effects_<effect>.png. Curves: `afmshell curve` with the Odeint integrator
and 40 points (the figures show the shape, the tests hold the numbers). Measurement effects are
plotted in the instrument's axes (delta_measured_m, force_measured_N).
"""
import argparse
import csv
import os
import re
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

# effect: (teaching case, section, key, [the case's value, a second value] as case-file text)
EFFECTS = {
    "plastic_bending": ("teaching_plastic_bending", "effects", "yield_stress", ['"10 MPa"', '"20 MPa"']),
    "prestress": ("teaching_prestress", "effects", "prestretch", ["1.01", "1.005"]),
    "gas_leakage": ("teaching_gas_leakage", "fluid", "polytropic_exponent", ["0.3", "0"]),
    "drainage": ("teaching_drainage", "effects", "drainage_compliance", ['"0.01 um^3/Pa"', '"0.003 um^3/Pa"']),
    "cantilever_compliance": ("teaching_cantilever_compliance", "effects", "cantilever_stiffness", ['"0.5 N/m"', '"0.2 N/m"']),
    "contact_offset": ("teaching_contact_offset", "effects", "contact_offset", ['"10 nm"', '"-10 nm"']),
    "force_baseline": ("teaching_force_baseline", "effects", "force_offset", ['"1 nN"', '"-1 nN"']),
    "sensitivity_scale": ("teaching_sensitivity_scale", "effects", "sensitivity_scale", ["1.15", "0.85"]),
}
BASE = {"gas_leakage": "1.07"}  # the off value where the key stays in the file


def case_text(stem, section, key, value, base=False):
    """The teaching case with `key` set to `value` (None: removed) in [section]; base: every
    [effects] key removed (the base model)."""
    with open(os.path.join(ROOT, "cases", stem + ".toml")) as f:
        lines = f.read().splitlines()
    out, current, done = [], None, False
    for line in lines:
        m = re.match(r"^\[(\w+)\]", line)
        if m:
            current = m.group(1)
        if base and current == "effects" and re.match(r"^\w+\s*=", line):
            continue
        if current == section and re.match(r"^%s\s*=" % re.escape(key), line):
            if value is not None:
                out.append("%s = %s" % (key, value))
            done = True
            continue
        if re.match(r"^points\s*=", line):
            line = "points = 40"
        out.append(line)
    if not done and value is not None and not base:
        raise SystemExit("%s: no %s in [%s]" % (stem, key, section))
    return "\n".join(out) + "\n"


def run(afm, work, tag, text):
    os.makedirs(work, exist_ok=True)
    toml = os.path.join(work, tag + ".toml")
    with open(toml, "w") as f:
        f.write(text)
    out = os.path.join(work, tag)
    cmd = [afm, "curve", toml, "--out", out, "--no-plot", "--integrator", "odeint", "--quiet"]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode not in (0, 3):
        raise SystemExit("failed: %s\n%s" % (" ".join(cmd), r.stderr))
    with open(os.path.join(out, "curve.csv")) as f:
        rows = list(csv.DictReader(f))
    xk = "delta_measured_m" if "delta_measured_m" in rows[0] else "delta_c_m"
    fk = "force_measured_N" if "force_measured_N" in rows[0] else "force_N"
    return [float(r[xk]) * 1e9 for r in rows], [float(r[fk]) * 1e9 for r in rows], r.returncode == 3


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--afmshell", default=os.path.join(ROOT, "build", "afmshell"))
    ap.add_argument("--work", default="/tmp/afm_effects")
    ap.add_argument("--only", default="", help="comma-separated effect names")
    args = ap.parse_args()
    figdir = os.path.join(ROOT, "docs", "figures")
    os.makedirs(figdir, exist_ok=True)
    for name, (stem, section, key, values) in EFFECTS.items():
        if args.only and name not in args.only.split(","):
            continue
        fig, ax = plt.subplots(figsize=(5.5, 4))
        x, F, short = run(args.afmshell, args.work, name + "_base", case_text(stem, section, key, BASE.get(name), base=True))
        ax.plot(x, F, "k-", label="base (effect off)" + (" [stopped early]" if short else ""))
        for v, style in zip(values, ["C0-", "C1--"]):
            tag = name + "_" + re.sub(r"[^\w.-]", "", v)
            x, F, short = run(args.afmshell, args.work, tag, case_text(stem, section, key, v))
            ax.plot(x, F, style, label="%s = %s%s" % (key, v.strip('"'), " [stopped early]" if short else ""))
        measured = section == "effects" and name in ("cantilever_compliance", "contact_offset", "force_baseline",
                                                     "sensitivity_scale")
        ax.set_xlabel("Delta measured [nm]" if measured else "Delta_C [nm]")
        ax.set_ylabel("F measured [nN]" if measured else "F [nN]")
        ax.set_title("%s (cases/%s.toml)" % (name, stem), fontsize=9)
        ax.legend(fontsize=8)
        ax.grid(alpha=0.3)
        fig.tight_layout()
        path = os.path.join(figdir, "effects_%s.png" % name)
        fig.savefig(path, dpi=110)
        plt.close(fig)
        print("wrote", path, flush=True)


if __name__ == "__main__":
    sys.exit(main())
