#!/usr/bin/env python3
"""Blind validation of `afmshell diagnose` (issue 13 item 3; docs/diagnosis.md).

Synthetic measurements are generated with the FEM (`afmshell curve --solver fem`, its
approach.csv before contact where the film pulls the shell); the
diagnosis runs the shooting solver and is never told the effect. Every sixth case is a control
(no effect); the others cycle through the effects (a fresh seeded shuffle per round), each on a
shell drawn among those it applies to; each draws its parameter from the library's physical
range, noise of 1-3 % of F_max and a 20-row baseline before contact. Measurement effects are
applied here to the FEM curve by the equations of src/model/measurement_effects.hpp; physical
effects (gas_leakage, prestress, plastic_bending, drainage) are switched on in the FEM's case
file and need their own FEM curve. The diagnosis gets the shell's case without the effect.
Leave-one-out verdicts are read from the run's own diagnosis.json (`leave_one_out`: the
candidates' fits are independent, so this is the verdict of a run with --exclude EFFECT).

    python3 validation/blind/run_blind.py [--afmshell build/afmshell] [--cases 60] [--seed 1]
        [--shells lipid,polymer,capsule] [--measurement-only] [--threads 2] [--work /tmp/blind]
        [--min-size S] [--first K]

--min-size S redraws an effect's parameters (at most 8 draws, the last kept) until its size
before any refit (rms of the noise-free curve with the effect minus without, over the noise) is
at least S: a set in which every effect is visible in the data, to score "which" apart from
"is there anything". The generator decides it from its own FEM curves; the diagnosis is never
consulted. --first K draws the first K cases (their FEM curves cached in --work) without
diagnosing them, so that a run can be continued in another process.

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
    "lipid": ("cases/definity_fig7.toml", True, None),            # gas inside: Reissner, then the pressure rise
    "polymer": ("cases/teaching_pogorelov.toml", False, None),    # through the first buckle (isobaric gas)
    "reissner": ("cases/teaching_reissner.toml", False, None),    # the linear regime alone (set A of 2026-12-16)
    "capsule": ("cases/teaching_cubic.toml", False, "600 nm"),    # liquid core, the cubic upturn (16b)
}
MEASUREMENT = ["cantilever_compliance", "contact_offset", "force_baseline", "sensitivity_scale"]
# Physical effects and the shells they belong to (a liquid capsule has no gas to leak, a lipid
# monolayer does not yield in bending, drainage needs a liquid core).
PHYSICAL = {"gas_leakage": ["lipid"], "prestress": ["lipid", "polymer"], "plastic_bending": ["polymer"],
            "drainage": ["capsule"]}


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


def log_uniform(rng, lo, hi):
    return math.exp(rng.uniform(math.log(lo), math.log(hi)))


def draw(rng, effect, shell, dmax, fmax):
    """The effect's parameters, from the library's physical range (src/model/effects.cpp) or,
    for the measurement effects, a size relative to the curve an instrument could leave."""
    if effect == "cantilever_compliance":  # F_max / k_c = 5-25 % of the largest deformation
        return {"cantilever_stiffness": fmax / (dmax * log_uniform(rng, 0.05, 0.25))}
    if effect == "contact_offset":
        return {"contact_offset": rng.choice([-1, 1]) * rng.uniform(0.03, 0.08) * dmax}
    if effect == "force_baseline":
        return {"force_offset": rng.choice([-1, 1]) * rng.uniform(0.03, 0.08) * fmax,
                "force_tilt": rng.choice([-1, 1]) * rng.uniform(0.0, 0.05) * fmax / dmax}
    if effect == "sensitivity_scale":
        return {"sensitivity_scale": rng.choice([rng.uniform(0.8, 0.92), rng.uniform(1.08, 1.25)])}
    if effect == "gas_leakage":  # nominal 1.07; 0 = isobaric
        return {"polytropic_exponent": rng.uniform(0.0, 0.5)}
    if effect == "prestress":  # lipid: 1-6 % area strain; polymer (chi = 20 N/m): 0.1-1 %
        return {"prestretch": 1.0 + (log_uniform(rng, 0.005, 0.03) if shell == "lipid" else log_uniform(rng, 5e-4, 5e-3))}
    if effect == "plastic_bending":  # 1-5 % of E = 1 GPa (below ~0.5 % the shell cannot pass its buckle)
        return {"yield_stress": log_uniform(rng, 1e7, 5e7)}
    if effect == "drainage":  # 0.3-3 x the shell's own volume compliance pi R0^4 / chi (8.5e-21 m^3/Pa)
        return {"drainage_compliance": log_uniform(rng, 0.3, 3.0) * 8.5e-21}
    return {}


def effect_size(mparams, d, F, base_d, base_F, top):
    """The effect's size before any refit [N]: rms over the contact rows of (curve with the effect -
    curve without, both noise-free); the truth's, for scoring and --min-size only."""
    diff = []
    for j in range(1, 81):
        x = top * j / 80
        xm, Fm = measured(mparams, x, interp(d, F, x))
        diff.append(Fm - interp(base_d, base_F, xm) if xm <= base_d[-1] else Fm - interp(base_d, base_F, x))
    return math.sqrt(sum(v * v for v in diff) / len(diff))


