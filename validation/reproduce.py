#!/usr/bin/python3
"""Reproduces the paper's figures and checks its claims (GitHub issue 5).

Lytra, Sboros, Giannakopoulos & Pelekasis, Soft Matter 16, 4661 (2020), section III.

For every case in the CASES table below the script runs

    build/afmshell curve cases/<case>.toml --out OUT/<case> --no-plot   [--integrator NAME]

(two at a time with --jobs 2; the case file's integrator, afmshell's default CVODES, unless --integrator), then draws one PNG per case into OUT/figures/ (force against
Delta_C with the asymptotes of eqns 13b, 14, 16b, 17a/b; shapes; disjoining-pressure profiles;
energy components, eqn 12) and writes validation/REPORT.md: for each claim of the paper the
paper's number, the code's number, the difference and a verdict. A case that cannot run yet
(exit code 2) or stops early (exit code 3) is reported as "not reproduced yet" with the
reason, and is picked up automatically once the solver handles it.

Usage (from the repository root, after `cmake --build build --target afmshell`):

    /usr/bin/python3 validation/reproduce.py [--integrator odeint] [--only CASE ...] [--jobs N] [--out DIR] [--reuse] [--check]

--only CASE ...  run and report only these cases (the report then goes to OUT/REPORT_<CASE>.md,
                 or OUT/REPORT_subset.md for several; validation/REPORT.md is left alone)
--jobs N         cases run at once (default 2, the machine's cores)
--out DIR        output directory (default out/validation)
--reuse          do not rerun a case that has an earlier run in OUT/<case>/ (run.json)
--timeout S      seconds one case may run before it is killed and reported (default 1800)
--check          exit 1 when a non-pending number of validation/expected.json is missed
--timeout-fails  with --check, a timed-out case fails its non-pending entries (CTest uses it)
--binary PATH    the afmshell to run (default build/afmshell; CTest passes its own build's)
--integrator X   case (default: the case file's), cvodes or odeint (CTest uses odeint, faster)
--report PATH    where to write the report instead of the default above

The buckling point is afmshell's own (metadata.json "buckling"); the script does not detect it.

A case with an input the paper does not print (CaseSpec.sweep, e.g. the pre-stress of Fig. 5(b)'s
dash-dot curve) first runs `afmshell sweep` over that input into OUT/<case>/sweep/ and is then run
at the piecewise-linear root where afmshell's buckling point reaches the target (InputSweep,
sweep_root); OUT/figures/<case>_sweep.png redraws Fig. 5(b) with it and plots the sweep.

Rows are of four kinds, counted apart in the report's head: substantive claims of the paper, printed
dimensionless groups (arithmetic on the inputs), teaching-case claims and code checks; information
rows and the findings of sensitivity runs are shown but not counted. Every note is written from the
run's own numbers.

Numbers the script computes for every case are also written to OUT/numbers.json; the pinned
values and tolerances of validation/expected.json are checked against them in the report.
"""
import argparse
import csv
import datetime
import glob
import json
import math
import os
import platform
import re
import shutil
import subprocess
import sys
import time
import tomllib
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
LOAD_AT_START = os.getloadavg()[0]
TIMEOUT_RC = 124  # exit code recorded for a case killed by --timeout
OTHER_INTEGRATOR = "other_integrator"  # subdirectory of a case's second run with the other integrator
BINARY = os.path.join(ROOT, "build", "afmshell")
COMMAND = "/usr/bin/python3 validation/reproduce.py --jobs 2"
NM = 1e-9
UM = 1e-6

# Agreement tolerances, fixed before looking at the code's numbers (never tuned per case).
TOL_ASYMPTOTIC = 0.20  # leading-order laws: Reissner (13), Pogorelov (14), eqn (15), eqn (17)
TOL_SIMULATED = 0.10   # numbers the paper read off its own simulated curves
# The buckling point is afmshell's own (metadata.json "buckling", criterion in
# "buckling_criterion"; src/path/continuation.cpp): one criterion, in one place. This script
# never detects buckling from curve.csv itself.
# Energies are "of the same order" when the smaller is at least this fraction of the larger.
SAME_ORDER = 0.1
# ... and "insignificant" when it is below this fraction.
INSIGNIFICANT = 0.01


# --------------------------------------------------------------------------------------------
# Claims: each one knows what the paper says and how to read the code's answer from a Result.
# --------------------------------------------------------------------------------------------
@dataclass
class Row:
    """One line of the report: a claim, the paper's and the code's numbers, the verdict."""
    claim: str
    paper: str
    code: str
    diff: str = ""
    verdict: str = "agrees"
    note: str = ""
    kind: str = ""   # "paper", "group" (arithmetic on the inputs), "teaching", "sensitivity"; set by case_rows


# Verdicts. The first four count; "information" rows (a comparison the paper does not make a
# claim of, e.g. with a leading-order law where a measured value is the decisive one) and
# "finding" rows (what a sensitivity run showed) are reported but never counted as agreement.
AGREES, DIFFERS, PENDING, UNDETERMINED = "agrees", "differs", "not reproduced yet", "undetermined"
INFORMATION, FINDING = "information", "finding"
VERDICTS = (AGREES, DIFFERS, UNDETERMINED, PENDING)


def pending(claim, paper, reason):
    """Row for a claim the solver cannot answer yet."""
    return Row(claim, paper, "-", "", "not reproduced yet", reason)


def verdict_rel(code, paper, tol):
    """'agrees' when code is within the relative tolerance tol of paper."""
    return "agrees" if abs(code - paper) <= tol * abs(paper) else "differs"


def rel(code, paper):
    return "%+.1f%%" % (100.0 * (code - paper) / paper) if paper else ""


@dataclass
class BucklingAt:
    """The paper puts buckling (the end of the linear part, where the curve turns down) at Delta_C."""
    delta_c: float
    source: str
    tol: float = TOL_SIMULATED
    note: str = ""
    information: bool = False   # a leading-order estimate where another row (a measured range) decides

    def rows(self, r, _all):
        if not self.delta_c:  # eqn (15) with the case's thickness
            if r.meta is None:
                return [pending("buckling point, %s" % self.source, "eqn (15)", r.why_not())]
            self = BucklingAt(r.laws["buckling_delta_c_15_m"], self.source, self.tol, self.note, self.information)
        claim = "buckling point (afmshell's, metadata.json), %s" % self.source
        paper = "Delta_C ~ %s (Delta = %s per pole)" % (length(self.delta_c), length(self.delta_c / 2))
        if not r.has_curve:
            return [pending(claim, paper, r.why_not())]
        k = r.buckling
        if k is None:
            if r.reached < 1.2 * self.delta_c:
                return [pending(claim, paper, "%s; %s" % (r.no_buckling_text(), r.why_not()))]
            return [Row(claim, paper, r.no_buckling_text(), "", "differs", note_text(self.note, r, _all))]
        code = "Delta_C = %s (Delta/h = %s)" % (length(k["delta_c"]), r.delta_over_h(k["delta_c"]))
        v = verdict_rel(k["delta_c"], self.delta_c, self.tol)
        if self.information:
            return [Row(claim, paper, code, rel(k["delta_c"], self.delta_c), INFORMATION,
                        "information, not a verdict: the paper itself compares (15) with the measured range, "
                        "which is the decisive row; (15) is a leading-order law and the code's point lies %s "
                        "from it (%s within the %d%% of an asymptotic law)"
                        % (rel(k["delta_c"], self.delta_c), "inside" if v == AGREES else "outside",
                           100 * self.tol))]
        return [Row(claim, paper, code, rel(k["delta_c"], self.delta_c), v, note_text(self.note, r, _all) if v != "agrees" else "")]


@dataclass
class BucklingInRange:
    """A measured buckling range, per pole (Delta = Delta_C / 2)."""
    lo: float
    hi: float
    source: str

    def rows(self, r, _all):
        claim = "buckling point, %s" % self.source
        paper = "Delta = %s-%s per pole" % (length(self.lo), length(self.hi))
        if not r.has_curve or r.buckling is None:
            return [pending(claim, paper, r.why_not() if not r.has_curve else r.no_buckling_text())]
        d = r.buckling["delta_c"] / 2
        inside = self.lo <= d <= self.hi
        off = 0.0 if inside else (d - self.hi if d > self.hi else d - self.lo)
        return [Row(claim, paper, "Delta = %s" % length(d), "inside" if inside else "%s outside" % length(off),
                    "agrees" if inside else "differs")]


@dataclass
class BucklingDeltaOverH:
    """Buckling at a printed Delta/h (table-tennis ball, Fig. 6)."""
    value: float
    source: str
    tol: float = TOL_SIMULATED

    def rows(self, r, _all):
        claim = "buckling point, %s" % self.source
        paper = "Delta/h ~ %.3g" % self.value
        if not r.has_curve or r.buckling is None:
            return [pending(claim, paper, r.why_not() if not r.has_curve else r.no_buckling_text())]
        code = r.buckling["delta_c"] / 2 / r.thickness
        return [Row(claim, paper, "Delta/h = %.3g" % code, rel(code, self.value), verdict_rel(code, self.value, self.tol))]


@dataclass
class NoBuckling:
    """The paper sees no buckling up to Delta_C."""
    up_to: float
    source: str

    def rows(self, r, _all):
        claim = "no buckling up to Delta_C = %s, %s" % (length(self.up_to), self.source)
        if not r.has_curve:
            return [pending(claim, "no buckling", r.why_not())]
        if r.buckling_missing:
            return [pending(claim, "no buckling", r.no_buckling_text())]
        k = r.buckling
        if k:
            return [Row(claim, "no buckling", "buckles at Delta_C = %s (metadata.json)" % length(k["delta_c"]), "",
                        "differs")]
        if r.reached < self.up_to * (1 - 1e-6):
            return [pending(claim, "no buckling",
                            "no buckling up to Delta_C = %s, where the curve stopped: %s" % (length(r.reached), r.reason))]
        return [Row(claim, "no buckling", r.no_buckling_text(), "", "agrees")]


@dataclass
class Buckles:
    """The paper says simulations with these parameters buckle (no number printed)."""
    source: str
    note: str = ""

    def rows(self, r, _all):
        claim = "buckles within Delta_C <= %s, %s" % (length(r.max_deformation or 0), self.source)
        if not r.has_curve:
            return [pending(claim, "buckling", r.why_not())]
        if r.buckling:
            return [Row(claim, "buckling", "buckles at Delta_C = %s (metadata.json)" % length(r.buckling["delta_c"]),
                        "", "agrees")]
        if r.buckling_missing:
            return [pending(claim, "buckling", r.no_buckling_text())]
        if not r.complete:
            return [pending(claim, "buckling", "no buckling up to %s, where the curve stopped: %s"
                            % (length(r.reached), r.reason))]
        k0 = r.mono["pole_curvature_per_m"][0]
        code = "no buckling up to %s (metadata.json: buckling = null); pole curvature at F = 0: %.3g /m" % (
            length(r.reached), k0)
        return [Row(claim, "buckling", code, "", "differs", note_text(self.note, r, _all))]


@dataclass
class ShellParameterRange:
    """A printed range for a shell parameter that the case derives from its inputs."""
    key: str          # key of metadata case.shell
    label: str
    lo: float
    hi: float
    unit: str
    source: str

    def rows(self, r, _all):
        claim = "%s, %s" % (self.label, self.source)
        paper = "%.3g-%.3g %s" % (self.lo, self.hi, self.unit)
        if r.meta is None:
            return [pending(claim, paper, r.why_not())]
        v = r.meta["case"]["shell"][self.key]
        return [Row(claim, paper, "%.3g %s" % (v, self.unit), "inside" if self.lo <= v <= self.hi else "outside",
                    "agrees" if self.lo <= v <= self.hi else "differs")]


@dataclass
class EnergyExchange:
    """Stretching dominates bending up to buckling; bending dominates after (Fig. 4e)."""
    source: str

    def rows(self, r, _all):
        claim = "stretching > bending before buckling, bending > stretching after, %s" % self.source
        paper = "exchange after the buckling point"
        if not r.has_curve or r.buckling is None:
            return [pending(claim, paper, r.why_not() if not r.has_curve else r.no_buckling_text())]
        d, ws, wb = r.mono["delta_c_m"], r.energy("W_stretch_J"), r.energy("W_bend_J")
        at = r.buckling["delta_c"]
        before = float(np.interp(at, d, ws - wb)) > 0
        after = [x for x, winner in crossings(d, ws, wb) if x > at and winner == "second"]
        code = "at buckling (Delta = %s) %s dominates; " % (length(at / 2), "stretching" if before else "bending")
        code += ("bending takes over at Delta = %s" % length(after[0] / 2)) if after else \
            "no exchange up to Delta = %s" % length(r.reached / 2)
        ok = before and bool(after)
        diff = ("exchange %s after buckling" % length((after[0] - at) / 2)) if after else ""
        return [Row(claim, paper, code, diff, "agrees" if ok else "differs")]


@dataclass
class GasShare:
    """Gas compression energy relative to the larger elastic energy at Delta_C."""
    at: float
    expect: str          # "same order" or "insignificant" or "slight"
    source: str
    at_source: str = ""  # where the deformation it is evaluated at comes from, when the paper does not say

    def rows(self, r, _all):
        claim = "gas compression energy at Delta_C = %s is %s, %s" % (length(self.at), self.expect, self.source)
        if self.at_source:
            claim += " (Delta_C = %s: %s)" % (length(self.at), self.at_source)
        paper = {"same order": "W_gas / W_elastic >= %g" % SAME_ORDER,
                 "insignificant": "W_gas / W_elastic < %g" % INSIGNIFICANT,
                 "slight": "0 < W_gas / W_elastic < %g" % SAME_ORDER}[self.expect]
        if not r.has_curve or r.reached < self.at * (1 - 1e-6):
            return [pending(claim, paper, r.why_not() if not r.has_curve else
                            "the curve stopped at Delta_C = %s: %s" % (length(r.reached), r.reason))]
        share = r.gas_share(self.at)
        first = r.first_gas_share(SAME_ORDER)
        code = "W_gas / max(W_str, W_b) = %.3g" % share
        code += ("; reaches %g at Delta = %s" % (SAME_ORDER, length(first / 2))) if first else ""
        ok = {"same order": share >= SAME_ORDER, "insignificant": share < INSIGNIFICANT,
              "slight": 0 < share < SAME_ORDER}[self.expect]
        return [Row(claim, paper, code, "", "agrees" if ok else "differs", "" if ok else self.why(r, share))]

    def why(self, r, share):
        """The numbers behind a missed share, from this run."""
        if self.expect != "same order":
            return ""
        d = r.mono["delta_c_m"]
        elastic = max(r.energy("W_stretch_J")[-1], r.energy("W_bend_J")[-1])
        v0 = 4 * math.pi / 3 * r.radius ** 3
        pa_dv = r.meta["case"]["fluid"]["ambient_pressure_Pa"] * (v0 - r.mono["volume_m3"][-1]) / (
            r.chi * r.radius ** 2) / elastic
        half = r.gas_share(0.5 * self.at)
        return ("'same order' is read as W_gas >= %g max(W_str, W_b); the code's W_gas (the work of the "
                "overpressure, -int (P_G - P_A) dV) grows from %.3g of the larger elastic energy at Delta_C = %s to "
                "%.3g at %s (%.1f times), without reaching %g on this range. The paper does not define W_c; it "
                "cannot include the ambient work P_A (V0 - V), which is %.3g times the larger elastic energy at the "
                "end (last column of the energy table)."
                % (SAME_ORDER, half, length(0.5 * self.at), share, length(self.at),
                   share / half if half > 0 else float("inf"), SAME_ORDER, pa_dv))


@dataclass
class ForceAt:
    """A force printed (or stated in a case header) at one deformation."""
    delta_c: float
    force: float
    source: str
    tol: float = TOL_ASYMPTOTIC
    note: str = ""

    def rows(self, r, _all):
        claim = "F at Delta_C = %s, %s" % (length(self.delta_c), self.source)
        paper = force(self.force)
        if not r.has_curve or r.reached < self.delta_c * (1 - 1e-6):
            return [pending(claim, paper, r.why_not())]
        f = r.force_at(self.delta_c)
        v = verdict_rel(f, self.force, self.tol)
        return [Row(claim, paper, force(f), rel(f, self.force), v, note_text(self.note, r, _all) if v != "agrees" else "")]


def note_text(note, r, all_results):
    """A note is a string or a function of (Result, all results) that writes it from the run's numbers."""
    return note(r, all_results) if callable(note) else note


@dataclass
class CubicExponent:
    """The force curves upwards, nearly cubic (eqn 16): the log-log exponent of F over the upper half of
    the curve against that of eqn (17) on the same range: (17a) for a compressible gas (Reissner plus
    16a, with P0), (17b) otherwise (what the paper fits to an incompressible core)."""
    source: str
    note: object = ""          # string or function (r, all_results) -> str, used when the row differs
    sensitivity: str = ""      # a case that reruns this one with a weaker, shorter-range film

    def rows(self, r, all_results):
        if not r.has_curve:
            return [pending("cubic law (16), log-log exponent of F on the upper half of the curve, %s"
                            % self.source, "3 (16)", r.why_not())]
        fit = r.cubic_fit()
        claim = "cubic law (16), log-log exponent of F on the upper half of the curve, compared with eqn " \
                "(%s) on the same range, %s" % (fit["law"] if fit else "17", self.source)
        if fit is None:
            return [pending(claim, "3 (16)", "too few points")]
        law = fit["law"]
        paper = "3 (16); %.2f for eqn (%s) on the same range" % (fit[law], law)
        code = "%.2f on Delta_C = %s-%s" % (fit["code"], length(fit["lo"]), length(fit["hi"]))
        if law == "17a":
            code += " (eqn 17b, incompressible, would give %.2f)" % fit["17b"]
        v = verdict_rel(fit["code"], fit[law], TOL_ASYMPTOTIC)
        if not r.complete:
            return [Row(claim, paper, code, "", PENDING,
                        "the curve stopped at Delta_C = %s: %s" % (length(r.reached), r.reason))]
        note = ""
        if v != AGREES:
            note = note_text(self.note, r, all_results) or adhesive_patch_note(r)
            if self.sensitivity:
                sens = all_results.get(self.sensitivity)
                base = all_results.get(CASES[self.sensitivity].sensitivity_of)
                if base is not None and base is not r and base.has_curve and r.meta and base.cubic_fit():
                    g, gb = r.meta["dimensionless_groups"], base.meta["dimensionless_groups"]
                    same = all(abs(gb[k] / g[k] - 1) < 0.05 for k in ("kb_hat", "PA_hat"))
                    note += (" %s has %s kb^ = %.2g (%.2g here) and PA^ = %.3g (%.3g here), with a flat "
                             "cantilever; its exponent is %.2f on its own upper half."
                             % (base.name, "this case's" if same else "another", gb["kb_hat"], g["kb_hat"],
                                gb["PA_hat"], g["PA_hat"], base.cubic_fit()["code"]))
                note = (note + " " if note else "") + film_sensitivity_note(base, sens)
        return [Row(claim, paper, code, "%+.2f against (%s)" % (fit["code"] - fit[law], law), v, note)]


