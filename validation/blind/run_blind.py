#!/usr/bin/env python3
"""Blind validation of `afmshell diagnose` (issue 13 item 3; docs/diagnosis.md).

Synthetic measurements are generated with the FEM (`afmshell curve --solver fem`, its
approach.csv before contact where the film pulls the shell); the
diagnosis runs the shooting solver and is never told the effect. Each case draws, from its
seed, a shell, an effect and its parameter from the library's physical range, noise of 1-3 %
of F_max and a 20-row baseline before contact; controls carry no effect. Measurement effects are
applied here to the FEM curve by the equations of src/model/measurement_effects.hpp;
physical effects (gas_leakage) need their own FEM curve.

    python3 validation/blind/run_blind.py [--afmshell build/afmshell] [--cases 16] [--seed 1]
        [--loo] [--physical] [--work /tmp/blind]

Writes validation/blind/RESULTS.md and results.json next to this script.
"""
import argparse
import csv
import json
import math
import os
import random
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
SHELLS = {  # name: (case file, has gas, max_deformation override)
    "lipid": ("cases/definity_fig7.toml", True, None),
    "polymer": ("cases/teaching_reissner.toml", False, None),
    "capsule": ("cases/teaching_cubic.toml", False, "600 nm"),  # liquid core, the cubic upturn (16b)
}


def shell_case(work, shell):
    """The shell's case file, with its max_deformation override written into `work`."""
    case, _, reach = SHELLS[shell]
    if not reach:
        return case
    path = os.path.join(work, "shell_%s.toml" % shell)
    with open(os.path.join(ROOT, case)) as f:
        text = "".join('max_deformation = "%s"\n' % reach if l.startswith("max_deformation") else l for l in f)
    with open(path, "w") as f:
        f.write(text)
    return path
EFFECTS = ["none", "cantilever_compliance", "contact_offset", "force_baseline", "sensitivity_scale", "gas_leakage"]


def fem_curve(afm, case, work, tag, extra):
    out = os.path.join(work, "fem_" + tag)
    if not os.path.exists(os.path.join(out, "curve.csv")):
        cmd = [afm, "curve", os.path.join(ROOT, case), "--solver", "fem", "--out", out, "--no-plot"] + extra
        r = subprocess.run(cmd, capture_output=True, text=True)
        if r.returncode != 0:
            raise RuntimeError("FEM curve failed: " + " ".join(cmd) + "\n" + r.stderr)
    with open(os.path.join(out, "curve.csv")) as f:
        rows = list(csv.DictReader(f))
    d = [float(r["delta_c_m"]) for r in rows]
    F = [float(r["force_N"]) for r in rows]
    approach = ([], [])  # the FEM's approach branch (Delta_C < 0), when the film pulls before contact
    if os.path.exists(os.path.join(out, "approach.csv")):
        with open(os.path.join(out, "approach.csv")) as f:
            for r in csv.DictReader(f):
                approach[0].append(float(r["delta_c_m"]))
                approach[1].append(float(r["force_N"]))
    return d, F, approach


def interp(xs, ys, x):
    if x <= xs[0]:
        return ys[0]
    for i in range(1, len(xs)):
        if x <= xs[i]:
            t = (x - xs[i - 1]) / (xs[i] - xs[i - 1])
            return ys[i - 1] + t * (ys[i] - ys[i - 1])
    return None


def draw(rng, effect, dmax, fmax):
    if effect == "cantilever_compliance":  # F_max / k_c = 5-25 % of the largest deformation
        return {"cantilever_stiffness": fmax / (dmax * math.exp(rng.uniform(math.log(0.05), math.log(0.25))))}
    if effect == "contact_offset":
        return {"contact_offset": rng.choice([-1, 1]) * rng.uniform(0.03, 0.08) * dmax}
    if effect == "force_baseline":
        return {"force_offset": rng.choice([-1, 1]) * rng.uniform(0.03, 0.08) * fmax,
                "force_tilt": rng.choice([-1, 1]) * rng.uniform(0.0, 0.05) * fmax / dmax}
    if effect == "sensitivity_scale":
        return {"sensitivity_scale": rng.choice([rng.uniform(0.8, 0.92), rng.uniform(1.08, 1.25)])}
    if effect == "gas_leakage":
        return {"polytropic_exponent": rng.uniform(0.0, 0.5)}
    return {}


def measured(params, d, F):
    k = params.get("cantilever_stiffness")
    dm = d + (F / k if k else 0.0) + params.get("contact_offset", 0.0)
    Fm = params.get("sensitivity_scale", 1.0) * F + params.get("force_offset", 0.0) + params.get("force_tilt", 0.0) * dm
    return dm, Fm


