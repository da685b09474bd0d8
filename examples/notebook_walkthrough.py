#!/usr/bin/env python3
"""afmshell from a notebook, as a plain script (docs/python.md).

Simulates the Definity microbubble of the paper's Fig. 7, writes it as a "measured" two-column
CSV with noise, estimates and fits the bending modulus back from it, diagnoses what is left
between model and data, reads an instrument file, and draws the curve, the fit, a hand-made
sweep over kb (curves on threads: the module releases the GIL while it solves) and the same
sweep as afmshell.sweep runs it. Figures and files go to --out (default out/walkthrough).

    PYTHONPATH=build/python python3 examples/notebook_walkthrough.py [--out DIR] [--quick]
"""
import argparse
import concurrent.futures
import pathlib

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import afmshell  # noqa: E402

ROOT = pathlib.Path(__file__).resolve().parents[1]

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--out", default="out/walkthrough", help="output folder")
parser.add_argument("--quick", action="store_true", help="fewer points (the test suite's run)")
args = parser.parse_args()
out = pathlib.Path(args.out)
out.mkdir(parents=True, exist_ok=True)
points = 12 if args.quick else 60  # per model curve; the "measurement" has twice as many

# 1. A case from its file, and one key changed by name (SI or a quantity string).
case = afmshell.Case.from_file(str(ROOT / "cases" / "definity_fig7.toml"))
print(case, "keys:", ", ".join(case.keys()))

# 2. Its curve: numpy arrays named as curve.csv's columns, and the run's metadata.
c = afmshell.curve(case, points=2 * points, integrator="odeint", max_deformation="200 nm")
meta = c["metadata"]
print(f"curve: {len(c['delta_c_m'])} points, {meta['status']}, {meta['seconds']:.2f} s, "
      f"F_max = {c['force_N'].max() * 1e9:.3f} nN")

# 3. A "measurement": the curve with 1% noise of F_max, as a two-column CSV in nm and nN.
rng = np.random.default_rng(7)
noise = 0.01 * c["force_N"].max()
measured_force = c["force_N"] + rng.normal(0.0, noise, c["force_N"].size)
data = out / "measured.csv"
with open(data, "w") as f:
    f.write("delta_c_nm,force_nN\n")
    for d, F in zip(c["delta_c_m"], measured_force):
        f.write(f"{d * 1e9:.6f},{F * 1e9:.6f}\n")

# 4. The paper's estimators, then the full-model fit of kb from a wrong start.
est = afmshell.estimate(str(data), case)
print("estimate:", est["route"], est["status"],
      {k: v["value"] for k, v in est.items() if isinstance(v, dict) and "value" in v})
start = case.copy()
start.set("bending_modulus", "9e-16 N*m")
fit = afmshell.fit(str(data), start, free=["bending_modulus"], start="case", points=15 if args.quick else 40,
                   integrator="odeint")
kb = fit["bending_modulus"]
print(f"fit: {fit['status']}, kb = {kb['value']:.4g} +- {kb['stderr'] or float('nan'):.2g} N m (true 5.8e-16), "
      f"R^2 = {fit['r2']:.5f}, {fit['curves']} curves")

fig, (top, bottom) = plt.subplots(2, 1, sharex=True, figsize=(6, 6), height_ratios=[3, 1])
rows = fit["rows"]
top.plot(rows["delta_c_m"] * 1e9, rows["force_N"] * 1e9, ".", label="measured (1% noise)")
top.plot(rows["delta_c_m"] * 1e9, rows["model_N"] * 1e9, "-", label=f"fit: kb = {kb['value']:.3g} N m")
top.set_ylabel("F [nN]")
top.legend()
bottom.plot(rows["delta_c_m"] * 1e9, rows["residual_N"] * 1e12, ".")
bottom.set_xlabel(r"$\Delta_C$ [nm]")
bottom.set_ylabel("residual [pN]")
fig.tight_layout()
fig.savefig(out / "fit.png", dpi=120)

# 5. The gap diagnosis (afmshell diagnose): is anything left that an effect of the library
#    explains? Here the measurement effects only (no new solves of their own); the full library
#    (physical effects too) takes minutes.
quick = dict(free=["bending_modulus"], exclude=["cantilever_compliance", "sensitivity_scale"], points=8,
             max_iterations=10) if args.quick else dict(points=20)
diagnosis = afmshell.diagnose(str(data), case, measurement_only=True, integrator="odeint", **quick)
print(f"diagnosis: {diagnosis['verdict']} ({diagnosis['verdict_reason']})")
for cand in diagnosis["ranking"]:
    if cand["status"] != "skipped":
        print(f"  {cand['effect']:22s} {cand['status']:14s} delta AIC {cand['delta_aic']:8.2f}  LRT p {cand['lrt_p']:.2g}")

# 6. An instrument file (afmshell import): the columns it carries, in SI.
raw = afmshell.import_file(str(ROOT / "tests" / "data" / "import" / "curve.jpk-force"))
print(f"import: {raw['metadata']['format']}, {raw['metadata']['points']} points, "
      f"k = {raw['metadata']['spring_constant_N_per_m']} N/m, columns "
      + ", ".join(k for k in raw if k not in ("segment", "metadata")))

# 7. A small sweep over kb by hand, on threads.
kbs = [2.9e-16, 5.8e-16, 1.16e-15]


def one(kb_value):
    k = case.copy()
    k.set("bending_modulus", kb_value)
    return kb_value, afmshell.curve(k, points=points, integrator="odeint", max_deformation="200 nm")


with concurrent.futures.ThreadPoolExecutor(max_workers=2) as pool:
    sweep = list(pool.map(one, kbs))
fig, ax = plt.subplots(figsize=(6, 4))
ax.plot(c["delta_c_m"] * 1e9, c["force_N"] * 1e9, "k.", label="Definity (Fig. 7 case)")
for kb_value, s in sweep:
    ax.plot(s["delta_c_m"] * 1e9, s["force_N"] * 1e9, "-", label=f"kb = {kb_value:.2g} N m")
ax.set_xlabel(r"$\Delta_C$ [nm]")
ax.set_ylabel("F [nN]")
ax.legend()
fig.tight_layout()
fig.savefig(out / "curve.png", dpi=120)

# 8. The same sweep as `afmshell sweep` runs it: its table (sweep.csv's columns) as arrays, each
#    point's curve, on the sweep's own threads.
table = afmshell.sweep(case, vary="bending_modulus=2.9e-16:1.16e-15:3:log", at="100nm", threads=2, points=points,
                       integrator="odeint", max_deformation="200 nm")
print("sweep:", ", ".join(f"kb = {k:.3g}: {s}, {r}, F(100 nm) = {F * 1e9:.3f} nN" for k, s, r, F in
                          zip(table["bending_modulus"], table["status"], table["regime"], table["F_at_100nm_N"])))
fig, (left, right) = plt.subplots(1, 2, figsize=(9, 4))
for kb_value, point in zip(table["bending_modulus"], table["curves"]):
    left.plot(point["delta_c_m"] * 1e9, point["force_N"] * 1e9, "-", label=f"kb = {kb_value:.2g} N m")
left.set_xlabel(r"$\Delta_C$ [nm]")
left.set_ylabel("F [nN]")
left.legend()
right.loglog(table["bending_modulus"], table["F_at_100nm_N"] * 1e9, "o-")
right.set_xlabel("kb [N m]")
right.set_ylabel(r"F at $\Delta_C$ = 100 nm [nN]")
fig.tight_layout()
fig.savefig(out / "sweep.png", dpi=120)
print(f"wrote {out}/measured.csv, curve.png, fit.png, sweep.png")