def film_sensitivity_note(r, s):
    """What the rerun with a weaker, shorter-range film (case s) showed about this case's exponent."""
    name = getattr(s, "name", None)
    if s is None or not s.has_curve or s.cubic_fit() is None or r is None or not r.has_curve:
        return "The film-sensitivity run and its base case are not both in this report (or one gave no curve)."
    b = s.cubic_fit()
    a = r.cubic_fit(b["lo"], b["hi"])  # the base case on the rerun's range
    law = a["law"]
    gap = a[law] - a["code"]
    share = (b["code"] - a["code"]) / gap if gap else 0.0
    g, gs = r.meta["dimensionless_groups"], s.meta["dimensionless_groups"]
    da, das = r.meta["case"]["cantilever"]["delta_a_m"], s.meta["case"]["cantilever"]["delta_a_m"]
    a0, a0s = float(r.mono["contact_radius_m"][0]), float(s.mono["contact_radius_m"][0])
    verdict = ("so the film's adhesive patch accounts for the difference (an input of the case, not the model)"
               if share > 0.8 else
               "so the film is not the cause: the exponent stays below (%s) with a weak, short-range film, and the "
               "difference lies in (%s) itself, whose cubic term assumes a contact small against R0" % (law, law)
               if share < 0.2 else
               "so the film accounts for %.0f%% of the difference; the rest remains with a film that leaves almost "
               "no contact at F = 0, so it lies between the model and the leading-order law (%s) at these "
               "deformations (Delta/R0 up to %.2f per pole), not in the film" % (100 * share, law,
                                                                               b["hi"] / 2 / s.radius))
    return ("Film-sensitivity run `%s` (W0^ = %.2g instead of %.2g, deltaA = %s instead of %s): contact radius "
            "at F = 0 %.2f R0 instead of %.2f R0; on Delta_C = %s-%s its exponent is %.2f where %s gives %.2f and "
            "(%s) %.2f: it moves %.0f%% of the way to (%s), %s."
            % (name, gs["W0_hat"], g["W0_hat"], length(das), length(da), a0s / s.radius, a0 / r.radius,
               length(b["lo"]), length(b["hi"]), b["code"], r.name, a["code"], law, a[law],
               100 * share, law, verdict))


@dataclass
class PogorelovExponent:
    """After buckling the force grows like Delta^(1/2) (eqn 14)."""
    source: str

    def rows(self, r, _all):
        claim = "post-buckling growth F ~ Delta^(1/2) (14), %s" % self.source
        if not r.has_curve or r.buckling is None:
            return [pending(claim, "exponent 0.5", r.why_not() if not r.has_curve else r.no_buckling_text())]
        fit = r.post_buckling_fit()
        if fit is None:
            return [pending(claim, "exponent 0.5", "too few points after the buckling point")]
        code = "exponent %.2f on Delta_C = %s-%s; F / F_(14) = %.2f at the end" % (
            fit["exponent"], length(fit["lo"]), length(fit["hi"]), fit["ratio_end"])
        return [Row(claim, "exponent 0.5", code, "%+.2f" % (fit["exponent"] - 0.5),
                    verdict_rel(fit["exponent"], 0.5, TOL_ASYMPTOTIC))]


@dataclass
class PressureRing:
    """After buckling the disjoining pressure is a ring load at the edge of the dimple."""
    source: str

    def rows(self, r, _all):
        claim = "post-buckling Pi^ is a ring load at the edge of the dimple, %s" % self.source
        paper = "peak near the contact edge, pole unloaded"
        if not r.has_curve or r.buckling is None:
            return [pending(claim, paper, r.why_not() if not r.has_curve else r.no_buckling_text())]
        s = r.shapes[-1] if r.shapes else None
        if s is None or s["delta_c"] < 1.2 * r.buckling["delta_c"]:
            return [pending(claim, paper, "no shape beyond 1.2 x the buckling point")]
        a = r.contact_radius_at(s["delta_c"])
        ok = s["peak_r"] >= 0.5 * a and s["pole_pi"] < 0.1 * s["peak_pi"]
        code = "at Delta_C = %s: peak Pi^ = %.3g at sigma = %s (contact radius %s), Pi^(pole) = %.2g" % (
            length(s["delta_c"]), s["peak_pi"], length(s["peak_r"]), length(a), s["pole_pi"])
        return [Row(claim, paper, code, "", "agrees" if ok else "differs")]


@dataclass
class DimpleAfterBuckling:
    """Shapes: a flat contact before buckling, a dimple after it (Fig. 5c-e). A dimple counts when
    the pole lies more than one shell thickness below the highest point of the upper half."""
    source: str

    def rows(self, r, _all):
        claim = "flat contact before buckling, dimple after, %s" % self.source
        paper = "dimple depth < h before, > h after"
        if not r.has_curve or r.buckling is None or not r.shapes:
            why = r.why_not() if not r.has_curve else \
                r.no_buckling_text() if r.buckling is None else "no shapes written"
            return [pending(claim, paper, why)]
        before = [s for s in r.shapes if s["delta_c"] < 0.9 * r.buckling["delta_c"]]
        after = [s for s in r.shapes if s["delta_c"] > 1.2 * r.buckling["delta_c"]]
        if not (before and after):
            return [pending(claim, paper, "no shapes on both sides of the buckling point")]
        b, a = before[-1], after[-1]
        h = r.thickness
        code = "depth %s at Delta_C = %s, %s at Delta_C = %s (h = %s)" % (
            length(b["dimple"]), length(b["delta_c"]), length(a["dimple"]), length(a["delta_c"]), length(h))
        return [Row(claim, paper, code, "", "agrees" if b["dimple"] < h < a["dimple"] else "differs")]


def window_exponents(d, f, lo, hi, parts):
    """Log-log exponents of F on `parts` windows of equal width in ln Delta_C between lo and hi."""
    edges = np.exp(np.linspace(math.log(lo), math.log(hi), parts + 1))
    out = []
    for a, b in zip(edges[:-1], edges[1:]):
        w = (d >= a * (1 - 1e-9)) & (d <= b * (1 + 1e-9))
        out.append((float(a), float(b), loglog_slope(d[w], f[w])))
    return out


@dataclass
class Upturn:
    """Fig. 4(b): from Delta = 100 nm on the curve turns upwards (gas compression): the local log-log
    exponent of F grows with the deformation (a curve that is only stiffer than eqn (14) but keeps
    flattening, as a Pogorelov curve does, is no upturn)."""
    from_delta_c: float      # 0: from 1.1 x afmshell's buckling point
    source: str
    parts: int = 3

    def start(self, r):
        if self.from_delta_c:
            return self.from_delta_c
        return 1.1 * r.buckling["delta_c"] if r.has_curve and r.buckling else None

    def _windows(self, r):
        d, f = r.mono["delta_c_m"], r.mono["force_N"]
        return window_exponents(d, f, self.start(r), r.reached, self.parts)

    def numbers(self, r, _all):
        lo = self.start(r)
        if not r.has_curve or lo is None or r.reached < 1.2 * lo:
            return {}
        n = [x for _, _, x in self._windows(r)]
        return {"upturn_exponent_first": n[0], "upturn_exponent_last": n[-1],
                "upturn_exponent_rise": min(b - a for a, b in zip(n[:-1], n[1:]))} if None not in n else {}

    def rows(self, r, _all):
        lo = self.start(r)
        claim = "curved upwards %s: local log-log exponent of F increasing with Delta_C, %s" % (
            ("from Delta_C = %s" % length(self.from_delta_c)) if self.from_delta_c else "after the buckling point",
            self.source)
        paper = "exponent rising window by window (%d windows equal in ln Delta_C)" % self.parts
        if not r.has_curve or lo is None or r.reached < 1.2 * lo:
            return [pending(claim, paper, r.why_not() if not r.has_curve or lo else r.no_buckling_text())]
        win = self._windows(r)
        if any(x is None for _, _, x in win):
            return [pending(claim, paper, "fewer than 3 points in a window")]
        n = [x for _, _, x in win]
        code = "exponents %s on Delta_C = %s" % (", ".join("%.2f" % x for x in n),
                                                  ", ".join("%s-%s" % (length(a), length(b)) for a, b, _ in win))
        if r.buckling and self.from_delta_c:
            d, f = r.mono["delta_c_m"], r.mono["force_N"]
            w = (d >= 1.1 * r.buckling["delta_c"]) & (d <= self.from_delta_c)
            pb = loglog_slope(d[w], f[w])
            if pb is not None:
                code += "; %.2f on the post-buckling part %s-%s" % (pb, length(1.1 * r.buckling["delta_c"]),
                                                                    length(self.from_delta_c))
        ratio = r.mono["force_N"][-1] / r.pogorelov_force(r.reached)
        code += "; F / F_(14) = %.2f at the end" % ratio
        rising = all(b > a for a, b in zip(n[:-1], n[1:]))
        return [Row(claim, paper, code, "%+.2f from first to last window" % (n[-1] - n[0]),
                    AGREES if rising else DIFFERS)]


@dataclass
class ShapeLabel:
    """A deformation at which the paper draws a shape (a label, not a measured point): what the code's
    shape there looks like, as information."""
    delta_over_h: float
    source: str

    def rows(self, r, _all):
        claim = "shape drawn at Delta/h = %.3g, %s" % (self.delta_over_h, self.source)
        paper = "buckled shape with a dimple (the paper prints no buckling point; this is a shape label)"
        if not r.has_curve or not r.shapes or not r.thickness:
            return [pending(claim, paper, r.why_not() if not r.has_curve else "no shapes written")]
        s = min(r.shapes, key=lambda x: abs(x["delta_c"] / 2 / r.thickness - self.delta_over_h))
        b = r.buckling["delta_c"] / 2 / r.thickness if r.buckling else None
        code = "shape at Delta/h = %.3g: dimple depth %.3g h; afmshell's buckling point at Delta/h = %s" % (
            s["delta_c"] / 2 / r.thickness, s["dimple"] / r.thickness, "%.3g" % b if b else "none")
        return [Row(claim, paper, code, "", INFORMATION,
                    "information: Fig. 6(b) labels shapes by Delta/h; %s" % (
                        "the code's shape at the first label is already buckled (dimple deeper than h)"
                        if s["dimple"] > r.thickness else
                        "the code's shape at the first label has no dimple deeper than h"))]


@dataclass
class PairComparison:
    """Fig. 11: the eqn-17 pair captures the linear (Reissner) part of the Mercade-Prieto pair's curve and
    underestimates the force at larger deformations (section III-C; the paper does not say the two curves
    coincide: with the Mercade-Prieto pair the simulation fits the experiment in both parts, with the
    eqn-17 pair only in the linear part)."""
    other: str
    source: str

    def numbers(self, r, all_results):
        """pair_slope_ratio, pair_force_ratio_end (this case / the other) for expected.json."""
        o = all_results.get(self.other)
        if o is None or not (r.has_curve and o.has_curve):
            return {}
        n = {}
        if r.reissner and o.reissner:
            n["pair_slope_ratio"] = r.reissner["slope"] / o.reissner["slope"]
        common = min(r.reached, o.reached)
        if common >= 0.1 * 2 * r.radius:
            n["pair_force_ratio_end"] = r.force_at(common) / o.force_at(common)
            n["pair_common_delta_c_m"] = common
        return n

    def rows(self, r, all_results):
        o = all_results.get(self.other)
        rows = []
        claim1 = "same initial (Reissner) slope as %s, %s: 'accurately captures the linear regime'" % (
            self.other, self.source)
        claim2 = "force below %s at large deformation, %s: 'underestimating the force required to generate " \
                 "larger deformations'" % (self.other, self.source)
        same = "equal slopes (eqn 13a's slope ratio %.3f)" % (r.reissner_force(1.0) / o.reissner_force(1.0)) \
            if (o and r.meta and o.meta) else \
            "equal slopes"
        if o is None or not (r.has_curve and o.has_curve):
            why = r.why_not() if not r.has_curve else (o.why_not() if o else "%s not run" % self.other)
            return [pending(claim1, same, why), pending(claim2, "lower force", why)]
        n = self.numbers(r, all_results)
        if "pair_slope_ratio" in n:
            ratio = n["pair_slope_ratio"]
            rows.append(Row(claim1, same, "slope ratio %.3f (%.4g / %.4g N/m)" % (
                ratio, r.reissner["slope"], o.reissner["slope"]), rel(ratio, 1.0),
                verdict_rel(ratio, 1.0, TOL_ASYMPTOTIC)))
        else:
            short = [x for x in (r, o) if not x.reissner]
            rows.append(pending(claim1, same, "; ".join("fewer than 3 points in the linear window of %s: %s"
                                                        % (x.name, x.why_not()) for x in short)))
        if "pair_force_ratio_end" not in n:
            common = min(r.reached, o.reached)
            rows.append(pending(claim2, "lower force at large Delta_C",
                                "common range ends at Delta_C = %s (Delta_C/D0 = %.3f): %s"
                                % (length(common), common / (2 * r.radius), r.reason or o.reason)))
        else:
            common = n["pair_common_delta_c_m"]
            f17 = (r.reissner_force(common) + r.cubic_force(common)) / (o.reissner_force(common) +
                                                                       o.cubic_force(common))
            rows.append(Row(claim2, "lower force; eqn (17b) gives the ratio %.3f" % f17,
                            "F ratio %.3f at Delta_C = %s (Delta_C/D0 = %.2f; %s against %s)" % (
                                n["pair_force_ratio_end"], length(common), common / (2 * r.radius),
                                force(r.force_at(common)), force(o.force_at(common))),
                            "", "agrees" if n["pair_force_ratio_end"] < 1 else "differs"))
        return rows


@dataclass
class NoDimple:
    """Shapes: the contact stays flat (no inverted cap): at every shape the pole lies less than one
    shell thickness below the highest point of the upper half (Fig. 11(b): elongated shapes, no buckling)."""
    source: str

    def numbers(self, r, _all):
        if not (r.shapes and r.thickness):
            return {}
        return {"max_dimple_over_h": max(s["dimple"] for s in r.shapes) / r.thickness}

    def rows(self, r, _all):
        claim = "flat contact, no dimple at the shapes drawn, %s" % self.source
        paper = "dimple depth < h"
        if not r.has_curve or not r.shapes:
            return [pending(claim, paper, r.why_not() if not r.has_curve else "no shapes written")]
        worst = max(r.shapes, key=lambda s: s["dimple"])
        eq = ", ".join("%s" % length(s["data"]["r_m"].max()) for s in r.shapes)
        code = "largest depth %s at Delta_C = %s (h = %s, %.3g h); equatorial radius %s at the shapes (R0 = %s)" % (
            length(worst["dimple"]), length(worst["delta_c"]), length(r.thickness), worst["dimple"] / r.thickness,
            eq, length(r.radius))
        return [Row(claim, paper, code, "", "agrees" if worst["dimple"] < r.thickness else "differs")]


@dataclass
class StretchBendShares:
    """Fig. 11(d): stretching and bending both dominant at small deformations (same order), stretching
    dominating bending at large deformations."""
    source: str

    def _shares(self, r):
        if not (r.has_curve and r.reissner):
            return None
        d, ws, wb = r.mono["delta_c_m"], r.energy("W_stretch_J"), r.energy("W_bend_J")
        w = (d >= r.reissner["lo"]) & (d <= r.reissner["hi"])
        if w.sum() < 3 or ws[-1] <= 0:
            return None
        return {"small": float(np.min(np.minimum(ws[w], wb[w]) / np.maximum(ws[w], wb[w]))),
                "end": float(wb[-1] / ws[-1])}

    def numbers(self, r, _all):
        x = self._shares(r)
        return {"bend_stretch_same_order_linear": x["small"], "bend_over_stretch_end": x["end"]} if x else {}

    def rows(self, r, _all):
        claim1 = "stretching and bending both dominant at small deformations, %s" % self.source
        claim2 = "stretching dominates bending at large deformations, %s" % self.source
        paper1 = "min(W_str, W_b) / max(W_str, W_b) >= %g in the linear window" % SAME_ORDER
        x = self._shares(r)
        if x is None:
            why = r.why_not() if not r.has_curve else "no linear window"
            return [pending(claim1, paper1, why), pending(claim2, "W_b < W_str at the end", why)]
        lo, hi = length(r.reissner["lo"]), length(r.reissner["hi"])
        rows = [Row(claim1, paper1, "%.2f (smallest on Delta_C = %s-%s)" % (x["small"], lo, hi), "",
                    "agrees" if x["small"] >= SAME_ORDER else "differs")]
        code2 = "W_b / W_str = %.2f at Delta_C = %s" % (x["end"], length(r.reached))
        if not r.complete:
            rows.append(Row(claim2, "W_b < W_str at the end", code2, "", "not reproduced yet",
                            "the curve stopped at Delta_C = %s: %s" % (length(r.reached), r.reason)))
        else:
            rows.append(Row(claim2, "W_b < W_str at the end", code2, "", "agrees" if x["end"] < 1 else "differs"))
        return rows