def make_case(afm, work, i, rng, args):
    shell = rng.choice(args.shells.split(","))
    gas = SHELLS[shell][1]
    case = shell_case(work, shell)
    effects = [e for e in EFFECTS if e != "gas_leakage" or (gas and args.physical)]
    effect = "none" if i % 4 == 0 else rng.choice(effects[1:])
    extra = ["--elements", str(args.elements)] if args.elements else []
    d, F, approach = fem_curve(afm, case, work, shell, extra)
    dmax, fmax = d[-1], max(F)
    params = draw(rng, effect, dmax, fmax)
    if effect == "gas_leakage":
        cfile = os.path.join(work, "case_%03d.toml" % i)
        with open(os.path.join(ROOT, case)) as f:
            text = f.read().replace("polytropic_exponent = 1.07", "polytropic_exponent = %.6f" % params["polytropic_exponent"])
        with open(cfile, "w") as f:
            f.write(text)
        d, F, approach = fem_curve(afm, cfile, work, "%s_gas%03d" % (shell, i), extra)
    noise = rng.uniform(0.01, 0.03) * fmax
    rows = []
    top = 0.95 * dmax
    for j in range(20):  # before contact: the FEM's approach branch (F = 0 beyond it, or without one)
        x = -0.1 * dmax * (20 - j) / 20
        f0 = 0.0
        if approach[0] and x >= approach[0][0]:
            f0 = interp(approach[0] + [0.0], approach[1] + [F[0]], x)
        xm, Fm = measured(params, x, f0)
        rows.append((xm, Fm + rng.gauss(0, noise)))
    for j in range(1, 81):
        x = top * j / 80
        f = interp(d, F, x)
        xm, Fm = measured(params, x, f)
        rows.append((xm, Fm + rng.gauss(0, noise)))
    rows.sort()
    path = os.path.join(work, "blind_%03d.csv" % i)
    with open(path, "w") as f:
        f.write("delta_c_m,force_N\n")
        for x, y in rows:
            f.write("%.10g,%.10g\n" % (x, y))
    return {"id": i, "shell": shell, "case": case, "effect": effect, "params": params, "noise_N": noise,
            "fmax_N": fmax, "data": path}


def diagnose(afm, work, c, args, exclude=None):
    out = os.path.join(work, "diag_%03d%s" % (c["id"], "_loo" if exclude else ""))
    cmd = [afm, "diagnose", c["data"], "--case", os.path.join(ROOT, c["case"]), "--out", out, "--quiet", "--no-plot",
           "--integrator", "odeint"]
    if not args.physical:
        cmd.append("--measurement-only")
    if exclude:
        cmd += ["--exclude", exclude]
    t = time.time()
    r = subprocess.run(cmd, capture_output=True, text=True)
    secs = time.time() - t
    try:
        with open(os.path.join(out, "diagnosis.json")) as f:
            j = json.load(f)
    except OSError:
        return {"verdict": "error", "error": r.stderr[-400:], "seconds": secs}
    j["seconds"] = secs
    return j