def physical_case(work, i, case, effect, params):
    """The shell's case file with the physical effect switched on, written into `work`."""
    path = os.path.join(work, "case_%03d.toml" % i)
    with open(os.path.join(ROOT, case)) as f:
        text = f.read()
    if effect == "gas_leakage":
        text = text.replace("polytropic_exponent = 1.07", "polytropic_exponent = %.6f" % params["polytropic_exponent"])
    else:
        key, value = next(iter(params.items()))
        text += "\n[effects]\n%s = %.8g\n" % (key, value)
    with open(path, "w") as f:
        f.write(text)
    return path


def measured(params, d, F):
    k = params.get("cantilever_stiffness")
    dm = d + (F / k if k else 0.0) + params.get("contact_offset", 0.0)
    Fm = params.get("sensitivity_scale", 1.0) * F + params.get("force_offset", 0.0) + params.get("force_tilt", 0.0) * dm
    return dm, Fm


def plan(rng, n, shells, physical):
    """(shell, effect) of each case: every sixth a control, the others cycling through the
    effects (a fresh shuffle each round), each on a shell drawn among those it belongs to."""
    effects = [e for e in MEASUREMENT] + [e for e, on in PHYSICAL.items() if physical and set(on) & set(shells)]
    out, cycle = [], []
    for i in range(n):
        if i % 6 == 0:
            out.append((shells[(i // 6) % len(shells)], "none"))
            continue
        if not cycle:
            cycle = effects[:]
            rng.shuffle(cycle)
        e = cycle.pop()
        out.append((rng.choice([s for s in shells if e in MEASUREMENT or s in PHYSICAL[e]]), e))
    return out


def make_case(afm, work, i, rng, args, shell, effect):
    case = shell_case(work, shell)
    extra = ["--elements", str(args.elements)] if args.elements else []
    d, F, approach = fem_curve(afm, case, work, shell, extra)
    dmax, fmax = d[-1], max(F)
    base_d, base_F, base_approach = d, F, approach
    # --min-size S: redraw the effect's parameters (at most 8 draws) until its size before any
    # refit is at least S noise levels: the effect visible in the data, whatever the base keys
    # then absorb of it. The generator decides this from its own FEM curves; the diagnosis is
    # not consulted. S = 0 (the default) keeps the first draw.
    tries = 8 if args.min_size > 0 and effect != "none" else 1
    for attempt in range(tries):
        params = draw(rng, effect, shell, dmax, fmax)
        noise = rng.uniform(0.01, 0.03) * fmax
        d, F, approach = base_d, base_F, base_approach
        if effect in PHYSICAL:
            truth_case = physical_case(work, i, case, effect, params)
            d, F, approach = fem_curve(afm, truth_case, work, "%s_%s%03d%s" % (
                shell, effect, i, "_%d" % attempt if attempt else ""), extra)
            if d[-1] < 0.95 * dmax and attempt + 1 < tries:
                continue  # the FEM could not trace this draw to the end: another draw, counted in "draws"
            if d[-1] < 0.95 * dmax:
                raise RuntimeError("case %d: the FEM curve with %s stops at %.0f nm of %.0f" % (i, effect, d[-1] * 1e9, dmax * 1e9))
        size = effect_size(params if effect in MEASUREMENT else {}, d, F, base_d, base_F, 0.95 * dmax) / noise
        if size >= args.min_size:
            break
    rows = []
    top = 0.95 * dmax
    mparams = params if effect in MEASUREMENT else {}
    for j in range(20):  # before contact: the FEM's approach branch (F = 0 beyond it, or without one)
        x = -0.1 * dmax * (20 - j) / 20
        f0 = 0.0
        if approach[0] and x >= approach[0][0]:
            f0 = interp(approach[0] + [0.0], approach[1] + [F[0]], x)
        xm, Fm = measured(mparams, x, f0)
        rows.append((xm, Fm + rng.gauss(0, noise)))
    for j in range(1, 81):
        x = top * j / 80
        f = interp(d, F, x)
        xm, Fm = measured(mparams, x, f)
        rows.append((xm, Fm + rng.gauss(0, noise)))
    rows.sort()
    path = os.path.join(work, "blind_%03d.csv" % i)
    with open(path, "w") as f:
        f.write("delta_c_m,force_N\n")
        for x, y in rows:
            f.write("%.10g,%.10g\n" % (x, y))
    # the diagnosis gets the shell's case (the claimed model), never the truth's
    return {"id": i, "shell": shell, "case": case, "effect": effect, "params": params, "noise_N": noise,
            "fmax_N": fmax, "data": path, "effect_size": size, "draws": attempt + 1}


def diagnose(afm, work, c, args):
    out = os.path.join(work, "diag_%03d" % c["id"])
    cmd = [afm, "diagnose", c["data"], "--case", os.path.join(ROOT, c["case"]), "--out", out, "--quiet", "--no-plot",
           "--integrator", "odeint", "--threads", str(args.threads)]
    if args.measurement_only:
        cmd.append("--measurement-only")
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
    ap.add_argument("--cases", type=int, default=60)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--elements", type=int, default=0, help="FEM elements (0: the solver's choice)")
    ap.add_argument("--measurement-only", action="store_true",
                    help="measurement effects and candidates only (no physical effect cases, no new solves per candidate)")
    ap.add_argument("--threads", type=int, default=2, help="the diagnosis' --threads")
    ap.add_argument("--min-size", type=float, default=0.0,
                    help="redraw an effect's parameters (at most 8 draws) until its size before refit is at least this "
                         "many noise levels (0: the first draw, the library's physical range as it comes)")
    ap.add_argument("--first", type=int, default=0, help="start at this case of the plan (the earlier ones drawn, not run)")
    ap.add_argument("--work", default="/tmp/afm_blind")
    ap.add_argument("--results", action="append", default=None,
                    help="results file(s) (default validation/blind/results.json); with --report-only several are merged")
    ap.add_argument("--markdown", default=os.path.join(HERE, "RESULTS.md"))
    ap.add_argument("--report-only", action="store_true", help="rewrite RESULTS.md from results.json (the same other arguments)")
    ap.add_argument("--seconds", type=float, default=0.0, help="with --report-only: the run's wall time")
    ap.add_argument("--shells", default="lipid,polymer,capsule", help="comma-separated, of: " + ", ".join(SHELLS))
    args = ap.parse_args()
    args.results = args.results or [os.path.join(HERE, "results.json")]
    if args.report_only:
        merged = []
        for path in args.results:
            with open(path) as f:
                merged += json.load(f)
        write_results(merged, args, args.seconds)
        return 0
    shells = args.shells.split(",")
    for sh in shells:
        if sh not in SHELLS:
            ap.error("--shells: %s is not one of %s" % (sh, ", ".join(SHELLS)))
    os.makedirs(args.work, exist_ok=True)
    rng = random.Random(args.seed)
    cases, t0 = [], time.time()
    for i, (shell, effect) in enumerate(plan(rng, args.cases, shells, not args.measurement_only)):
        try:
            c = make_case(args.afmshell, args.work, i, rng, args, shell, effect)
        except RuntimeError as e:  # the generator could not make this case: reported, not hidden
            print("%2d %-8s %-22s: not generated: %s" % (i, shell, effect, e), flush=True)
            cases.append({"id": i, "shell": shell, "effect": effect, "params": {}, "verdict": "not generated",
                          "error": str(e)[-300:], "seconds": 0, "ranking": []})
            write_results(cases, args, time.time() - t0)
            continue
        if i < args.first:  # drawn (its FEM curves cached in --work), so later cases draw as in a full run
            continue
        j = diagnose(args.afmshell, args.work, c, args)
        c["verdict"] = j.get("verdict")
        c["ranking"] = fitted_ranking(j)
        c["seconds"] = j["seconds"]
        c["noise_floor_N"] = j.get("noise_floor_N")
        c["base_chi2_dof"] = j.get("base_chi2_dof")
        c["onset_m"] = (j.get("gap") or {}).get("onset_m")
        c["absorbed_by_base"] = j.get("absorbed_by_base", [])
        c["candidate_seconds"] = {r["effect"]: r.get("seconds") for r in j.get("ranking", []) if "seconds" in r}
        top = next((r for r in j.get("ranking", []) if r["effect"] == c["effect"]), None)
        if top and "rms_after_N" in top:
            c["rms_after_over_noise"] = top["rms_after_N"] / c["noise_N"]
            c["recovered"] = {k: v["value"] for k, v in top["parameters"].items()}
            c["separable"] = top.get("separable")
        if c["effect"] != "none":  # leave-one-out: the verdict with the true effect out of the library
            c["loo_verdict"] = (j.get("leave_one_out") or {}).get(c["effect"], c["verdict"])
        cases.append(c)
        print("%2d %-8s %-22s -> %-22s (%.0f s)" % (i, c["shell"], c["effect"], c["verdict"], c["seconds"]), flush=True)
        write_results(cases, args, time.time() - t0)  # after every case: a partial run is a result


def write_results(cases, args, secs):
    if not args.report_only:
        with open(args.results[0], "w") as f:
            json.dump(cases, f, indent=1)
    done = [c for c in cases if c["verdict"] != "not generated"]
    labels = sorted({c["effect"] for c in done} | {c["verdict"] for c in done})
    eff = [c for c in done if c["effect"] != "none"]
    ctl = [c for c in done if c["effect"] == "none"]
    top1 = sum(c["verdict"] == c["effect"] for c in eff)
    top2 = sum(c["effect"] in c["ranking"][:2] for c in eff)
    alarms = sum(c["verdict"] != "none" for c in ctl)
    pct = lambda a, b: 100.0 * a / max(1, b)
    L = ["# Blind validation of `afmshell diagnose`", "",
         "Generated by `validation/blind/run_blind.py --cases %d --seed %d --shells %s%s` (%s%.0f s wall). Data: FEM curves "
         "(`afmshell curve --solver fem`%s), physical effects switched on in the FEM's case, measurement effects applied "
         "to its curve, noise 1-3 %% of F_max, 20 rows before contact; diagnosis: shooting solver, odeint, 40 points, "
         "given the shell's case without the effect%s." % (
             args.cases, args.seed, args.shells,
             (" --measurement-only" if args.measurement_only else "") +
             (" --min-size %g" % args.min_size if args.min_size else ""),
             "stopped after %d of the %d cases, " % (len(cases), args.cases) if len(cases) < args.cases else "", secs,
             ", %d elements" % args.elements if args.elements else ", default mesh",
             ", measurement candidates only" if args.measurement_only else ", every candidate of the library"), ""]
    L += ["- cases with an effect: %d; top-1 %d/%d (%.0f %%), top-2 (by delta AIC) %d/%d" % (
              len(eff), top1, len(eff), pct(top1, len(eff)), top2, len(eff)),
          "- controls: %d; false alarms %d/%d" % (len(ctl), alarms, len(ctl))]
    gen_fail = [c for c in cases if c["verdict"] == "not generated"]
    if gen_fail:
        L.append("- not generated (the FEM could not trace the effect's curve): %d (%s)" % (
            len(gen_fail), ", ".join("#%d %s %s" % (c["id"], c["shell"], c["effect"]) for c in gen_fail)))
    ok = [c for c in eff if c["verdict"] == c["effect"] and "rms_after_over_noise" in c]
    if ok:
        L.append("- residual after correction / true noise where the right effect is found: median %.2f, worst %.2f" % (
            sorted(c["rms_after_over_noise"] for c in ok)[len(ok) // 2], max(c["rms_after_over_noise"] for c in ok)))
    loo = [c for c in eff if "loo_verdict" in c]
    if loo:
        L.append("- leave-one-out (the true effect removed from the library): \"unexplained\" in %d/%d (%.0f %%), "
                 "\"none\" in %d, a wrong effect in %d" % (
                     sum(c["loo_verdict"] == "unexplained" for c in loo), len(loo),
                     pct(sum(c["loo_verdict"] == "unexplained" for c in loo), len(loo)),
                     sum(c["loo_verdict"] == "none" for c in loo),
                     sum(c["loo_verdict"] not in ("unexplained", "none") for c in loo)))
    # identifiability: the diagnosis' own statement that the true effect's parameter is carried
    # by the base keys on this curve (|rho| > 0.95 or J^T J singular)
    insep = [c for c in eff if c.get("separable") is False]
    sep = [c for c in eff if c.get("separable") is not False]
    if eff:
        hit_sep = sum(c["verdict"] == c["effect"] for c in sep)
        said = sum(c["verdict"] == c["effect"] or (c["verdict"] == "none" and c["effect"] in c.get("absorbed_by_base", []))
                   for c in insep)
        L.append("- identifiable on its curve (the true effect's parameter separable from the base keys): %d cases, "
                 "top-1 %d/%d (%.0f %%)" % (len(sep), hit_sep, len(sep), pct(hit_sep, len(sep))))
        L.append("- not identifiable on its curve: %d cases; named %d, or \"none\" with it listed among what the verdict "
                 "does not exclude (absorbed_by_base) %d: %d/%d stated" % (
                     len(insep), sum(c["verdict"] == c["effect"] for c in insep),
                     sum(c["verdict"] == "none" and c["effect"] in c.get("absorbed_by_base", []) for c in insep),
                     said, len(insep)))
    # whether there is a gap to explain at all: the base model refitted over the whole curve
    # against the verdict's bar (chi^2/dof 1.69, residual 1.3x the noise floor). Below it the
    # effect is absorbed by the base keys on this curve and "none" is what the data support.
    gap = [c for c in eff if (c.get("base_chi2_dof") or 0) > 1.69]
    if eff:
        L.append("- with a gap (base model refitted over the whole curve: chi^2/dof > 1.69): %d cases, top-1 %d/%d (%.0f %%), "
                 "\"unexplained\" %d, leave-one-out \"unexplained\" %d/%d; without one (the effect absorbed by the base "
                 "keys): %d cases, \"none\" in %d" % (
                     len(gap), sum(c["verdict"] == c["effect"] for c in gap), len(gap),
                     pct(sum(c["verdict"] == c["effect"] for c in gap), len(gap)),
                     sum(c["verdict"] == "unexplained" for c in gap),
                     sum(c.get("loo_verdict") == "unexplained" for c in gap), len(gap), len(eff) - len(gap),
                     sum(c["verdict"] == "none" for c in eff if c not in gap)))
    big = [c for c in eff if c.get("effect_size", 0) >= 3]
    if any("effect_size" in c for c in eff):
        L.append("- effect size before any refit (rms of the noise-free curve with the effect minus without, over the "
                 "noise) >= 3: %d cases, top-1 %d/%d (%.0f %%); below 3: %d cases, top-1 %d" % (
                     len(big), sum(c["verdict"] == c["effect"] for c in big), len(big),
                     pct(sum(c["verdict"] == c["effect"] for c in big), len(big)), len(eff) - len(big),
                     sum(c["verdict"] == c["effect"] for c in eff if c not in big)))
    per = {}
    for c in eff:
        per.setdefault(c["effect"], []).append(c["verdict"] == c["effect"])
    if per:
        L += ["", "## Top-1 by effect", "", "| effect | cases | top-1 | shells |", "|---|---|---|---|"]
        for e in sorted(per):
            L.append("| %s | %d | %d | %s |" % (e, len(per[e]), sum(per[e]),
                                              ", ".join(sorted({c["shell"] for c in eff if c["effect"] == e}))))
    secs_all = sorted(c["seconds"] for c in done)
    if secs_all:
        L += ["", "Diagnosis wall time per case: median %.0f s, largest %.0f s." % (secs_all[len(secs_all) // 2], secs_all[-1])]
    L += ["", "## Confusion matrix (rows: true effect, columns: verdict)", "",
          "| true \\ verdict | " + " | ".join(labels) + " |", "|---|" + "---|" * len(labels)]
    for t in labels:
        if not any(c["effect"] == t for c in done):
            continue
        L.append("| %s | " % t + " | ".join(str(sum(c["effect"] == t and c["verdict"] == v for c in done)) for v in labels) + " |")
    L += ["", "## Cases", "", "| # | shell | true effect | parameters (true) | size / noise | verdict | recovered | separable | rms after / noise | base chi2/dof | leave-one-out | onset [nm] | s |",
          "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for c in cases:
        p = ", ".join("%s=%.5g" % kv for kv in c["params"].items())
        r = ", ".join("%s=%.5g" % kv for kv in (c.get("recovered") or {}).items())
        L.append("| %d | %s | %s | %s | %s | %s%s | %s | %s | %s | %s | %s | %s | %.0f |" % (
            c["id"], c["shell"], c["effect"], p, "%.1f" % c["effect_size"] if "effect_size" in c else "-", c["verdict"], "" if c["verdict"] == c["effect"] else " **miss**", r,
            {True: "yes", False: "no"}.get(c.get("separable"), "-"),
            "%.2f" % c["rms_after_over_noise"] if "rms_after_over_noise" in c else "-",
            "%.2f" % c["base_chi2_dof"] if c.get("base_chi2_dof") is not None else "-",
            c.get("loo_verdict", "-"),
            "%.0f" % (c["onset_m"] * 1e9) if c.get("onset_m") is not None else "-", c["seconds"]))
    with open(args.markdown, "w") as f:
        f.write("\n".join(L) + "\n")


if __name__ == "__main__":
    sys.exit(main())