@dataclass
class PressurePlateau:
    """Fig. 11(c): Pi^ like a point load at small deformations, then "a similar pattern with" the PLA
    capsules of Fig. 10(d), a plateau over the contact region. The paper's fuller description of that
    pattern (Fig. 8(b)): "The plateau is followed by a local maximum in the disjoining pressure at the
    edge of the transition region". Agrees when the pole carries at least half the peak Pi^ at the
    largest shape (a plateau without a marked rim); with a flat inner contact and a higher rim maximum
    the text cannot decide (it gives no height for the maximum): undetermined."""
    source: str

    def numbers(self, r, _all):
        return {"pole_over_peak_pi_last": r.shapes[-1]["pole_pi"] / r.shapes[-1]["peak_pi"]} if r.shapes else {}

    @staticmethod
    def inner_spread(r, s):
        """max/min of Pi^ over the inner half of the contact (1 = flat), or None."""
        a = r.contact_radius_at(s["delta_c"])
        p = s["data"]
        w = (p["s0"] <= math.pi / 2) & (p["r_m"] <= 0.5 * a)
        pi = p["Pi_cantilever_hat"][w]
        return float(pi.max() / pi.min()) if w.sum() >= 3 and pi.min() > 0 else None

    def rows(self, r, _all):
        claim = "Pi^ forms a plateau over the contact at the largest shape, %s" % self.source
        paper = "plateau over the contact, 'followed by a local maximum ... at the edge of the transition region'"
        if not r.has_curve or not r.shapes:
            return [pending(claim, paper, r.why_not() if not r.has_curve else "no shapes written")]
        parts = ["Delta_C = %s: peak %.3g at sigma = %s, pole %.2f of it (contact radius %s)" % (
            length(s["delta_c"]), s["peak_pi"], length(s["peak_r"]), s["pole_pi"] / s["peak_pi"],
            length(r.contact_radius_at(s["delta_c"]))) for s in r.shapes]
        last = r.shapes[-1]
        ratio = last["pole_pi"] / last["peak_pi"]
        if ratio >= 0.5:
            return [Row(claim, paper, "; ".join(parts), "", AGREES)]
        spread = self.inner_spread(r, last)
        a = r.contact_radius_at(last["delta_c"])
        note = ("at the largest shape (Delta_C = %s) Pi^ %s over the inner half of the contact and peaks at "
                "sigma = %.2f of the contact radius, %.3g times the pole value: a plateau followed by a maximum at the "
                "edge of the contact, the pattern the paper's Fig. 8(b) text describes ('The plateau is followed by "
                "a local maximum in the disjoining pressure at the edge of the transition region'). The paper gives "
                "no height for that maximum and describes the figure in words only, so the criterion "
                "(pole >= 0.5 of the peak) is stricter than the text: undetermined, not differs."
                % (length(last["delta_c"]),
                   ("varies by a factor %.2f" % spread) if spread else "is not positive",
                   last["peak_r"] / a, 1 / ratio if ratio > 0 else float("inf")))
        return [Row(claim, paper, "; ".join(parts), "", UNDETERMINED, note)]


@dataclass
class CubicForceRatio:
    """Fig. 10: the cubic rule (16b) applied to the curve recovers E (section III-C): F at the end of the
    curve against eqn (16b) with the case's chi, within the asymptotic tolerance."""
    source: str

    def numbers(self, r, _all):
        return {"cubic_force_ratio_end": float(r.mono["force_N"][-1] / r.cubic_force(r.reached))} \
            if r.has_curve and r.reached > 0 else {}

    def rows(self, r, _all):
        claim = "F against the cubic rule (16b) at the end of the curve, %s" % self.source
        if not r.has_curve:
            return [pending(claim, "F / F_(16b) = 1", r.why_not())]
        ratio = self.numbers(r, _all)["cubic_force_ratio_end"]
        code = "F / F_(16b) = %.3f at Delta_C = %s (Delta_C/D0 = %.2f; %s)" % (
            ratio, length(r.reached), r.reached / (2 * r.radius), force(float(r.mono["force_N"][-1])))
        if not r.complete:
            return [Row(claim, "F / F_(16b) = 1", code, "", "not reproduced yet",
                        "the curve stopped at Delta_C = %s: %s" % (length(r.reached), r.reason))]
        return [Row(claim, "F / F_(16b) = 1", code, rel(ratio, 1.0), verdict_rel(ratio, 1.0, TOL_ASYMPTOTIC))]


@dataclass
class BendingNegligible:
    """Fig. 10(e): most of the energy is stretching, bending negligible (W_b / W_str < SAME_ORDER at the end)."""
    source: str

    def numbers(self, r, _all):
        ws, wb = r.energy("W_stretch_J"), r.energy("W_bend_J")
        return {"bend_over_stretch_end": float(wb[-1] / ws[-1])} if r.has_curve and ws[-1] > 0 else {}

    def rows(self, r, _all):
        claim = "stretching carries most of the energy, bending negligible, %s" % self.source
        paper = "W_b / W_str < %g at the end" % SAME_ORDER
        n = self.numbers(r, _all) if r.has_curve else {}
        if not n:
            return [pending(claim, paper, r.why_not())]
        code = "W_b / W_str = %.3g at Delta_C = %s" % (n["bend_over_stretch_end"], length(r.reached))
        return [Row(claim, paper, code, "", "agrees" if n["bend_over_stretch_end"] < SAME_ORDER else "differs")]


@dataclass
class ElasticDominant:
    """Fig. 8(a): "The dominant energies are the elastic components, i.e. stretching and bending": at the
    paper's shapes the largest |W_i| (stretching, bending, interaction, gas, surface) is an elastic one."""
    at: tuple
    source: str

    def rows(self, r, _all):
        claim = "the elastic energies are the largest components at Delta_C = %s, %s" % (
            ", ".join(length(x) for x in self.at), self.source)
        paper = "largest |W_i| is stretching or bending"
        if not r.has_curve or r.reached < max(self.at) * (1 - 1e-6):
            return [pending(claim, paper, r.why_not())]
        names = [("W_stretch_J", "stretching"), ("W_bend_J", "bending"), ("W_int_J", "interaction"),
                 ("W_gas_J", "gas"), ("W_surface_J", "surface")]
        d = r.mono["delta_c_m"]
        parts, ok = [], True
        for x in self.at:
            mags = [(abs(float(np.interp(x, d, r.energy(c)))), n) for c, n in names]
            top = max(mags)
            elastic = max(m for m in mags if m[1] in ("stretching", "bending"))
            ok &= top[1] in ("stretching", "bending")
            parts.append("%s: %s largest (elastic %.2g of it)" % (length(x), top[1], elastic[0] / top[0]))
        first, changes = r.energy_crossovers()
        without = all(max((abs(float(np.interp(x, d, r.energy(c)))), n) for c, n in names if n != "interaction")[1]
                      in ("stretching", "bending") for x in self.at)
        note = "" if ok else ("the largest |W_i^| is %s at the start and changes at %s. The paper's text names the "
                              "elastic, gas-compression and surface energies of Fig. 8(a) and does not say whether its "
                              "W_i include the interaction energy of the film; without it the elastic energies are "
                              "%s at the three deformations."
                              % (first, ", ".join("Delta_C = %s (%s)" % (length(x), w) for x, w in changes) or
                                 "no Delta_C", "the largest" if without else "not the largest"))
        return [Row(claim, paper, "; ".join(parts), "", AGREES if ok else DIFFERS, note)]


@dataclass
class SymmetricPressure:
    """Fig. 8(b): "the flat cantilever and substrate surfaces are characterized by the same properties
    (W0, deltaA) ... Therefore the two profiles must be symmetric for the same deformation and this is
    indeed reflected in the numerically obtained profiles": Pi^ on the cantilever against Pi^ on the
    substrate at the mirrored point, at every shape."""
    source: str

    def numbers(self, r, _all):
        if not r.shapes:
            return {}
        worst = 0.0
        for sh in r.shapes:
            p = sh["data"]
            north = p["s0"] <= math.pi / 2
            mirror = np.interp(math.pi - p["s0"][north], p["s0"], p["Pi_substrate_hat"])
            top = max(np.abs(p["Pi_cantilever_hat"][north]).max(), 1e-300)
            worst = max(worst, float(np.abs(p["Pi_cantilever_hat"][north] - mirror).max() / top))
        return {"pressure_asymmetry_max": worst}

    def rows(self, r, _all):
        claim = "cantilever and substrate Pi^ profiles symmetric, %s" % self.source
        paper = "max |Pi^_cantilever - Pi^_substrate(mirror)| / max Pi^ <= 1e-3"
        if not r.has_curve or not r.shapes:
            return [pending(claim, paper, r.why_not() if not r.has_curve else "no shapes written")]
        x = self.numbers(r, _all)["pressure_asymmetry_max"]
        return [Row(claim, paper, "%.2g at the %d shapes" % (x, len(r.shapes)), "", AGREES if x <= 1e-3 else DIFFERS)]


@dataclass
class ForceAgainst17b:
    """Information: F at the end of the curve against eqn (17b) with the case's chi and kb (for a pair of
    parameters the paper fitted with (17) to a measured curve, the measured curve's own fit)."""
    source: str

    def numbers(self, r, _all):
        return {"force_over_17b_end": float(r.mono["force_N"][-1] / (r.reissner_force(r.reached) +
                                                                     r.cubic_force(r.reached)))} \
            if r.has_curve else {}

    def rows(self, r, _all):
        claim = "F at the end of the curve against eqn (17b) with the case's parameters, %s" % self.source
        if not r.has_curve:
            return [pending(claim, "F_(17b)", r.why_not())]
        f17 = r.reissner_force(r.reached) + r.cubic_force(r.reached)
        x = self.numbers(r, _all)["force_over_17b_end"]
        return [Row(claim, force(f17), "%s at Delta_C = %s" % (force(float(r.mono["force_N"][-1])), length(r.reached)),
                    rel(x, 1.0), INFORMATION,
                    "information: the paper fitted these parameters with (17) to the measured curve and says the "
                    "simulation with them underestimates the force at larger deformations; the measured curve is "
                    "not in the repository, so (17b) stands in for it here (F / F_(17b) = %.2f)" % x)]


@dataclass
class LoadAtTransition:
    """Fig. 8(b): "The profile of the disjoining pressure resembles that of a point load placed at the pole
    region and is gradually displaced ... Most of the loading is concentrated around the transition region,
    while at the contact area the disjoining pressure assumes lower values": at the first shape the peak
    Pi^ lies at the pole (within a tenth of the contact radius), at the last one near the contact edge
    (beyond half the contact radius) with the pole below half the peak."""
    source: str

    def rows(self, r, _all):
        claim = "Pi^ a point load at the pole first, then concentrated at the transition region, %s" % self.source
        paper = "first shape: peak at the pole; last: peak at sigma >= 0.5 contact radius, pole < 0.5 peak"
        if not r.has_curve or len(r.shapes) < 2:
            return [pending(claim, paper, r.why_not() if not r.has_curve else "fewer than two shapes")]
        first, last = r.shapes[0], r.shapes[-1]
        a0, a1 = r.contact_radius_at(first["delta_c"]), r.contact_radius_at(last["delta_c"])
        ok = first["peak_r"] <= 0.1 * a0 and last["peak_r"] >= 0.5 * a1 and last["pole_pi"] < 0.5 * last["peak_pi"]
        code = "Delta_C = %s: peak at sigma = %.2f a, pole %.2f of it; Delta_C = %s: peak at sigma = %.2f a, pole " \
               "%.2f of it (a = contact radius)" % (
                   length(first["delta_c"]), first["peak_r"] / a0, first["pole_pi"] / first["peak_pi"],
                   length(last["delta_c"]), last["peak_r"] / a1, last["pole_pi"] / last["peak_pi"])
        return [Row(claim, paper, code, "", AGREES if ok else DIFFERS)]


@dataclass
class FilmSensitivity:
    """A rerun of `base` with a weaker, shorter-range film: how far its cubic exponent moves."""
    base: str

    def rows(self, r, all_results):
        claim = "upper-half exponent with a weak, short-range film, against %s and eqn (17)" % self.base
        b = all_results.get(self.base)
        if not r.has_curve or r.cubic_fit() is None:
            return [pending(claim, "eqn (17)", r.why_not())]
        fit = r.cubic_fit()
        code = "%.2f on Delta_C = %s-%s; contact radius at F = 0: %.2f R0" % (
            fit["code"], length(fit["lo"]), length(fit["hi"]), float(r.mono["contact_radius_m"][0]) / r.radius)
        note = film_sensitivity_note(b, r) if b is not None and b.has_curve else \
            "the base case %s is not in this report" % self.base
        return [Row(claim, "%.2f for eqn (%s)" % (fit[fit["law"]], fit["law"]), code,
                    "%+.2f against (%s)" % (fit["code"] - fit[fit["law"]], fit["law"]), FINDING, note)]


@dataclass
class ForceAgainstBase:
    """A rerun of `base` with one input changed: the force at the end of the common range, both runs and
    the laws (17a), (17b)."""
    base: str
    changed: str

    def numbers(self, r, all_results):
        b = all_results.get(self.base)
        if not (r.has_curve and b is not None and b.has_curve):
            return {}
        dc = min(r.reached, b.reached)
        return {"force_ratio_to_base": r.force_at(dc) / b.force_at(dc)}

    def rows(self, r, all_results):
        claim = "F at the end against %s (%s)" % (self.base, self.changed)
        b = all_results.get(self.base)
        if not (r.has_curve and b is not None and b.has_curve):
            return [pending(claim, "-", r.why_not() if not r.has_curve else "%s not in this report" % self.base)]
        dc = min(r.reached, b.reached)
        f, fb = r.force_at(dc), b.force_at(dc)
        code = "%s here, %s in %s at Delta_C = %s" % (force(f), force(fb), self.base, length(dc))
        laws = "(17a): %s here, %s there; (17b): %s" % (
            force(r.reissner_force(dc) + r.cubic_force_gas(dc)), force(b.reissner_force(dc) + b.cubic_force_gas(dc)),
            force(b.reissner_force(dc) + b.cubic_force(dc)))
        return [Row(claim, laws, code, "%s against the base" % rel(f, fb), FINDING)]


@dataclass
class IntegratorAgreement:
    """The case run a second time with the other ODE integrator (odeint / CVODES): the two curves."""
    kind = "check"

    def numbers(self, r, _all):
        o = r.other_integrator_curve()
        if not (r.has_curve and o):
            return {}
        d = r.mono["delta_c_m"]
        w = d <= o["delta_c_m"][-1] * (1 + 1e-12)
        df = np.abs(r.mono["force_N"][w] - np.interp(d[w], o["delta_c_m"], o["force_N"]))
        return {"integrator_max_dF_rel": float(df.max() / np.abs(r.mono["force_N"]).max())}

    def rows(self, r, _all):
        claim = "the two ODE integrators (odeint, CVODES) give the same curve"
        paper = "max |F_1 - F_2| / F_max <= 1e-4"
        o = r.other_integrator_curve()
        if not (r.has_curve and o):
            return [pending(claim, paper, r.why_not() if not r.has_curve else
                            "the run with the other integrator gave no curve: %s" % r.other_integrator_why())]
        x = self.numbers(r, _all)["integrator_max_dF_rel"]
        code = "max |dF| / F_max = %.2g (%s against %s, %d points)" % (
            x, r.integrator, o["integrator"], len(r.mono["delta_c_m"]))
        return [Row(claim, paper, code, "", AGREES if x <= 1e-4 else DIFFERS)]


@dataclass
class InputSweep:
    """An input the paper does not print, found from where it moves afmshell's buckling point: before
    the case's own curve, `afmshell sweep --vary KEY=v1,...` on the case file, then the piecewise-linear
    root of buckling Delta_C(value) at `target` (`sweep_root`); the case then runs with that root in
    place of its file's value (`derived_case_file`)."""
    key: str            # a case key of `afmshell sweep --vary` (here the [effects] key `prestretch`)
    section: str        # the case file's section that holds it
    values: tuple
    target: float       # Delta_C [m] of the buckling point the value must give
    target_source: str
    points: int         # per curve of the sweep
    max_deformation: float
    target_range: tuple = ()   # a measured range of Delta_C [m] whose ends are also solved for (the note)
    curve_points: int = 100    # [run] points of the case's own curve at the root (its file keeps 100)

    def command(self, binary, case_file, out_dir, integrator):
        return [binary, "sweep", case_file, "--vary", "%s=%s" % (self.key, ",".join("%.10g" % v for v in self.values)),
                "--threads", "1", "--points", str(self.points), "--max-deformation", "%.6g nm" % (
                    self.max_deformation / NM), "--out", out_dir, "--fresh", "--quiet"] + (
            ["--integrator", integrator] if integrator else [])


def sweep_root(csv_path, key, target):
    """The sweep's table and the root: {"table": [(value, buckling Delta_C or None, status)], "root",
    "bracket", "why"}. The root is linear between the two neighbouring values whose buckling points
    bracket target, on the run of points from the first value on where the buckling point rises
    monotonically (beyond it the tracer's criterion may mark a later event); root None with the reason
    otherwise."""
    table = []
    with open(csv_path) as f:
        for row in csv.DictReader(f):
            b = row["buckling_delta_c_m"]
            table.append((float(row[key]), float(b) if b else None, row["status"]))
    out = {"table": table, "root": None, "bracket": None, "why": ""}
    for (v0, b0, _), (v1, b1, _) in zip(table, table[1:]):
        if b0 is None or b1 is None or b1 <= b0:
            out["why"] = "afmshell's buckling point does not rise monotonically from %s = %.8g to %.8g" % (
                key, v0, v1)
            break
        if b0 <= target <= b1:
            out["root"] = v0 + (v1 - v0) * (target - b0) / (b1 - b0)
            out["bracket"] = ((v0, b0), (v1, b1))
            out["why"] = ""
            break
    else:
        out["why"] = "no two neighbouring values of the sweep bracket Delta_C = %s" % length(target)
    return out