def fitted_ranking(j):
    return [r["effect"] for r in j.get("ranking", []) if r.get("status") in ("converged", "not-converged")]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--afmshell", default=os.path.join(ROOT, "build", "afmshell"))
    ap.add_argument("--cases", type=int, default=16)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--elements", type=int, default=0, help="FEM elements (0: the solver's choice)")
    ap.add_argument("--loo", action="store_true", help="leave-one-out runs on the cases with an effect")
    ap.add_argument("--physical", action="store_true", help="physical candidates and gas_leakage cases (slow)")
    ap.add_argument("--work", default="/tmp/afm_blind")
    ap.add_argument("--results", action="append", default=None,
                    help="results file(s) (default validation/blind/results.json); with --report-only several are merged")
    ap.add_argument("--markdown", default=os.path.join(HERE, "RESULTS.md"))
    ap.add_argument("--report-only", action="store_true", help="rewrite RESULTS.md from results.json (the same other arguments)")
    ap.add_argument("--seconds", type=float, default=0.0, help="with --report-only: the run's wall time")
    ap.add_argument("--shells", default="polymer", help="comma-separated: polymer, lipid (lipid: ~10 min a diagnosis on a loaded machine)")
    args = ap.parse_args()
    args.results = args.results or [os.path.join(HERE, "results.json")]
    if args.report_only:
        merged = []
        for path in args.results:
            with open(path) as f:
                merged += json.load(f)
        write_results(merged, args, args.seconds)
        return 0
    os.makedirs(args.work, exist_ok=True)
    rng = random.Random(args.seed)
    cases, t0 = [], time.time()
    for i in range(args.cases):
        c = make_case(args.afmshell, args.work, i, rng, args)
        j = diagnose(args.afmshell, args.work, c, args)
        c["verdict"] = j.get("verdict")
        c["ranking"] = fitted_ranking(j)
        c["seconds"] = j["seconds"]
        c["noise_floor_N"] = j.get("noise_floor_N")
        c["base_chi2_dof"] = j.get("base_chi2_dof")
        c["onset_m"] = (j.get("gap") or {}).get("onset_m")
        top = next((r for r in j.get("ranking", []) if r["effect"] == c["effect"]), None)
        if top and "rms_after_N" in top:
            c["rms_after_over_noise"] = top["rms_after_N"] / c["noise_N"]
            c["recovered"] = {k: v["value"] for k, v in top["parameters"].items()}
            c["separable"] = top.get("separable")
        if args.loo and c["effect"] != "none":
            c["loo_verdict"] = diagnose(args.afmshell, args.work, c, args, exclude=c["effect"]).get("verdict")
        cases.append(c)
        print("%2d %-8s %-22s -> %-22s (%.0f s)" % (i, c["shell"], c["effect"], c["verdict"], c["seconds"]), flush=True)
        write_results(cases, args, time.time() - t0)  # after every case: a partial run is a result


def write_results(cases, args, secs):
    if not args.report_only:
        with open(args.results[0], "w") as f:
            json.dump(cases, f, indent=1)
    labels = sorted({c["effect"] for c in cases} | {c["verdict"] for c in cases})
    eff = [c for c in cases if c["effect"] != "none"]
    ctl = [c for c in cases if c["effect"] == "none"]
    top1 = sum(c["verdict"] == c["effect"] for c in eff)
    top2 = sum(c["effect"] in c["ranking"][:2] for c in eff)
    alarms = sum(c["verdict"] != "none" for c in ctl)
    L = ["# Blind validation of `afmshell diagnose`", "",
         "Generated by `validation/blind/run_blind.py --cases %d --seed %d --shells %s%s%s` (%.0f s). Data: FEM curves "
         "(`afmshell curve --solver fem`%s), measurement effects applied to them, noise 1-3 %% of F_max, 20 "
         "baseline rows before contact; diagnosis: shooting solver, odeint, 40 points%s." % (
             args.cases, args.seed, args.shells, " --loo" if args.loo else "", " --physical" if args.physical else "", secs,
             ", %d elements" % args.elements if args.elements else ", default mesh",
             "" if args.physical else ", measurement candidates only (--measurement-only)"), "",
         "- cases with an effect: %d; top-1 %d/%d (%.0f %%), top-2 (by delta AIC) %d/%d" % (
             len(eff), top1, len(eff), 100.0 * top1 / max(1, len(eff)), top2, len(eff)),
         "- controls: %d; false alarms %d/%d" % (len(ctl), alarms, len(ctl))]
    ok = [c for c in eff if c["verdict"] == c["effect"] and "rms_after_over_noise" in c]
    if ok:
        L.append("- residual after correction / true noise where the right effect is found: median %.2f, worst %.2f" % (
            sorted(c["rms_after_over_noise"] for c in ok)[len(ok) // 2], max(c["rms_after_over_noise"] for c in ok)))
    loo = [c for c in eff if "loo_verdict" in c]
    if loo:
        L.append("- leave-one-out: \"unexplained\" in %d/%d, \"none\" in %d, a wrong effect in %d" % (
            sum(c["loo_verdict"] == "unexplained" for c in loo), len(loo), sum(c["loo_verdict"] == "none" for c in loo),
            sum(c["loo_verdict"] not in ("unexplained", "none") for c in loo)))
    insep = [c for c in eff if c.get("separable") is False]
    if insep:
        hit = sum(c["verdict"] == c["effect"] for c in insep)
        L.append("- the true effect reported not separable from the base parameters on its curve (|rho| > 0.95 or J^T J "
                 "singular): %d of %d cases, of which %d found; top-1 on the others %d/%d" % (
                     len(insep), len(eff), hit, top1 - hit, len(eff) - len(insep)))
    L += ["", "## Confusion matrix (rows: true effect, columns: verdict)", "",
          "| true \\ verdict | " + " | ".join(labels) + " |", "|---|" + "---|" * len(labels)]
    for t in labels:
        if not any(c["effect"] == t for c in cases):
            continue
        L.append("| %s | " % t + " | ".join(str(sum(c["effect"] == t and c["verdict"] == v for c in cases)) for v in labels) + " |")
    L += ["", "## Cases", "", "| # | shell | true effect | parameters (true) | verdict | recovered | separable | rms after / noise | base chi2/dof | leave-one-out | onset [nm] | s |",
          "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for c in cases:
        p = ", ".join("%s=%.3g" % kv for kv in c["params"].items())
        r = ", ".join("%s=%.3g" % kv for kv in (c.get("recovered") or {}).items())
        L.append("| %d | %s | %s | %s | %s%s | %s | %s | %s | %s | %s | %s | %.0f |" % (
            c["id"], c["shell"], c["effect"], p, c["verdict"], "" if c["verdict"] == c["effect"] else " **miss**", r,
            {True: "yes", False: "no"}.get(c.get("separable"), "-"),
            "%.2f" % c["rms_after_over_noise"] if "rms_after_over_noise" in c else "-",
            "%.2f" % c["base_chi2_dof"] if c.get("base_chi2_dof") is not None else "-",
            c.get("loo_verdict", "-"),
            "%.0f" % (c["onset_m"] * 1e9) if c.get("onset_m") is not None else "-", c["seconds"]))
    with open(args.markdown, "w") as f:
        f.write("\n".join(L) + "\n")


if __name__ == "__main__":
    sys.exit(main())