def read_sweep(r):
    """The Result's sweep (sweep_root of OUT/<case>/sweep/sweep.csv), or None."""
    sw = r.spec.sweep
    path = os.path.join(r.out_dir, "sweep", "sweep.csv")
    return sweep_root(path, sw.key, sw.target) if sw and os.path.exists(path) else None


LAPLACE_WATER = 0.072  # N/m, air-water surface tension: the Laplace pressure 2 sigma / R0 of a bare bubble


@dataclass
class SweptInput:
    """The root of the case's InputSweep and what it implies (metadata.json "effects"): information,
    the decisive rows are the buckling rows of the curve run at the root."""
    kind = "paper"

    def numbers(self, r, _all):
        s = read_sweep(r)
        if not (s and s["root"] is not None and r.meta):
            return {}
        e = r.meta.get("effects", {})
        return {"prestretch_root_minus_1": s["root"] - 1.0,
                "unloaded_tension_N_per_m": e.get("unloaded_tension_N_per_m"),
                "prestress_overpressure_Pa": e.get("prestress_overpressure_Pa")}

    def rows(self, r, _all):
        sw = r.spec.sweep
        claim = "%s that puts afmshell's buckling point at Delta_C = %s (%s): root of a sweep" % (
            sw.key, length(sw.target), sw.target_source)
        paper = "not printed"
        s = read_sweep(r)
        if s is None:
            return [pending(claim, paper, "the sweep gave no table: %s" % r.sweep_error)]
        table = "; ".join("%.6g: %s" % (v, length(b) if b is not None else "none (%s)" % st) for v, b, st in s["table"])
        sweep_note = "sweep (%s: afmshell's buckling Delta_C; %d points to %s per curve): %s." % (
            sw.key, sw.points, length(sw.max_deformation), table)
        if s["root"] is None:
            return [Row(claim, paper, "no root: %s" % s["why"], "", DIFFERS, sweep_note)]
        (v0, b0), (v1, b1) = s["bracket"]
        code = "%s = 1 + %.3g (linear between %.6g: %s and %.6g: %s)" % (
            sw.key, s["root"] - 1, v0, length(b0), v1, length(b1))
        ends = [sweep_root(os.path.join(r.out_dir, "sweep", "sweep.csv"), sw.key, x)["root"] for x in sw.target_range]
        if ends and None not in ends:
            sweep_note += " The measured range Delta_C = %s-%s needs %s = 1 + %.2g ... 1 + %.2g." % (
                length(sw.target_range[0]), length(sw.target_range[-1]), sw.key, ends[0] - 1, ends[-1] - 1)
        e = r.meta.get("effects", {}) if r.meta else {}
        if e.get("unloaded_tension_N_per_m") is not None:
            p_over, t0 = e["prestress_overpressure_Pa"], e["unloaded_tension_N_per_m"]
            code += "; T0 = %.3g N/m, P_over = %.3g kPa" % (t0, p_over / 1e3)
            sweep_note += (" At the root (metadata.json): unloaded tension T0 = %.3g N/m, Laplace overpressure "
                           "2 T0 / R0 = %.3g kPa (the gas at %.3g atm), stress-free radius R0 - %s; that is %.2g of "
                           "the Laplace pressure 2 x %.3g N/m / R0 = %.3g kPa of a bare air bubble of this radius in "
                           "water, and a membrane stress T0 / h = %.3g MPa."
                           % (t0, p_over / 1e3, (r.meta["case"]["fluid"]["ambient_pressure_Pa"] + p_over) / 101325,
                              length(r.radius - e["stress_free_radius_m"]), p_over / (2 * LAPLACE_WATER / r.radius),
                              LAPLACE_WATER, 2 * LAPLACE_WATER / r.radius / 1e3,
                              t0 / r.thickness / 1e6 if r.thickness else float("nan")))
        return [Row(claim, paper, code, "", INFORMATION, sweep_note)]


# --------------------------------------------------------------------------------------------
# The table of paper cases.
# --------------------------------------------------------------------------------------------
@dataclass
class CaseSpec:
    """What the paper shows and claims for one case file of cases/."""
    figure: str
    title: str
    groups: dict                    # printed dimensionless groups, as printed
    claims: list = field(default_factory=list)
    snapshots: tuple = None         # Delta_C [m] of the shapes to draw; None: the case file's
    snapshots_source: str = "the case file's [run] snapshots"
    group_notes: dict = field(default_factory=dict)   # reasoning when a printed group differs (str or function)
    teaching: bool = False
    sensitivity_of: str = ""        # a rerun of this paper case with one input changed: its rows are findings
    reissner_claim: bool = True     # the paper claims a linear Reissner part for this case
    reissner_claim_why: str = ""    # the paper's words when it does not
    other_integrator: bool = False  # also run with the other integrator and compare the curves
    sweep: InputSweep = None        # an unprinted input found by a sweep before the curve (run at the root)


# Notes are written from the run's own numbers (metadata.json, curve.csv, the other runs), never typed.
def printed_inputs_pa_note(r, _all, printed):
    """PA^ = P_A R0 / chi from the case's inputs against the printed group."""
    pa, r0, chi = r.meta["case"]["fluid"]["ambient_pressure_Pa"], r.radius, r.chi
    need = printed * chi / r0
    return ("PA^ = P_A R0 / chi = %.6g Pa x %s / %.3g N/m = %.3g from the case's inputs, printed %g; the printed PA^ "
            "needs P_A = %.4g Pa with this R0 and chi (or chi = %.3g N/m at this P_A). kb^ and W0^ of the same "
            "caption are in their own rows." % (pa, length(r0), chi, pa * r0 / chi, printed, need, pa * r0 / printed))


def fig9_pa_note(r, all_results):
    text = printed_inputs_pa_note(r, all_results, 2.3)
    s = all_results.get("lipid_abousaleh_fig9_pa2p3")
    if s is None or not (s.has_curve and r.has_curve):
        return text + " The run at the printed PA^ (case lipid_abousaleh_fig9_pa2p3) is not in this report."
    dc = min(r.reached, s.reached)
    f, fs = r.force_at(dc), s.force_at(dc)
    f17b = r.reissner_force(dc) + r.cubic_force(dc)
    a, b = (r.reissner_force(dc) + r.cubic_force_gas(dc)), (s.reissner_force(dc) + s.cubic_force_gas(dc))
    closer = "PA^ = 23" if abs(f - f17b) < abs(fs - f17b) else "PA^ = 2.3"
    return text + (" Run at the printed PA^ (case `lipid_abousaleh_fig9_pa2p3`, P_A = %.6g Pa): F = %s at Delta_C = "
                   "%s against %s with PA^ = %.3g (%s); (17a) gives %s at the printed PA^ and %s at the inputs' PA^. "
                   "Buckling: %s at the printed PA^, %s at the inputs'. The paper fitted "
                   "chi with (13) + (16b) on the measured curve and says 'the experimental and the numerical curves "
                   "are in excellent agreement'; (17b) with the case's chi gives %s there, closer to the run with %s. The "
                   "curve itself is not printed in numbers, so this is indirect: the claims checked (no buckling, "
                   "flattened shapes) hold with either P_A."
                   % (s.meta["case"]["fluid"]["ambient_pressure_Pa"], force(fs), length(dc), force(f),
                      r.meta["dimensionless_groups"]["PA_hat"], rel(fs, f), force(b), force(a),
                      "none" if not s.buckling else "at Delta_C = %s" % length(s.buckling["delta_c"]),
                      "none" if not r.buckling else "at Delta_C = %s" % length(r.buckling["delta_c"]),
                      force(f17b), closer))


def mf17_pa_note(r, all_results):
    fl, sh = r.meta["case"]["fluid"], r.shell
    e_h = r.chi
    return ("PA^ = P_A R0 / (E h) = %.6g Pa x %s / %.4g N/m = %.3g; P_A = 1e5 Pa would give %.3g. The printed 2.4e-3 "
            "needs E h = %.4g N/m (%.1f%% larger) at this P_A. kb^ of the same pair is in its own row."
            % (fl["ambient_pressure_Pa"], length(r.radius), e_h, fl["ambient_pressure_Pa"] * r.radius / e_h,
               1e5 * r.radius / e_h, fl["ambient_pressure_Pa"] * r.radius / 2.4e-3,
               100 * (fl["ambient_pressure_Pa"] * r.radius / 2.4e-3 / e_h - 1)))


def definity_w0_note(r, _all):
    w0 = r.meta["case"]["cantilever"]["w0_N_per_m"] if "w0_N_per_m" in r.meta["case"]["cantilever"] else None
    v = r.meta["dimensionless_groups"]["W0_hat"]
    return ("W0^ = w0 / chi = %s%.4g, which rounds to %.2g: the printed 5.2e-4 is the value truncated, not rounded "
            "(%s)." % (("%.3g / %.3g = " % (w0, r.chi)) if w0 else "", v, round_sig(v, 2), rel(5.2e-4, v)))


def tabletennis_a_note(r, _all):
    return ("the caption prints the magnitude; the case holds A^ = %.3g (A < 0) because eqn (2) is repulsive for "
            "A < 0, so A^ is compared by magnitude." % r.meta["dimensionless_groups"]["A_hat"])


def teaching_pogorelov_note(r, _all):
    dc = r.laws["buckling_delta_c_15_m"]
    return ("eqn (14) lies below the Reissner force (13b) at eqn (15)'s buckling point itself (%s against %s at "
            "Delta/h = 2.5), so a continuous curve cannot take eqn (14)'s magnitude after buckling; the header's "
            "number is eqn (14) alone. The exponent row tests the Pogorelov shape instead."
            % (force(float(r.pogorelov_force(dc))), force(r.reissner_force(dc))))


def manufacturer_note(r, all_results):
    """Why the manufacturer's Definity shell does not buckle with Fig. 7's potential, and what the
    weak-film rerun showed."""
    g = r.meta["dimensionless_groups"]
    k0 = float(r.mono["pole_curvature_per_m"][0])
    a0 = float(r.mono["contact_radius_m"][0])
    sv = r.meta.get("solver", {})
    text = ("with Fig. 7's potential copied onto this shell (W0^ = %.2g, kb^ = %.2g, W0^/kb^ = %.0f; deltaA = %.0f h) "
            "adhesion dominates bending: at F = 0 the pole curvature is %.3g /m (%s) and the flat adhesive contact "
            "has radius %s (%.2f R0), so there is no linear Reissner branch whose end afmshell's criterion could "
            "mark (the run took %d solves, %d failed, %.0f s)."
            % (g["W0_hat"], g["kb_hat"], g["W0_hat"] / g["kb_hat"],
               r.meta["case"]["cantilever"]["delta_a_m"] / r.thickness, k0,
               "inverted" if k0 < 0 else "not inverted", length(a0), a0 / r.radius, sv.get("solves", 0),
               sv.get("failed_solves", 0), r.seconds))
    s = all_results.get("definity_manufacturer_weak_film")
    if s is None or not s.has_curve:
        return text + " The weak-film rerun (case definity_manufacturer_weak_film) is not in this report."
    gs = s.meta["dimensionless_groups"]
    b = s.buckling
    text += (" The paper does not state the potential of its run. Rerun with a weak, short-range potential "
             "(case `definity_manufacturer_weak_film`: W0^/kb^ = %.2g, deltaA = %.2g h): "
             % (gs["W0_hat"] / gs["kb_hat"], s.meta["case"]["cantilever"]["delta_a_m"] / s.thickness))
    if b:
        text += ("afmshell's criterion finds buckling at Delta/h = %.2f (eqn 15: 2.5)%s, so the paper's claim holds "
                 "for this shell with a weak film: the difference here comes from the case's unstated input "
                 "(the potential), not from the model." % (b["delta_c"] / 2 / s.thickness,
                                                             ", with a dimple after it" if s.shapes and
                                                             max(x["dimple"] for x in s.shapes) > s.thickness
                                                             else ""))
    else:
        text += ("no buckling either, up to Delta_C = %s (%s): the difference is not explained by the potential."
                 % (length(s.reached), "complete" if s.complete else "stopped: " + s.reason))
    return text


PLA_NO_REISSNER = ("section III-C: PLA capsules 'exhibit a curved upwards regime in the f-d curve without an initial "
                   "linear regime'; for Fig. 10(a) 'the Reissner term is subdominant in eqn (17)'")

CASES = {
    "pahpss_fig4": CaseSpec(
        figure="Fig. 4", title="PAH/PSS polyelectrolyte microbubble (Elsner et al.)",
        groups={"kb_hat": "9.4e-7", "PA_hat": "1.3e-1", "W0_hat": "1.6e-6", "gamma_hat": "0"},
        claims=[BucklingAt(126 * NM, "eqn (15): Delta ~ 63 nm per pole", TOL_ASYMPTOTIC, information=True),
                BucklingInRange(50 * NM, 60 * NM, "measured (Elsner et al.)"),
                EnergyExchange("Fig. 4(e)"),
                GasShare(300 * NM, "same order", "Fig. 4(e): 'after Delta >= 100 nm [it] starts increasing and "
                         "becomes of the same order as elastic energies'",
                         "the end of the case's range, which the paper's text does not state (cases/pahpss_fig4.toml)"),
                Upturn(200 * NM, "Fig. 4(b): 'at higher deformations, i.e. Delta >= 100 nm, the FEM curve follows the "
                       "curved upwards regime'"),
                PressureRing("Fig. 4(d)"),
                DimpleAfterBuckling("Fig. 4(c)")],
        snapshots=(20 * NM, 80 * NM, 150 * NM, 200 * NM, 300 * NM),
        snapshots_source="not printed in the text; Delta = 10, 40, 75, 100, 150 nm per pole span Fig. 4(b) "
                         "before and after buckling"),
    "bisphere_table1a": CaseSpec(
        figure="Fig. 5 (dashed), Table 1a", title="biSphere PLA microbubble, Reissner-Pogorelov parameters",
        groups={"kb_hat": "3.3e-5", "PA_hat": "9.4e-4", "W0_hat": "4.6e-6", "gamma_hat": "0"},
        claims=[BucklingAt(180 * NM, "simulated, dashed curve of Fig. 5(b)"),
                GasShare(200 * NM, "insignificant", "section III-A: 'no significant contribution'")],
        snapshots=(60 * NM, 180 * NM, 200 * NM),
        snapshots_source="not printed; the linear part, the paper's buckling point and the end"),
    "bisphere_table1b": CaseSpec(
        figure="Fig. 5 (solid), Table 1b", title="biSphere PLA microbubble, buckling-point parameters",
        groups={"kb_hat": "4.3e-6", "PA_hat": "3.2e-4", "W0_hat": "1.6e-6", "gamma_hat": "0"},
        claims=[BucklingAt(66 * NM, "measured buckling point used to set h (eqn 15), solid curve of Fig. 5(b)"),
                EnergyExchange("section III-A: 'the same pattern as' Fig. 4(e)"),
                GasShare(200 * NM, "insignificant", "section III-A: 'no significant contribution'"),
                DimpleAfterBuckling("Fig. 5(c-e)")],
        snapshots=(40 * NM, 66 * NM, 150 * NM, 200 * NM),
        snapshots_source="not printed; Fig. 5(c-e) show the linear regime (flat contact) and the dimple: "
                         "before, at and after the 66 nm buckling point"),
    "bisphere_fig5b_prestress": CaseSpec(
        figure="Fig. 5 (dash-dot)", title="biSphere PLA microbubble, buckling-point parameters with a pre-stress",
        groups={},   # Table 1b's, checked on bisphere_table1b (a prestretch leaves them unchanged)
        sweep=InputSweep("prestretch", "effects", tuple(1 + 2e-5 * k for k in range(6)), 66 * NM,
                         "the measured buckling point the paper reads, Delta = 33 nm per pole; the dash-dot "
                         "curve's own is not printed", points=300, max_deformation=150 * NM,
                         target_range=(65 * NM, 70 * NM), curve_points=400),
        claims=[SweptInput(),
                BucklingAt(66 * NM, "dash-dot curve of Fig. 5(b), assumed at the measured Delta_C ~ 66 nm (the "
                           "text prints no number for it)"),
                BucklingInRange(32.5 * NM, 35 * NM, "measured (Glynos et al.): Delta_C = 65-70 nm, section III-A"),
                DimpleAfterBuckling("as Fig. 5(c-e)")],
        snapshots=(40 * NM, 66 * NM, 150 * NM, 200 * NM),
        snapshots_source="as bisphere_table1b: before, at and after the 66 nm buckling point"),
    "definity_fig7": CaseSpec(
        figure="Figs. 7, 8", title="Definity lipid microbubble (Buchner Santos et al.)",
        groups={"kb_hat": "6.9e-4", "PA_hat": "1.1", "W0_hat": "5.2e-4", "gamma_hat": "0"},
        group_notes={"W0_hat": definity_w0_note},
        claims=[NoBuckling(400 * NM, "Fig. 7(c-e)"),
                GasShare(300 * NM, "slight", "Fig. 8(a): 'a slight increase' at Delta_C = 300 nm"),
                CubicExponent("Fig. 7(a, b): 'the nearly cubic increase with increasing deformation'"),
                ElasticDominant((77 * NM, 200 * NM, 400 * NM), "Fig. 8(a): 'The dominant energies are the elastic "
                                "components, i.e. stretching and bending'"),
                SymmetricPressure("Fig. 8(b): 'the two profiles must be symmetric for the same deformation'"),
                LoadAtTransition("Fig. 8(b)"),
                IntegratorAgreement()],
        other_integrator=True),
    "definity_manufacturer": CaseSpec(
        figure="Sec. III-B (text)", title="Definity with the manufacturer's shell (h = 5 nm, E = 30 MPa)",
        groups={}, reissner_claim=False,
        reissner_claim_why="section III-B prints no curve for these parameters, only that they buckle",
        claims=[ShellParameterRange("bending_modulus_N_m", "kb = E h^3 / (12 (1 - nu^2)) for E = 10-50 MPa",
                                    1e-19, 7e-19, "N m", "section III-B"),
                ShellParameterRange("area_dilatation_modulus_N_per_m", "chi = E h for E = 10-50 MPa",
                                    0.05, 0.25, "N/m", "section III-B"),
                Buckles("section III-B: 'simulations with the parameter values ... indicate the onset of "
                        "shell buckling'", manufacturer_note)]),
    "lipid_abousaleh_fig9": CaseSpec(
        figure="Fig. 9", title="Phospholipid microbubble (Abou-Saleh et al.)",
        groups={"kb_hat": "7.5e-2", "PA_hat": "2.3", "W0_hat": "1.3e-2", "gamma_hat": "0"},
        group_notes={"PA_hat": fig9_pa_note},
        claims=[NoBuckling(1.7 * UM, "Fig. 9(c-e): 'the deformed shape remains flattened'")]),
    "mf_fig11_mercade": CaseSpec(
        figure="Fig. 11 (solid)", title="MF capsule, Mercade-Prieto parameters (E = 1.17 GPa, h = 290 nm)",
        groups={"kb_hat": "4.8e-4", "PA_hat": "1.3e-3"},
        claims=[NoBuckling(1.76 * UM, "Fig. 11(b): 'without buckling taking place'"),
                NoDimple("Fig. 11(b): 'more elongated shapes along the equator without buckling'"),
                StretchBendShares("Fig. 11(d)"),
                PressurePlateau("Fig. 11(c): 'a point load distribution for small deformations ... followed by a "
                                "similar pattern with ... Fig. 10(d), where the disjoining pressure forms a plateau in "
                                "the contact region'")],
        snapshots=(0.44 * UM, 0.88 * UM, 1.496 * UM),
        snapshots_source="the labels of Fig. 11(b): Delta/R0 = 0.05, 0.10, 0.17"),
    "mf_fig11_eqn17": CaseSpec(
        figure="Fig. 11 (dashed)", title="MF capsule, eqn (17) parameters (E = 0.36 GPa, h = 490 nm)",
        groups={"kb_hat": "1.4e-3", "PA_hat": "2.4e-3"},
        group_notes={"PA_hat": mf17_pa_note},
        claims=[PairComparison("mf_fig11_mercade", "Fig. 11(a), section III-C"),
                ForceAgainst17b("section III-C: 'underestimating the force required to generate larger deformations'"),
                NoBuckling(1.76 * UM, "section III-C: the eqn (17) estimates 'recover the aspects of the "
                           "deformed shell illustrated in panels Fig. 11(b-d)'"),
                NoDimple("section III-C, as Fig. 11(b)")],
        snapshots=(0.44 * UM, 0.88 * UM, 1.496 * UM),
        snapshots_source="the labels of Fig. 11(b): Delta/R0 = 0.05, 0.10, 0.17"),
    "pla_fig10_R5": CaseSpec(
        figure="Fig. 10 (solid)", title="PLA capsule R0 = 5 um (Lulevich et al.), spherical tip",
        groups={"kb_hat": "2.78e-6", "PA_hat": "20", "W0_hat": "4e-4", "gamma_hat": "0"},
        reissner_claim=False, reissner_claim_why=PLA_NO_REISSNER,
        claims=[CubicExponent("Fig. 10(a): 'a pronounced cubic curved upwards response'",
                              sensitivity="teaching_cubic_weak_film"),
                CubicForceRatio("section III-C: E ~ 1 MPa is recovered 'via application of the cubic rule "
                                "described by eqn (16b) on the afm curve'"),
                NoBuckling(2 * UM, "Fig. 10(b, c): 'cannot be characterized as buckling'"),
                BendingNegligible("Fig. 10(e): 'most of the energy is due to stretching of the shell while "
                                  "bending is negligible'"),
                PressurePlateau("Fig. 10(d): the disjoining pressure 'exhibits plateau in its distribution along "
                                "the contact area'")]),
    "pla_fig10_R2": CaseSpec(
        figure="Fig. 10 (dashed)", title="PLA capsule R0 = 2 um (Lulevich et al.), spherical tip",
        groups={"kb_hat": "1.1e-5", "PA_hat": "10", "W0_hat": "5e-4", "gamma_hat": "0"},
        reissner_claim=False, reissner_claim_why=PLA_NO_REISSNER,
        claims=[CubicExponent("Fig. 10(a)", sensitivity="teaching_cubic_weak_film"),
                CubicForceRatio("section III-C: the cubic part 'provides the dominant contribution to the force'")]),
    "tabletennis_fig6": CaseSpec(
        figure="Fig. 6", title="Table-tennis ball in air (Shorter et al.), Hamaker potential",
        groups={"kb_hat": "4e-5", "PA_hat": "0", "A_hat": "2.2e-10", "gamma_hat": "0"},
        group_notes={"A_hat": tabletennis_a_note},
        claims=[BucklingDeltaOverH(2.5, "section III-A: the transition 'takes place at a sharp point, which "
                                   "conforms very well with eqn (15)' (Delta/h = 2.5)", TOL_ASYMPTOTIC),
                ShapeLabel(2.43, "Fig. 6(b)"),
                PogorelovExponent("Fig. 6(a) with eqn (14)")]),
    "tabletennis_fig6_gas": CaseSpec(
        figure="Sec. III-A (text)", title="Table-tennis ball with a compressible gas core (isothermal air, 1 atm)",
        groups={}, reissner_claim=False,
        reissner_claim_why="the paper describes this variant in one sentence, about its post-buckling part",
        claims=[Upturn(0, "section III-A: 'Otherwise, the increase of the internal pressure as a result of the "
                       "volume reduction creates a strong curved upwards regime after the buckling point'"),
                ForceAgainstBase("tabletennis_fig6", "isobaric, P_A = 0: the paper's run")]),
    "teaching_reissner": CaseSpec(
        figure="teaching 1", title="Reissner regime (case header, eqn 13b)", teaching=True,
        groups={"kb_hat": "1.1e-5", "PA_hat": "1.0e-2", "W0_hat": "5e-7", "gamma_hat": "0"},
        claims=[ForceAt(80 * NM, 21e-9, "case header: 0.267 N/m x 80 nm (eqn 13b)"),
                NoBuckling(80 * NM, "case header: stops before Delta/h = 2.5")]),
    "teaching_pogorelov": CaseSpec(
        figure="teaching 2", title="Buckling and the Pogorelov regime (case header, eqns 14, 15)", teaching=True,
        groups={"kb_hat": "1.1e-5", "PA_hat": "1.0e-2", "W0_hat": "5e-7", "gamma_hat": "0"},
        claims=[BucklingAt(100 * NM, "case header: eqn (15), Delta/h = 2.5", TOL_ASYMPTOTIC),
                PogorelovExponent("case header"),
                ForceAt(200 * NM, 22e-9, "case header: eqn (14) at Delta/h = 5",
                        note=teaching_pogorelov_note)]),
    "teaching_cubic": CaseSpec(
        figure="teaching 3", title="Pressure-dominated cubic regime (case header, eqns 16b, 17b)", teaching=True,
        groups={"kb_hat": "1.1e-5", "PA_hat": "10", "W0_hat": "3.3e-4", "gamma_hat": "0"},
        claims=[ForceAt(1.2 * UM, 9.5e-9, "case header: eqn (17b)"),
                CubicExponent("case header", sensitivity="teaching_cubic_weak_film")]),
    "teaching_cubic_weak_film": CaseSpec(
        figure="sensitivity of teaching 3", title="teaching_cubic with a weak, short-range film "
                                                  "(W0^ = 1e-6, deltaA = 10 nm)",
        groups={}, sensitivity_of="teaching_cubic",
        claims=[FilmSensitivity("teaching_cubic")]),
    "definity_manufacturer_weak_film": CaseSpec(
        figure="sensitivity of Sec. III-B", title="Definity with the manufacturer's shell and a weak, short-range "
                                                  "potential (W0^/kb^ ~ 1, deltaA = h)",
        groups={}, sensitivity_of="definity_manufacturer",
        claims=[Buckles("section III-B: 'simulations with the parameter values ... indicate the onset of shell "
                        "buckling'"),
                BucklingAt(0, "eqn (15): Delta/h = 2.5", TOL_ASYMPTOTIC),
                DimpleAfterBuckling("as Fig. 4(c)")]),
    "lipid_abousaleh_fig9_pa2p3": CaseSpec(
        figure="sensitivity of Fig. 9", title="Fig. 9 at the printed PA^ = 2.3 (P_A = 10132.5 Pa)",
        groups={}, sensitivity_of="lipid_abousaleh_fig9",
        claims=[NoBuckling(1.7 * UM, "Fig. 9(c-e)"),
                ForceAgainstBase("lipid_abousaleh_fig9", "PA^ = 23 from the printed R0, chi at 1 atm")]),
}


# --------------------------------------------------------------------------------------------
# Formatting helpers.
# --------------------------------------------------------------------------------------------
def si(x, unit, digits=3):
    """x with an SI prefix: si(1.2e-7, 'm') -> '120 nm'."""
    if x == 0 or not math.isfinite(x):
        return "%g %s" % (x, unit)
    for scale, prefix in ((1, ""), (1e-3, "m"), (1e-6, "u"), (1e-9, "n"), (1e-12, "p"), (1e-15, "f")):
        if abs(x) >= scale * 0.9999:
            return "%.*g %s%s" % (digits, x / scale, prefix, unit)
    return "%.*g %s" % (digits, x, unit)


def length(x):
    return si(x, "m")


def force(x):
    return si(x, "N")


def unit_for(values, unit):
    """(scale, label) so that max |values| / scale lies in [1, 1000)."""
    top = max([abs(v) for v in values if math.isfinite(v)] or [1.0])
    for scale, prefix in ((1, ""), (1e-3, "m"), (1e-6, "$\\mu$"), (1e-9, "n"), (1e-12, "p")):
        if top >= scale:
            return scale, prefix + unit
    return 1e-12, "p" + unit


def printed_digits(text):
    """Significant digits of a printed number: '9.4e-7' -> 2, '4e-5' -> 1, '20' -> 2."""
    mantissa = text.lower().split("e")[0].replace("-", "").replace(".", "").lstrip("0")
    return max(1, len(mantissa))


def parse_length(text):
    """'1.944 mm' -> 1.944e-3 (the length units the case files use; a bare number is metres)."""
    value, _, unit = str(text).strip().partition(" ")
    return float(value) * {"": 1.0, "m": 1.0, "mm": 1e-3, "um": 1e-6, "nm": 1e-9}[unit.strip()]


def round_sig(x, digits):
    if x == 0:
        return 0.0
    return round(x, digits - 1 - int(math.floor(math.log10(abs(x)))))


# --------------------------------------------------------------------------------------------
# Running afmshell.
# --------------------------------------------------------------------------------------------
def derived_case_file(name, spec, out_dir, overrides=()):
    """The case file to run: cases/<name>.toml, or a copy whose [run] snapshots are the paper's and,
    with overrides = [(section, key, value), ...], whose section.key are these values (the root of the
    case's sweep, its points).

    Nothing else changes (snapshots choose which shapes are written, nothing else)."""
    source = os.path.join(ROOT, "cases", name + ".toml")
    if spec.snapshots is None and not overrides:
        return source
    lines, out, section = open(source).read().splitlines(), [], None
    snaps = "snapshots = [%s]" % ", ".join('"%.6g nm"' % (d / NM) for d in spec.snapshots or ())
    for line in lines:
        header = re.match(r"\s*\[([^\]]+)\]", line)
        if header:
            section = header.group(1).strip()
        if spec.snapshots is not None and section == "run" and re.match(r"\s*snapshots\s*=", line):
            if "]" not in line:
                raise ValueError("%s: multi-line snapshots are not handled" % source)
            continue
        for sec, key, value, why in overrides:
            if section == sec and re.match(r"\s*%s\s*=" % re.escape(key), line):
                line = "%s = %.10g   # reproduce.py: %s (the case file has %s)" % (
                    key, value, why, line.split("=", 1)[1].split("#")[0].strip())
        out.append(line)
        if spec.snapshots is not None and header and section == "run":
            out.append(snaps + "   # reproduce.py: %s" % spec.snapshots_source)
    os.makedirs(out_dir, exist_ok=True)
    path = os.path.join(out_dir, name + ".toml")
    with open(path, "w") as f:
        f.write("# Derived by validation/reproduce.py from cases/%s.toml: only %s differ.\n" % (
            name, ", ".join((["[run] snapshots"] if spec.snapshots is not None else []) +
                               ["[%s] %s" % o[:2] for o in overrides])))
        f.write("\n".join(out) + "\n")
    return path


def run_sweep(name, spec, out_dir, binary, timeout):
    """The case's InputSweep into out_dir/sweep (odeint: it agrees with CVODES to 1e-8 on the buckling
    point); returns (root or None, run.json's "sweep" record)."""
    sw = spec.sweep
    cmd = sw.command(binary, os.path.join(ROOT, "cases", name + ".toml"), os.path.join(out_dir, "sweep"), "odeint")
    t0 = time.time()
    try:
        p = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=timeout)
        rc, err = p.returncode, p.stderr.strip()
    except subprocess.TimeoutExpired:
        rc, err = TIMEOUT_RC, "the sweep timed out after %.0f s (--timeout)" % timeout
    record = {"rc": rc, "stderr": err, "seconds": time.time() - t0, "command": cmd}
    path = os.path.join(out_dir, "sweep", "sweep.csv")
    root = sweep_root(path, sw.key, sw.target)["root"] if os.path.exists(path) else None
    record["root"] = root
    return root, record


def load_existing(name, out_root):
    """The Result of an earlier run in out_root (for claims that compare two cases), or None."""
    log = os.path.join(out_root, name, "run.json")
    if not os.path.exists(log):
        return None
    info = json.load(open(log))
    return Result(name, CASES[name], os.path.join(out_root, name), info["rc"], info["stderr"], info["seconds"])


def built_at(path):
    return datetime.datetime.fromtimestamp(os.stat(path).st_mtime).strftime("%Y-%m-%d %H:%M")


def snapshot_binary(out_root, binary=BINARY):
    """A private copy of build/afmshell, so that a rebuild by someone else during the run cannot
    mix two versions of the solver (or hit a half-linked file). Waits until the file is stable."""
    for _ in range(60):
        try:
            st = os.stat(binary)
        except FileNotFoundError:
            st = None
        if st and os.access(binary, os.X_OK) and time.time() - st.st_mtime > 2:
            break
        time.sleep(1)
    else:
        raise SystemExit("reproduce.py: %s is missing or still being written; build it first:\n"
                         "  cmake -S . -B build && cmake --build build -j2 --target afmshell\n"
                         "(or pass the binary with --binary)" % binary)
    os.makedirs(os.path.join(out_root, "bin"), exist_ok=True)
    copy = os.path.join(out_root, "bin", "afmshell")
    if not (os.path.exists(copy) and os.path.samefile(binary, copy)):
        shutil.copy2(binary, copy)
    return copy


def run_case(name, spec, out_root, reuse, binary, timeout, integrator=None, sub=None):
    """Runs afmshell curve for one case into out_root/name (or out_root/name/sub, for a second run of
    the same case); returns (exit code, stderr, seconds). integrator None: the case file's own (afmshell's
    default, CVODES, unless the case says otherwise)."""
    out_dir = os.path.join(out_root, name, sub) if sub else os.path.join(out_root, name)
    log = os.path.join(out_dir, "run.json")
    if reuse and os.path.exists(log):
        info = json.load(open(log))
        return info["rc"], info["stderr"], info["seconds"]
    shutil.rmtree(out_dir, ignore_errors=True)
    sweep = None
    if spec.sweep and not sub:
        root, sweep = run_sweep(name, spec, out_dir, binary, timeout)
        case_file = derived_case_file(name, spec, out_dir, [("run", "points", spec.sweep.curve_points,
                                                             "the sweep's step along Delta_C")] +
                                      ([(spec.sweep.section, spec.sweep.key, root, "the root of its sweep")]
                                       if root is not None else []))
    else:
        case_file = derived_case_file(name, spec, out_dir)
    cmd = [binary, "curve", case_file, "--out", out_dir, "--no-plot"] + (
        ["--integrator", integrator] if integrator else [])
    t0 = time.time()
    try:
        p = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=timeout)
        rc, out, err = p.returncode, p.stdout, p.stderr.strip()
    except subprocess.TimeoutExpired as e:  # the child has been killed
        rc, out = TIMEOUT_RC, e.stdout or ""
        out = out.decode() if isinstance(out, bytes) else out
        err = "timed out after %.0f s (--timeout)" % timeout
    secs = time.time() - t0 + (sweep["seconds"] if sweep else 0.0)  # the sweep is part of the case's run
    os.makedirs(out_dir, exist_ok=True)
    with open(os.path.join(out_dir, "run.log"), "w") as f:
        f.write("$ %s\n%s%s\n" % (" ".join(cmd), out, err))
    with open(os.path.join(out_dir, "run.json"), "w") as f:
        json.dump({"rc": rc, "stderr": err, "seconds": secs, "command": cmd, "binary_built": built_at(binary),
                   "sweep": sweep}, f, indent=1)
    return rc, err, secs


# --------------------------------------------------------------------------------------------
# Reading and analysing one case's output.
# --------------------------------------------------------------------------------------------
def read_table(path):
    """A CSV file as a dict of float arrays."""
    with open(path) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return {}
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def monotone(curve):
    """The rows of a curve with strictly increasing Delta_C (repeated points dropped)."""
    d = curve["delta_c_m"]
    keep, last = [], -np.inf
    for i, x in enumerate(d):
        if x > last + 1e-13:
            keep.append(i)
            last = x
    return {k: v[keep] for k, v in curve.items()}


def crossings(x, a, b):
    """Where a - b changes sign: [(x, 'first' or 'second' = which is larger after)]."""
    diff = a - b
    out = []
    for i in range(1, len(x)):
        if diff[i - 1] == 0 or np.sign(diff[i]) == np.sign(diff[i - 1]):
            continue
        t = diff[i - 1] / (diff[i - 1] - diff[i])
        out.append((x[i - 1] + t * (x[i] - x[i - 1]), "first" if diff[i] > 0 else "second"))
    return out


def loglog_slope(x, y):
    ok = (x > 0) & (y > 0)
    if ok.sum() < 3:
        return None
    return float(np.polyfit(np.log(x[ok]), np.log(y[ok]), 1)[0])


class Result:
    """One case's output directory, read once, with the numbers the claims need."""

    def __init__(self, name, spec, out_dir, rc, stderr, seconds):
        self.name, self.spec, self.rc, self.stderr, self.seconds = name, spec, rc, stderr, seconds
        self.out_dir = out_dir
        log = os.path.join(out_dir, "run.json")
        info = json.load(open(log)) if os.path.exists(log) else {}
        self.binary_built = info.get("binary_built")
        sweep = info.get("sweep") or {}
        self.sweep_error = sweep.get("stderr") or "exit code %s" % sweep.get("rc", "-")
        meta_path = os.path.join(out_dir, "metadata.json")
        self.meta = json.load(open(meta_path)) if rc in (0, 3) and os.path.exists(meta_path) else None
        curve_path = os.path.join(out_dir, "curve.csv")
        self.raw = read_table(curve_path) if self.meta and os.path.exists(curve_path) else {}
        self.mono = monotone(self.raw) if self.raw else {}
        # the analytic laws at the curve's points, evaluated by afmshell (src/model/asymptotes.cpp)
        asym_path = os.path.join(out_dir, "asymptotes.csv")
        self.asym = monotone(read_table(asym_path)) if self.raw and os.path.exists(asym_path) else {}
        self.has_curve = bool(self.mono) and len(self.mono["delta_c_m"]) >= 5
        self.shapes = self._read_shapes(out_dir) if self.has_curve else []
        # afmshell's buckling point (metadata.json); the claims never detect buckling themselves
        self.buckling, self.buckling_missing = self._buckling() if self.meta else (None, False)
        self.reissner = self._reissner() if self.has_curve else None

    # --- case parameters -------------------------------------------------------------------
    @property
    def shell(self):
        return self.meta["case"]["shell"]

    @property
    def chi(self):
        return self.shell["area_dilatation_modulus_N_per_m"]

    @property
    def kb(self):
        return self.shell["bending_modulus_N_m"]

    @property
    def radius(self):
        return self.shell["radius_m"]

    @property
    def thickness(self):
        return self.shell.get("thickness_m") or 0.0

    @property
    def max_deformation(self):
        return self.meta["case"]["run"]["max_deformation_m"] if self.meta else None

    @property
    def complete(self):
        return self.rc == 0

    @property
    def reason(self):
        return self.meta.get("reason", "") if self.meta else self.stderr

    @property
    def reached(self):
        return float(self.mono["delta_c_m"][-1]) if self.mono else 0.0

    @property
    def integrator(self):
        """The ODE integrator of the run (metadata.json solver.settings), or None (no metadata)."""
        return self.meta.get("solver", {}).get("settings", {}).get("integrator") if self.meta else None

    def other_integrator_curve(self):
        """The curve of the second run with the other integrator (OUT/<case>/other_integrator), or None."""
        d = os.path.join(self.out_dir, OTHER_INTEGRATOR)
        if not os.path.exists(os.path.join(d, "metadata.json")) or not os.path.exists(os.path.join(d, "curve.csv")):
            return None
        m = json.load(open(os.path.join(d, "metadata.json")))
        c = monotone(read_table(os.path.join(d, "curve.csv")))
        if not c or len(c["delta_c_m"]) < 5:
            return None
        c["integrator"] = m.get("solver", {}).get("settings", {}).get("integrator")
        return c

    def other_integrator_why(self):
        log = os.path.join(self.out_dir, OTHER_INTEGRATOR, "run.json")
        return json.load(open(log)).get("stderr", "") if os.path.exists(log) else "not run"

    def why_not(self):
        """Why the case gives no answer (yet): stderr for exit code 2, the metadata reason for 3."""
        if self.meta is None:
            msg = self.stderr.splitlines()[-1] if self.stderr else "exit code %d" % self.rc
            return re.sub(r"^afmshell: error: ", "", msg)
        reason = self.reason or "metadata.json status %r, no reason given" % self.meta.get("status")
        if not self.has_curve:
            points = len(self.raw.get("delta_c_m", []))
            return reason + (" (%d points on the contact branch)" % points if points else "")
        if not self.complete:
            return "the curve stopped at Delta_C = %s: %s" % (length(self.reached), reason)
        return "the curve is complete (%s) but ends at Delta_C = %s" % (reason, length(self.reached))

    def delta_over_h(self, delta_c):
        return "%.2f" % (delta_c / 2 / self.thickness) if self.thickness else "n/a"

    # --- asymptotes (Delta = Delta_C / 2 per pole), as afmshell evaluates them ----------------
    @property
    def laws(self):
        """metadata.json "asymptotes": the numbers of eqns (10), (13b), (15) that do not depend on Delta_C."""
        if "asymptotes" not in self.meta:
            raise RuntimeError("%s: metadata.json has no \"asymptotes\" (an older afmshell); rebuild and rerun"
                               % self.name)
        return self.meta["asymptotes"]

    def law_at(self, column, dc):
        """A column of asymptotes.csv (one row per curve point) at dc, linear between the points."""
        if not self.asym:
            raise RuntimeError("%s: no asymptotes.csv (an older afmshell); rebuild and rerun" % self.name)
        return np.interp(dc, self.asym["delta_c_m"], self.asym[column])

    def reissner_force(self, dc):
        """Eqn (13b): F = 8 sqrt(chi kb) Delta_C / D0, afmshell's slope times Delta_C."""
        return self.laws["reissner_slope_13b_N_per_m"] * dc

    def cubic_force(self, dc):
        """Eqn (16b): F = 4 pi chi R0 (Delta / R0)^3."""
        return self.law_at("cubic_16b_N", dc)

    def cubic_force_gas(self, dc):
        """Eqn (16a): F = 3 pi P0 Delta^3 / R0 (1 - 1 / (4 chi / (3 R0 P0) + 1))."""
        return self.law_at("cubic_16a_N", dc)

    def pogorelov_force(self, dc):
        """Eqn (14): F = 12 sqrt(3.56) (Delta / h)^(1/2) kb / R0 (h of eqn 10)."""
        return self.law_at("pogorelov_14_N", dc)

    # --- curve readings -------------------------------------------------------------------
    def force_at(self, dc):
        return float(np.interp(dc, self.mono["delta_c_m"], self.mono["force_N"]))

    def contact_radius_at(self, dc):
        return float(np.interp(dc, self.mono["delta_c_m"], self.mono["contact_radius_m"]))

    def energy(self, column):
        """W_i^ = W_i / (chi R0^2), eqn (12), on the monotone curve."""
        return self.mono[column] / (self.chi * self.radius ** 2)

    def gas_share(self, dc):
        d = self.mono["delta_c_m"]
        elastic = np.maximum(self.energy("W_stretch_J"), self.energy("W_bend_J"))
        return float(np.interp(dc, d, self.energy("W_gas_J") / np.where(elastic > 0, elastic, np.inf)))

    def first_gas_share(self, level):
        d = self.mono["delta_c_m"]
        elastic = np.maximum(self.energy("W_stretch_J"), self.energy("W_bend_J"))
        share = self.energy("W_gas_J") / np.where(elastic > 0, elastic, np.inf)
        above = np.nonzero(share >= level)[0]
        return float(d[above[0]]) if len(above) else None

    def _buckling(self):
        """afmshell's buckling point from metadata.json: ({"delta_c", "force"} or None, missing).

        missing is True when metadata.json has no "buckling" field at all (an afmshell older than
        its buckling criterion); None with missing False means afmshell found no buckling."""
        if "buckling" not in self.meta:
            return None, True
        b = self.meta["buckling"]
        if not b:
            return None, False
        return {"delta_c": float(b["delta_c_m"]), "force": float(b["force_N"])}, False

    def no_buckling_text(self):
        """Why there is no buckling point, for the report (never empty)."""
        if self.meta is None:
            return self.why_not()
        if self.buckling_missing:
            return "metadata.json has no \"buckling\" field (written by an afmshell without the buckling " \
                   "criterion); rebuild afmshell and rerun"
        if not self.has_curve:
            return "no buckling reported; %s" % self.reason
        return "afmshell reports no buckling up to Delta_C = %s (metadata.json: buckling = null)" % length(
            self.reached)

    def _reissner(self):
        """Least-squares slope of F(Delta_C) on [0.2, 0.6] of the linear range, against (13b).

        The linear range ends at the buckling point, at the end of the curve, or where the cubic term
        (16b) reaches 10% of the Reissner term (13b), whichever comes first."""
        end = min(self.buckling["delta_c"] if self.buckling else math.inf, self.laws["reissner_end_delta_c_m"],
                  self.reached)
        d, f = self.mono["delta_c_m"], self.mono["force_N"]
        w = (d >= 0.2 * end) & (d <= 0.6 * end)
        if w.sum() < 3:
            return None
        slope = float(np.polyfit(d[w], f[w], 1)[0])
        k13 = self.reissner_force(1.0)
        return {"slope": slope, "eqn13b": k13, "ratio": slope / k13, "lo": 0.2 * end, "hi": 0.6 * end,
                "contact_at_zero_force": float(self.mono["contact_radius_m"][0])}

    @property
    def compressible_gas(self):
        fl = self.meta["case"]["fluid"]
        return fl["kind"] == "gas" and fl.get("polytropic_exponent", 0) > 0

    def cubic_fit(self, lo=None, hi=None):
        """Log-log exponent of F on the upper half of the curve (or on [lo, hi]), and of eqns (17a), (17b)
        on the same range; "law" names the one that applies: (17a) for a compressible gas, (17b) otherwise."""
        d, f = self.mono["delta_c_m"], self.mono["force_N"]
        w = (d >= 0.5 * d[-1]) if lo is None else (d >= lo * (1 - 1e-9)) & (d <= hi * (1 + 1e-9))
        code = loglog_slope(d[w], f[w])
        if code is None:
            return None
        f17b = self.reissner_force(d[w]) + self.cubic_force(d[w])
        f17a = self.reissner_force(d[w]) + self.cubic_force_gas(d[w])
        return {"code": code, "17b": loglog_slope(d[w], f17b), "17a": loglog_slope(d[w], f17a),
                "eqn17b": loglog_slope(d[w], f17b), "law": "17a" if self.compressible_gas else "17b",
                "lo": float(d[w][0]), "hi": float(d[w][-1])}

    def post_buckling_fit(self):
        """Log-log exponent of F after buckling (from 1.1 x the buckling point to the end)."""
        d, f = self.mono["delta_c_m"], self.mono["force_N"]
        w = d >= 1.1 * self.buckling["delta_c"]
        if w.sum() < 3 or not self.thickness:
            return None
        return {"exponent": loglog_slope(d[w], f[w]), "lo": float(d[w][0]), "hi": float(d[-1]),
                "ratio_end": float(f[-1] / self.pogorelov_force(d[-1]))}

    def energy_crossovers(self):
        """Delta_C where the largest energy component (by magnitude) changes."""
        names = [("W_stretch_J", "stretching"), ("W_bend_J", "bending"), ("W_int_J", "|interaction|"),
                 ("W_gas_J", "gas"), ("W_surface_J", "surface")]
        mags = np.array([np.abs(self.energy(c)) for c, _ in names])
        top = np.argmax(mags, axis=0)
        d = self.mono["delta_c_m"]
        changes = [(float(d[i]), names[top[i]][1]) for i in range(1, len(d)) if top[i] != top[i - 1]]
        return names[top[0]][1], changes

    def _read_shapes(self, out_dir):
        """The shape files, sorted by Delta_C, with the cantilever position and Pi^ peak."""
        shapes = []
        z0 = self.meta.get("zero_force_z_cs_m")
        for path in glob.glob(os.path.join(out_dir, "shapes", "shape_*nm.csv")):
            dc = float(re.search(r"shape_([0-9.]+)nm\.csv$", path).group(1)) * NM
            p = read_table(path)
            if not p:
                continue
            north = p["s0"] <= math.pi / 2 + 1e-12
            pi_hat = p["Pi_cantilever_hat"][north]
            k = int(np.argmax(pi_hat))
            shapes.append({"delta_c": dc, "data": p, "z_cs": (z0 - dc) if z0 is not None else None,
                           "peak_pi": float(pi_hat[k]), "peak_r": float(p["r_m"][north][k]),
                           "pole_pi": float(pi_hat[0]),
                           "dimple": float(p["z_m"][north].max() - p["z_m"][0])})
        return sorted(shapes, key=lambda s: s["delta_c"])

    # --- numbers for expected.json / numbers.json -----------------------------------------
    def numbers(self):
        """The key numbers of this case, by name (the keys expected.json refers to)."""
        n = {"exit_code": self.rc}
        if self.meta:
            n.update({k: v for k, v in self.meta["dimensionless_groups"].items()})
        if not self.has_curve:
            return n
        n["reached_delta_c_m"] = self.reached
        n["end_force_N"] = float(self.mono["force_N"][-1])
        b = self.buckling  # metadata.json "buckling" (afmshell's criterion)
        ring = self.meta.get("first_ring_contact")
        n["buckling_delta_c_m"] = b["delta_c"] if b else None
        n["buckling_delta_over_h"] = b["delta_c"] / 2 / self.thickness if b and self.thickness else None
        n["buckled"] = None if self.buckling_missing else int(b is not None)
        n["first_ring_contact_delta_c_m"] = ring["delta_c_m"] if ring else None
        n["reissner_slope_ratio"] = self.reissner["ratio"] if self.reissner else None
        n["gas_share_end"] = self.gas_share(self.reached) + 0.0
        cf = self.cubic_fit()
        n["upper_half_loglog_exponent"] = cf["code"] if cf else None
        n["upper_half_exponent_ratio_to_17b"] = cf["code"] / cf["eqn17b"] if cf else None
        n["upper_half_exponent_ratio_to_law"] = cf["code"] / cf[cf["law"]] if cf else None
        if self.buckling:
            after = [x for x, w in crossings(self.mono["delta_c_m"], self.energy("W_stretch_J"),
                                             self.energy("W_bend_J")) if w == "second" and x > self.buckling["delta_c"]]
            n["bending_takeover_after_buckling_m"] = after[0] - self.buckling["delta_c"] if after else None
            pb = self.post_buckling_fit() if self.thickness else None
            n["post_buckling_exponent"] = pb["exponent"] if pb else None
        return n


# --------------------------------------------------------------------------------------------
# Claims common to every case.
# --------------------------------------------------------------------------------------------
def group_rows(r, all_results):
    """The printed dimensionless groups against metadata.json."""
    rows = []
    for key, printed in r.spec.groups.items():
        claim = "%s (%s)" % (key.replace("_hat", "^"), r.spec.figure)
        if r.meta is None:
            rows.append(pending(claim, printed, r.why_not()))
            continue
        code = r.meta["dimensionless_groups"][key]
        if key == "A_hat":
            code = abs(code)
        paper = float(printed)
        digits = printed_digits(printed)
        same = abs(round_sig(code, digits) - paper) <= 1e-9 * max(abs(paper), 1e-300) or code == paper == 0
        rows.append(Row(claim, printed, "%.3g" % code, rel(code, paper) if paper else "0",
                        "agrees" if same else "differs", note_text(r.spec.group_notes.get(key, ""), r, all_results)))
    return rows


def adhesive_patch_note(r):
    """Why a linear or cubic law fails when the zero-force state already has a large flat contact."""
    a0 = float(r.mono["contact_radius_m"][0])
    if a0 <= 0.1 * r.radius:
        return ""
    return ("at zero force the adhesive contact already has radius %s (%.2f R0, W0^ = %.2g): the "
            "overpressure on that flat patch carries load from the start, while the asymptotes (13b), (17b) "
            "assume a point contact at Delta = 0."
            % (length(a0), a0 / r.radius, r.meta["dimensionless_groups"]["W0_hat"]))


def reissner_row(r):
    """The slope of the linear part against eqn (13b) with the case's kb^."""
    claim = "Reissner slope against eqn (13b)"
    if not r.has_curve:
        return pending(claim, "8 sqrt(chi kb)/D0", r.why_not())
    x = r.reissner
    if x is None:
        return pending(claim, "%.4g N/m" % r.reissner_force(1.0),
                       "fewer than 3 points in the linear window; %s" % r.why_not())
    v = verdict_rel(x["slope"], x["eqn13b"], TOL_ASYMPTOTIC)
    note = ""
    if v != "agrees":
        note = adhesive_patch_note(r) or (r.why_not() if not r.complete else "")
    return Row(claim, "%.4g N/m" % x["eqn13b"], "%.4g N/m on Delta_C = %s-%s" % (x["slope"], length(x["lo"]),
               length(x["hi"])), "ratio %.2f" % x["ratio"], v, note)


def case_rows(r, all_results):
    """Every row of one case, each with its kind: "group" (a printed dimensionless group or a quantity
    computed from the printed inputs), "teaching" (a teaching case's header), "sensitivity" (a rerun of
    a paper case with one input changed, whose rows are findings) or "paper" (a substantive claim)."""
    rows = group_rows(r, all_results)
    own = "sensitivity" if r.spec.sensitivity_of else "teaching" if r.spec.teaching else "paper"
    for row in rows:  # a teaching case's groups are its header's, not the paper's
        row.kind = "teaching" if r.spec.teaching else "group"
    for claim in r.spec.claims:
        for row in claim.rows(r, all_results):
            row.kind = "group" if isinstance(claim, ShellParameterRange) else getattr(claim, "kind", own)
            rows.append(row)
    if not r.spec.sensitivity_of:
        row = reissner_row(r)
        if not r.spec.reissner_claim and row.verdict in VERDICTS:
            row.verdict, row.note = INFORMATION, (
                "information: the paper claims no linear Reissner regime for this case (%s)" % r.spec.reissner_claim_why)
        row.kind = own
        rows.append(row)
    for row in rows:  # a claim that is not reproduced always says why (never a blank)
        if row.verdict == PENDING and row.note.strip() in ("", "-"):
            row.note = r.why_not() or "no reason recorded (exit code %d)" % r.rc
        if row.kind == "sensitivity" and row.verdict in VERDICTS and row.verdict != PENDING:
            row.verdict = FINDING
    return rows


# --------------------------------------------------------------------------------------------
# Figures.
# --------------------------------------------------------------------------------------------
def plot_force(ax, r):
    """F against Delta_C with eqns (13b), (14), (15), (16b), (17a), (17b); Delta = Delta_C / 2."""
    d, f = r.raw["delta_c_m"], r.raw["force_N"]
    xs, xl = unit_for(d, "m")
    ys, yl = unit_for(f, "N")
    grid = np.linspace(0, d.max(), 200)
    ax.plot(d / xs, f / ys, "k-", lw=2, label="afmshell")
    ax.plot(grid / xs, r.reissner_force(grid) / ys, "b--", lw=1, label="Reissner (13b)")
    ax.plot(grid / xs, r.cubic_force(grid) / ys, "m:", lw=1, label="cubic (16b)")
    ax.plot(grid / xs, (r.reissner_force(grid) + r.cubic_force(grid)) / ys, "g-.", lw=1, label="(17b) = (13b) + (16b)")
    if r.meta["case"]["fluid"]["kind"] == "gas" and r.meta["case"]["fluid"]["polytropic_exponent"] > 0:
        ax.plot(grid / xs, (r.reissner_force(grid) + r.cubic_force_gas(grid)) / ys, "c-.", lw=1,
                label="(17a), gas with $P_0$")
    if r.thickness:
        ax.plot(grid / xs, r.pogorelov_force(grid) / ys, "r--", lw=1, label="Pogorelov (14)")
        dc15 = r.laws["buckling_delta_c_15_m"]  # eqn (15): buckling at Delta = 2.5 h, i.e. Delta_C = 5 h
        if dc15 <= d.max():
            ax.axvline(dc15 / xs, color="r", lw=0.8, ls=":", label=r"(15): $\Delta = 2.5\,h$")
    if r.buckling:
        ax.plot([r.buckling["delta_c"] / xs], [r.buckling["force"] / ys], "ro", label="buckling (afmshell)")
    ring = r.meta.get("first_ring_contact")
    if ring:
        ax.plot([ring["delta_c_m"] / xs], [ring["force_N"] / ys], "rs", mfc="none", label="first ring contact")
    ax.set_ylim(min(0.0, f.min() / ys) * 1.1, 1.3 * f.max() / ys)
    ax.set_xlim(0, d.max() / xs * 1.02)
    ax.set_xlabel(r"$\Delta_C$ [%s]   ($\Delta = \Delta_C/2$ per pole in the asymptotes)" % xl)
    ax.set_ylabel("F [%s]" % yl)
    ax.legend(fontsize=7, loc="upper left")
    ax.grid(alpha=0.3)
    ax.set_title("(a) force-deformation", fontsize=9)


def wall_profile(r, s, r_axis):
    """z of the cantilever surface over r for the shape s. z_cs is the centre of a spherical tip
    and the apex of a paraboloid or ellipsoid (README, case files); None for an unknown shape."""
    cant = r.meta["case"]["cantilever"]
    if s["z_cs"] is None:
        return None
    if cant["shape"] == "flat":
        return np.full_like(r_axis, s["z_cs"])
    if cant["shape"] == "sphere":
        rc = cant["tip_radius_m"]
        rr = np.clip(r_axis, -rc, rc)
        return s["z_cs"] - np.sqrt(rc ** 2 - rr ** 2)
    if cant["shape"] == "paraboloid":
        return s["z_cs"] + r_axis ** 2 / (2 * cant["tip_radius_m"])
    if cant["shape"] == "ellipsoid":
        a, c = cant.get("tip_semi_axis_radial_m"), cant.get("tip_semi_axis_vertical_m")
        if not (a and c):
            return None
        rr = np.clip(r_axis, -a, a)
        return s["z_cs"] + c * (1 - np.sqrt(1 - (rr / a) ** 2))
    return None


def no_shapes(ax, r):
    """An empty panel that says why there is nothing to draw."""
    ax.axis("off")
    ax.text(0.5, 0.5, "no shapes: the curve stopped at Delta_C = %s,\nbefore the first snapshot deformation"
            % length(r.reached) if not r.complete else "no shapes written", ha="center", transform=ax.transAxes)


def plot_shapes(ax, r):
    """Meridians at the snapshot deformations, with the cantilever and the substrate, and an
    inset of the upper contact region with the vertical scale exaggerated."""
    if not r.shapes:
        no_shapes(ax, r)
        return
    top = max(s["data"]["r_m"].max() for s in r.shapes)
    sc, lab = unit_for([top], "m")
    xr = np.linspace(-1.15 * top, 1.15 * top, 200)
    zoom = ax.inset_axes([0.22, 0.4, 0.56, 0.32])
    a_max = max(r.contact_radius_at(s["delta_c"]) for s in r.shapes)
    zsc, zlab = unit_for([a_max], "m")
    for s in r.shapes:
        p = s["data"]
        line, = ax.plot(np.concatenate([p["r_m"], -p["r_m"][::-1]]) / sc,
                        np.concatenate([p["z_m"], p["z_m"][::-1]]) / sc, lw=1,
                        label=r"$\Delta_C$ = %s" % length(s["delta_c"]))
        wall = wall_profile(r, s, xr)
        if wall is not None:
            ax.plot(xr / sc, wall / sc, "-", color=line.get_color(), lw=0.6, alpha=0.7)
        near = (p["r_m"] <= 1.6 * a_max) & (p["s0"] <= math.pi / 2)
        zoom.plot(p["r_m"][near] / zsc, (p["z_m"][near] - p["z_m"][0]) / zsc, color=line.get_color(), lw=1)
        xz = np.linspace(0, 1.6 * a_max, 50)
        wz = wall_profile(r, s, xz)
        if wz is not None:
            zoom.plot(xz / zsc, (wz - p["z_m"][0]) / zsc, ":", color=line.get_color(), lw=0.8)
    da = r.meta["case"]["cantilever"]["delta_a_m"] or 0.02 * a_max
    depth = max([s["dimple"] for s in r.shapes] + [da])
    gaps = [s["z_cs"] - s["data"]["z_m"][0] for s in r.shapes if s["z_cs"] is not None] or [da]
    zoom.set_ylim(-max(3 * da, 1.5 * depth) / zsc, (max(gaps + [depth]) + 0.5 * da) / zsc)
    zoom.set_xlim(0, 1.6 * a_max / zsc)
    zoom.set_title("upper contact: z - z_pole [%s], walls dotted" % zlab, fontsize=7)
    zoom.tick_params(labelsize=6)
    zoom.set_xlabel(r"$\sigma$ [%s]" % zlab, fontsize=6)
    ax.axhline(0, color="k", lw=1)
    ax.set_aspect("equal")
    ax.set_xlabel(r"$\sigma$ [%s]" % lab)
    ax.set_ylabel("z [%s]" % lab)
    ax.legend(fontsize=7, loc="lower center")
    ax.set_title("(b) shapes at the snapshot deformations", fontsize=9)


def plot_pressure(ax, r):
    """Pi^ = Pi deltaA / w0 (eqn 12) against sigma: cantilever (solid), substrate (dashed)."""
    if not r.shapes:
        no_shapes(ax, r)
        return
    a_max = max(r.contact_radius_at(s["delta_c"]) for s in r.shapes)
    sc, lab = unit_for([a_max], "m")
    for s in r.shapes:
        p = s["data"]
        north = p["s0"] <= math.pi / 2
        line, = ax.plot(p["r_m"][north] / sc, p["Pi_cantilever_hat"][north], lw=1,
                        label=r"$\Delta_C$ = %s" % length(s["delta_c"]))
        ax.plot(p["r_m"][~north] / sc, p["Pi_substrate_hat"][~north], "--", lw=0.8, color=line.get_color())
    ax.set_xlim(0, 2.0 * a_max / sc)
    ax.axhline(0, color="k", lw=0.5)
    ax.set_xlabel(r"$\sigma$ [%s]" % lab)
    if r.meta["case"]["cantilever"]["potential"] == "hamaker":  # no w0, deltaA: afmshell writes Pi R0 / chi
        ax.set_ylabel(r"$\Pi R_0 / \chi$  (Hamaker potential: no $w_0$, $\delta_A$)")
    else:
        ax.set_ylabel(r"$\hat\Pi = \Pi\,\delta_A / w_0$")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    ax.set_title("(c) disjoining pressure: cantilever (solid), substrate (dashed)", fontsize=9)


def plot_energies(ax, r):
    """|W_i^| = |W_i| / (chi R0^2) (eqn 12) against Delta_C, log scale; dashed where W_i < 0."""
    d = r.mono["delta_c_m"]
    xs, xl = unit_for(d, "m")
    for col, label, color in (("W_stretch_J", "stretching", "C0"), ("W_bend_J", "bending", "C1"),
                              ("W_int_J", "interaction", "C2"), ("W_gas_J", "gas compression", "C3"),
                              ("W_surface_J", "surface", "C4")):
        w = r.energy(col)
        if not np.any(np.abs(w) > 0):
            continue
        pos = np.where(w > 0, w, np.nan)
        neg = np.where(w < 0, -w, np.nan)
        ax.plot(d / xs, pos, "-", color=color, lw=1.5, label=label)
        if np.any(np.isfinite(neg)):
            ax.plot(d / xs, neg, "--", color=color, lw=1.5, label="-" + label)
    if r.buckling:
        ax.axvline(r.buckling["delta_c"] / xs, color="r", lw=0.6, ls=":", label="buckling (afmshell)")
    ax.set_yscale("log")
    ax.set_xlabel(r"$\Delta_C$ [%s]" % xl)
    ax.set_ylabel(r"$|\hat W_i| = |W_i| / (\chi R_0^2)$")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3, which="both")
    ax.set_title("(d) energy components (dashed: negative)", fontsize=9)


def draw_figure(r, fig_dir):
    """One PNG per case: the four panels above. Returns the path or None."""
    if not r.has_curve:
        return None
    fig, axes = plt.subplots(2, 2, figsize=(12, 9))
    plot_force(axes[0, 0], r)
    plot_shapes(axes[0, 1], r)
    plot_pressure(axes[1, 0], r)
    plot_energies(axes[1, 1], r)
    status = "complete" if r.complete else "stopped at Delta_C = %s" % length(r.reached)
    fig.suptitle("%s: %s  [%s, %s]" % (r.spec.figure, r.spec.title, r.name, status), fontsize=10)
    fig.tight_layout(rect=(0, 0, 1, 0.97))
    path = os.path.join(fig_dir, r.name + ".png")
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


FIG5B = (("bisphere_table1a", "k--", "dashed: Table 1a (E = 6 GPa, h = 36 nm)"),
         ("bisphere_table1b", "k-", "solid: Table 1b (E = 48 GPa, h = 13 nm)"),
         ("bisphere_fig5b_prestress", "k-.", "dash-dot: Table 1b with prestretch"))


def sweep_figure_name(r):
    return r.name + "_sweep.png"


def draw_sweep_figure(r, all_results, fig_dir):
    """Fig. 5(b) redrawn (the paper's three line styles, afmshell's buckling points) and the sweep
    of the case's InputSweep: buckling Delta_C against the swept value, the target and the root."""
    s = read_sweep(r)
    if s is None:
        return None
    sw = r.spec.sweep
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(12, 4.8))
    for name, style, label in FIG5B:
        c = all_results.get(name)
        if c is None or not c.has_curve:
            continue
        if name == r.name and s["root"] is not None:
            label += " 1 + %.2g" % (s["root"] - 1)
        ax.plot(c.raw["delta_c_m"] / NM, c.raw["force_N"] / 1e-9, style, lw=1.5, label=label)
        if c.buckling:
            ax.plot([c.buckling["delta_c"] / NM], [c.buckling["force"] / 1e-9], "ro")
    ax.axvspan(65, 70, color="0.85", label="measured buckling, 65-70 nm")
    ax.set_xlabel(r"$\Delta_C$ [nm]")
    ax.set_ylabel("F [nN]")
    ax.set_title("(a) Fig. 5(b) redrawn (red dots: afmshell's buckling points)", fontsize=9)
    ax.legend(fontsize=7, loc="upper left")
    ax.grid(alpha=0.3)
    v = np.array([x for x, b, _ in s["table"] if b is not None])
    b = np.array([b for _, b, _ in s["table"] if b is not None])
    bx.plot((v - 1) * 1e5, b / NM, "ko-", label="sweep (afmshell sweep, %d points to %s)" % (
        sw.points, length(sw.max_deformation)))
    bx.axhline(sw.target / NM, color="r", lw=0.8, ls=":", label="target %s" % length(sw.target))
    bx.axhspan(65, 70, color="0.85", label="measured 65-70 nm")
    if s["root"] is not None:
        bx.plot([(s["root"] - 1) * 1e5], [sw.target / NM], "r*", ms=12, label="root 1 + %.3g" % (s["root"] - 1))
    if r.buckling and s["root"] is not None:
        bx.plot([(s["root"] - 1) * 1e5], [r.buckling["delta_c"] / NM], "bs", mfc="none",
                label="the case's curve at the root")
    bx.set_xlabel("(%s - 1) x 1e5" % sw.key)
    bx.set_ylabel(r"buckling $\Delta_C$ [nm]")
    bx.set_title("(b) buckling point against the pre-stress", fontsize=9)
    bx.legend(fontsize=7, loc="lower right")
    bx.grid(alpha=0.3)
    fig.tight_layout()
    path = os.path.join(fig_dir, sweep_figure_name(r))
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


# --------------------------------------------------------------------------------------------
# The report.
# --------------------------------------------------------------------------------------------
def md_escape(text):
    return str(text).replace("|", "\\|").replace("\n", " ")


def rows_table(rows):
    """A markdown table of rows; notes become numbered footnotes, one number per distinct note
    (every "not reproduced yet" row carries one: case_rows guarantees it)."""
    out = ["| claim | paper | code | difference | verdict |", "|---|---|---|---|---|"]
    notes, number = [], {}
    for row in rows:
        mark = ""
        if row.note:
            if row.note not in number:
                number[row.note] = len(number) + 1
                notes.append("[%d] %s" % (number[row.note], row.note))
            mark = " [%d]" % number[row.note]
        out.append("| %s | %s | %s | %s | **%s**%s |" % tuple(md_escape(x) for x in (
            row.claim, row.paper, row.code, row.diff, row.verdict, mark)))
    return out + ([""] + notes if notes else [])


def status_line(r):
    if r.meta is None:
        return "**not reproduced yet**: %s (exit code %d)" % (r.why_not(), r.rc)
    if not r.has_curve:
        return "**not reproduced yet**: %s (exit code %d)" % (r.reason, r.rc)
    n = len(r.raw["delta_c_m"])
    s = "%d points up to Delta_C = %s, F_max = %s, %.1f s" % (n, length(r.reached), force(r.raw["force_N"].max()),
                                                               r.seconds)
    if not r.complete:
        s += "; **stopped early** (exit code 3): %s" % r.reason
    return s


def energy_section(results):
    out = ["## Energy dominance (eqn 12) and crossovers", "",
           "Largest |W_i^| at the start of the curve and every Delta_C where the largest one changes "
           "(Delta = Delta_C/2 per pole); stretching-bending exchanges and the gas share at the end of the curve. "
           "The last column is the ambient work P_A (V0 - V) / (chi R0^2), which the code's W_gas "
           "(work of the overpressure only) does not contain.", "",
           "| case | largest at start | changes of the largest | stretching = bending at Delta | "
           "W_gas / max(W_str, W_b) at end | P_A dV^ / max(W_str, W_b) at end |", "|---|---|---|---|---|---|"]
    for r in results:
        if not r.has_curve:
            continue
        first, changes = r.energy_crossovers()
        ch = ", ".join("%s from %s" % (who, length(x / 2)) for x, who in changes) or "none"
        sb = crossings(r.mono["delta_c_m"], r.energy("W_stretch_J"), r.energy("W_bend_J"))
        sb = ", ".join("%s (%s > after)" % (length(x / 2), "stretching" if w == "first" else "bending")
                       for x, w in sb) or "none"
        elastic = max(r.energy("W_stretch_J")[-1], r.energy("W_bend_J")[-1])
        v0 = 4 * math.pi / 3 * r.radius ** 3
        pa_dv = r.meta["case"]["fluid"]["ambient_pressure_Pa"] * (v0 - r.mono["volume_m3"][-1]) / (
            r.chi * r.radius ** 2)
        out.append("| %s | %s | %s | %s | %.3g | %.3g |" % (r.name, first, ch, sb,
                                                              r.energy("W_gas_J")[-1] / elastic + 0.0, pa_dv / elastic))
    return out


def reissner_section(results):
    out = ["## Reissner slopes against eqn (13b)", "",
           "Least-squares slope of F(Delta_C) on [0.2, 0.6] of the linear range (which ends at the buckling point, "
           "at the end of the curve, or where the cubic term (16b) reaches 10% of (13b)), against "
           "8 sqrt(chi kb)/D0 with the case's chi and kb.", "",
           "| case | kb^ | window | slope [N/m] | (13b) [N/m] | ratio | contact radius at F = 0 |",
           "|---|---|---|---|---|---|---|"]
    for r in results:
        if not (r.has_curve and r.reissner):
            continue
        x = r.reissner
        out.append("| %s | %.3g | %s-%s | %.4g | %.4g | %.2f | %s (%.2f R0) |" % (
            r.name, r.meta["dimensionless_groups"]["kb_hat"], length(x["lo"]), length(x["hi"]), x["slope"],
            x["eqn13b"], x["ratio"], length(x["contact_at_zero_force"]), x["contact_at_zero_force"] / r.radius))
    return out


def repeated_points(r):
    """Rows of curve.csv at the same Delta_C as the row before."""
    d = r.raw["delta_c_m"]
    same = np.abs(np.diff(d)) < 1e-13
    if not same.any():
        return []
    return ["%s: curve.csv repeats %d points at the same Delta_C (%s); the path following records its "
            "step-halving retries as accepted points before it stops." % (r.name, int(same.sum()),
                                                                         length(float(d[1:][same][0])))]


def force_mismatch(r):
    """F (traction integral) against F_equator (vertical balance of the upper half)."""
    f, fe = r.raw["force_N"], r.raw["force_equator_N"]
    mismatch = float(np.max(np.abs(f - fe)) / max(np.max(np.abs(f)), 1e-300))
    return ["%s: F and F_equator differ by up to %.2g of F_max." % (r.name, mismatch)] if mismatch > 1e-4 else []


def early_stop(r):
    """Where and after how much work a curve stopped."""
    if r.rc != 3:
        return []
    sv = r.meta["solver"]
    where = ("at Delta_C = %s" % length(r.reached)) if r.has_curve else "before the contact branch"
    return ["%s: stopped %s of %s after %d solves (%d failed, %d unknowns) in %.0f s: %s"
            % (r.name, where, length(r.max_deformation), sv.get("solves", 0),
               sv.get("failed_solves", 0), sv.get("settings", {}).get("unknowns", 0), r.seconds, r.reason)]


def film_squeeze(r):
    """For a curve stopped in the regularised zone: how much of Delta_C the film absorbed."""
    da = r.meta["case"]["cantilever"]["delta_a_m"]
    if not (r.has_curve and r.rc == 3 and da and r.mono["pole_gap_m"][-1] < 0.2 * da):
        return []
    gap = r.mono["pole_gap_m"]
    return ["%s: the pole gap fell from %s (%.2f deltaA) to %s (%.2f deltaA), %.0f%% of the Delta_C reached: the "
            "film squeeze is comparable to the shell's deformation at these loads, and the next equilibrium "
            "needs a film below the regularisation floor of the potential (0.03 deltaA since commit 3069626, "
            "0.15 deltaA before), where states are rejected; the "
            "curve ends at Delta_C/D0 = %.3f (the paper's runs reach 0.2-0.25)."
            % (r.name, length(gap[0]), gap[0] / da, length(gap[-1]), gap[-1] / da,
               100 * (gap[0] - gap[-1]) / r.reached, r.reached / (2 * r.radius))]


def missing_shapes(r):
    """Snapshot deformations on the computed curve for which afmshell wrote no shape."""
    case_file = r.meta["case"].get("source", "")
    path = case_file if os.path.isabs(case_file) else os.path.join(ROOT, case_file)
    if not os.path.exists(path):
        return []
    with open(path, "rb") as f:
        wanted = [parse_length(x) for x in tomllib.load(f).get("run", {}).get("snapshots", [])]
    written = [s["delta_c"] for s in r.shapes]
    missing = [d for d in wanted if d <= r.reached * (1 + 1e-9)
               and not any(abs(d - w) <= 0.5 * NM + 1e-3 * d for w in written)]
    if not missing:
        return []
    return ["%s: the case asks for shapes at %s on the computed curve, but afmshell wrote none for %s."
            % (r.name, ", ".join(length(d) for d in wanted), ", ".join(length(d) for d in missing))]


def solver_observations(results):
    """Things in the outputs that look like solver problems, found automatically."""
    out = []
    for r in results:
        if r.rc == TIMEOUT_RC:
            out.append("- %s: killed by --timeout after %.0f s, with nothing written (afmshell writes "
                       "metadata.json at the end)." % (r.name, r.seconds))
        if r.meta is None:
            continue
        checks = [early_stop, film_squeeze] + ([repeated_points, force_mismatch,
                                               missing_shapes] if r.raw else [])
        for check in checks:
            out += ["- " + line for line in check(r)]
    return out


def case_numbers(r, all_results):
    """r.numbers() with the numbers of its claims that compute one (claims with a numbers method)."""
    n = r.numbers()
    if r.has_curve:
        for claim in r.spec.claims:
            if hasattr(claim, "numbers"):
                n.update(claim.numbers(r, all_results))
    return n


def expected_check(results, path, timeout_fails=False, all_results=None):
    """Rows (case, quantity, pinned value, tolerance, code value, status) for expected.json.

    A case killed by --timeout says nothing about its numbers: "not run (timed out)", which
    counts as a failure of a non-pending entry only with timeout_fails (--timeout-fails)."""
    if not os.path.exists(path):
        return [], 0
    spec = json.load(open(path))
    by_name = {r.name: r for r in results}
    rows, failures = [], 0
    for e in spec["entries"]:
        r = by_name.get(e["case"])
        if r is None:
            continue
        got = case_numbers(r, all_results or by_name).get(e["quantity"])
        tol = e.get("rel_tol", 0) * abs(e["value"]) + e.get("abs_tol", 0)
        if r.rc == TIMEOUT_RC:  # a time limit says nothing about the numbers
            status = "not run (timed out)"
        elif got is None:
            status = "pending" if e.get("pending") else "MISSING"
        elif abs(got - e["value"]) <= tol:
            status = "pass" + (" (was pending)" if e.get("pending") else "")
        else:
            status = "pending" if e.get("pending") else "FAIL"
        failures += status in ("FAIL", "MISSING") or (timeout_fails and status.startswith("not run")
                                                      and not e.get("pending"))
        rows.append((e["case"], e["quantity"], e["value"], tol, got, status, e.get("source", "")))
    return rows, failures


def reused_note(out_root):
    """For --reuse: the wall time of the last full run, which produced the case outputs."""
    path = os.path.join(out_root, "last_run.json")
    last = json.load(open(path)) if os.path.exists(path) else None
    return (" (--reuse: the case outputs come from the full run of %s, which took %.1f s with %d jobs)"
            % (last["date"], last["elapsed"], last["jobs"])) if last else " (--reuse: outputs of earlier runs)"


def shown_path(path):
    """path relative to the repository root when it lies inside it, else as given."""
    rel_path = os.path.relpath(path, ROOT)
    return path if rel_path.startswith("..") else rel_path


def buckling_criterion(results):
    """The buckling criterion as afmshell's metadata.json states it (the same for every case)."""
    texts = sorted({r.meta.get("buckling_criterion") for r in results if r.meta and r.meta.get("buckling_criterion")})
    return " / ".join(texts) if texts else "not stated (no case wrote metadata.json)"


COUNT_KINDS = (("paper", "substantive claims of the paper"),
               ("group", "printed dimensionless groups and quantities computed from the printed inputs "
                         "(arithmetic on the inputs, no solve)"),
               ("teaching", "teaching-case header claims (the repository's own cases, not the paper)"),
               ("check", "code checks (not the paper)"))


def count_line(counts, kind):
    n = {v: counts.get((kind, v), 0) for v in VERDICTS}
    total = sum(n.values())
    parts = ["%d agree" % n[AGREES], "%d differ" % n[DIFFERS]]
    parts += ["%d undetermined" % n[UNDETERMINED]] if n[UNDETERMINED] else []
    parts += ["%d not reproduced yet" % n[PENDING]]
    return total, ", ".join(parts)


def count_lines(counts):
    """The report's head: one count per kind of row (never one mixed total)."""
    out = []
    for kind, label in COUNT_KINDS:
        total, text = count_line(counts, kind)
        if total:
            out.append("- **%s: %d** (%s)" % (label, total, text))
    findings = sum(v for (k, verdict), v in counts.items() if verdict == FINDING)
    out.append("- sensitivity runs (a paper case rerun with one input changed, to settle a difference): %d "
               "findings, reported with what the run showed, not counted as agreement" % findings)
    return out


def write_report(results, all_results, path, out_root, elapsed, jobs, expected_path, reused, binary=BINARY,
                 command=COMMAND):
    """validation/REPORT.md: generated, never edited by hand."""
    counts = {}   # (kind, verdict) -> rows
    sections = []
    for r in results:
        rows = case_rows(r, all_results)
        for row in rows:
            counts[(row.kind, row.verdict)] = counts.get((row.kind, row.verdict), 0) + 1
        fig = os.path.relpath(os.path.join(out_root, "figures", r.name + ".png"), os.path.dirname(path))
        sections += ["### %s: %s (`%s`)" % (r.spec.figure, r.spec.title, r.name), "", status_line(r), ""]
        if r.has_curve:
            sections += ["Figure: [%s](%s)" % (os.path.basename(fig), fig) +
                         "; shapes: %s." % r.spec.snapshots_source, ""]
        if r.spec.sweep:
            sfig = os.path.relpath(os.path.join(out_root, "figures", sweep_figure_name(r)), os.path.dirname(path))
            sections += ["Fig. 5(b) redrawn with this curve, and the sweep: [%s](%s)." % (
                os.path.basename(sfig), sfig), ""]
        sections += rows_table(rows) + [""]
    commit = subprocess.run(["git", "describe", "--always", "--dirty"], cwd=ROOT, capture_output=True,
                            text=True).stdout.strip()
    head = ["# Reproduction report (GENERATED: do not edit)", "",
            "Generated by `validation/reproduce.py`; regenerate with `%s` (from the repository root, after "
            "`cmake --build build --target afmshell`)." % command, "",
            "- source: commit `%s`, %s, %s, %d parallel jobs, integrator %s" % (
                commit, datetime.datetime.now().strftime("%Y-%m-%d %H:%M"), platform.node() or "machine", jobs,
                " / ".join(sorted({r.integrator for r in results if r.integrator})) or "-"),
            "- solver: `%s` built %s (copied to OUT/bin/ for the run); total wall time %.1f s for "
            "%d cases, load average before the run %.2f" % (shown_path(binary),
                ", ".join(sorted({r.binary_built for r in results if r.binary_built})), elapsed,
                len(results), LOAD_AT_START) + (reused_note(out_root) if reused else ""),
] + count_lines(counts) + [
            "- information rows (a comparison reported without a verdict, e.g. with a leading-order law where "
            "a measured value decides, or a law the paper does not claim for the case): %d; not counted above."
            % sum(v for (k, verdict), v in counts.items() if verdict == INFORMATION),
            "- tolerances (fixed, never tuned per case): printed groups must round to the printed digits; "
            "asymptotic laws (13)-(17) within %d%%; numbers read off the paper's own simulations within %d%%; "
            "measured ranges must contain the code's value." % (100 * TOL_ASYMPTOTIC, 100 * TOL_SIMULATED),
            "- buckling point = afmshell's own, the `buckling` entry of each case's metadata.json (this script "
            "does not detect buckling itself; where metadata.json has `buckling = null` the report says that "
            "afmshell found none). Its criterion, as metadata.json states it: \"%s\". The paper identifies buckling as 'the "
            "point of transition from the linear (Reissner) to the curved down (Pogorelov) nonlinear part'. The "
            "first ring contact (`first_ring_contact`) is drawn too." % buckling_criterion(results),
            "- Delta = Delta_C/2 per pole throughout (flat cantilever and substrate with the same potential).",
            "- figures: `%s/<case>.png` (not committed; the script writes them)." % shown_path(
                os.path.join(out_root, "figures")), ""]
    summary = ["## Cases", "", "| case | figure | status | integrator | time [s] |", "|---|---|---|---|---|"]
    for r in results:
        st = "complete" if r.complete else ("stopped at %s" % length(r.reached) if r.has_curve else
                                            "not reproduced yet")
        summary.append("| %s | %s | %s | %s | %.1f |" % (r.name, r.spec.figure, st, r.integrator or "-", r.seconds))
    pending_list = ["## Not reproduced yet", ""]
    for r in results:
        if not r.has_curve or not r.complete:
            pending_list.append("- %s (%s): %s" % (r.name, r.spec.figure, r.why_not()))
    if len(pending_list) == 2:
        pending_list.append("- none: every case completes its curve")
    exp_rows, _ = expected_check(results, expected_path, all_results=all_results)
    exp = ["## Pinned numbers (validation/expected.json)", "",
           "| case | quantity | pinned | tolerance | code | status | source |", "|---|---|---|---|---|---|---|"]
    exp += ["| %s | %s | %.4g | %.2g | %s | %s | %s |" % (c, q, v, t, "-" if g is None else "%.4g" % g, s,
                                                            md_escape(src)) for c, q, v, t, g, s, src in exp_rows]
    obs = ["## Solver observations (found automatically in the outputs)", ""] + (solver_observations(results) or
                                                                                 ["- none"])
    text = head + summary + [""] + ["## Claims by case", ""] + sections + reissner_section(results) + [""] + \
        energy_section(results) + [""] + pending_list + [""] + exp + [""] + obs + [""]
    with open(path, "w") as f:
        f.write("\n".join(text))
    return counts


# --------------------------------------------------------------------------------------------
# Main.
# --------------------------------------------------------------------------------------------
def parse_args(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--only", nargs="+", choices=sorted(CASES), metavar="CASE",
                   help="run and report only these cases (one or more)")
    p.add_argument("--jobs", type=int, default=2, help="cases run at once (default 2)")
    p.add_argument("--out", default=os.path.join(ROOT, "out", "validation"), help="output directory")
    p.add_argument("--reuse", action="store_true", help="do not rerun cases with existing output")
    p.add_argument("--timeout", type=float, default=1800, help="seconds one case may run (default 1800)")
    p.add_argument("--check", action="store_true", help="exit 1 when a pinned number is missed")
    p.add_argument("--timeout-fails", action="store_true",
                   help="with --check, a case killed by --timeout fails its non-pending entries")
    p.add_argument("--binary", default=BINARY, help="the afmshell to run (default build/afmshell)")
    p.add_argument("--integrator", choices=("case", "cvodes", "odeint"), default="case",
                   help="ODE integrator of every run (default: the case file's, i.e. afmshell's default CVODES)")
    p.add_argument("--report", help="report path (default validation/REPORT.md for all cases, "
                   "OUT/REPORT_<CASE>.md for one, OUT/REPORT_subset.md for several)")
    return p.parse_args(argv)


def main(argv):
    args = parse_args(argv)
    # the command the report names: the documented one, or this run's own for a partial run
    command = COMMAND if not (args.only or args.report or args.binary != BINARY) else \
        " ".join(["/usr/bin/python3", "validation/reproduce.py"] + [a for a in argv if a != "--reuse"])
    out_root = os.path.abspath(args.out)
    fig_dir = os.path.join(out_root, "figures")
    os.makedirs(fig_dir, exist_ok=True)
    names = [n for n in CASES if n in args.only] if args.only else list(CASES)
    t0 = time.time()
    binary = snapshot_binary(out_root, os.path.abspath(args.binary))

    integrator = None if args.integrator == "case" else args.integrator

    def job(name):
        rc, err, secs = run_case(name, CASES[name], out_root, args.reuse, binary, args.timeout, integrator)
        r = Result(name, CASES[name], os.path.join(out_root, name), rc, err, secs)
        if CASES[name].other_integrator and r.integrator:
            run_case(name, CASES[name], out_root, args.reuse, binary, args.timeout,
                     "odeint" if r.integrator == "cvodes" else "cvodes", OTHER_INTEGRATOR)
        what = {0: "complete", 3: "stopped early", TIMEOUT_RC: "timed out"}.get(rc, "failed (exit code %d)" % rc)
        detail = ("%d points to Delta_C = %s" % (len(r.raw["delta_c_m"]), length(r.reached))) if r.has_curve \
            else r.why_not()
        print("[%5.1f s] %-22s %s, %s (%.1f s)" % (time.time() - t0, name, what, detail, secs), flush=True)
        return r

    with ThreadPoolExecutor(max_workers=max(1, args.jobs)) as pool:
        results = list(pool.map(job, names))
    for r in results:  # matplotlib is not thread-safe: draw here, one figure at a time
        draw_figure(r, fig_dir)
    all_results = {name: load_existing(name, out_root) for name in CASES if name not in names}
    all_results.update({r.name: r for r in results})
    for r in results:
        if r.spec.sweep:
            draw_sweep_figure(r, {k: v for k, v in all_results.items() if v is not None}, fig_dir)
    elapsed = time.time() - t0
    if not (args.reuse or args.only):
        with open(os.path.join(out_root, "last_run.json"), "w") as f:
            json.dump({"elapsed": elapsed, "jobs": args.jobs,
                       "date": datetime.datetime.now().strftime("%Y-%m-%d %H:%M")}, f)
    with open(os.path.join(out_root, "numbers.json"), "w") as f:
        json.dump({r.name: case_numbers(r, all_results) for r in results}, f, indent=1, sort_keys=True)
    if args.report:
        report = os.path.abspath(args.report)
    elif args.only:
        report = os.path.join(out_root, "REPORT_%s.md" % (names[0] if len(names) == 1 else "subset"))
    else:
        report = os.path.join(ROOT, "validation", "REPORT.md")
    expected_path = os.path.join(ROOT, "validation", "expected.json")
    counts = write_report(results, all_results, report, out_root, elapsed, args.jobs, expected_path, args.reuse,
                          os.path.abspath(args.binary), command)
    print("total %.1f s: %s; report %s, figures %s" % (
        elapsed, "; ".join("%s: %s" % (kind, count_line(counts, kind)[1]) for kind, _ in COUNT_KINDS
                           if count_line(counts, kind)[0]),
        os.path.relpath(report, ROOT), os.path.relpath(fig_dir, ROOT)))
    if args.check:
        _, failures = expected_check(results, expected_path, args.timeout_fails, all_results)
        if failures:
            print("reproduce.py --check: %d pinned numbers missed (see the report)" % failures, file=sys.stderr)
            return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
