#!/usr/bin/python3
"""The (kb^, PA^) regime map of section II-B / III (docs/sweeps.md): an `afmshell sweep` of a base
case over kb_hat x PA_hat (log grids), each point's curve classified by the sweep's regime rule,
drawn as a map coloured by response type with the paper's gas-filled cases marked.

    validation/regime_map.py [--binary build/afmshell] [--out out/regime_map] [--n 5]
                             [--points 10] [--threads 2] [--full-curves] [--plot-only]

Each curve ends at its buckling event (`--stop-at buckling`: the regime needs only whether the
shell buckles) and starts from its PA_hat-neighbour's zero-force state (`--warm-start`, chains
along PA_hat); --full-curves traces every curve from the sphere to --max-deformation instead.

kb_hat is solved for bending_modulus and PA_hat for ambient_pressure (the base case's chi = 0.19
N/m and R0 = 2.1 um held: Definity, cases/definity_fig7.toml, with its W0^ and deltaA^). The
sweep resumes: run it again after an interruption, or with --plot-only to redraw.
Use Debian's /usr/bin/python3 (python3-matplotlib)."""
import argparse
import csv
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

# Paper cases with a gas core, (kb^, PA^) as printed (figure captions, Table 1).
PAPER_CASES = [
    ("PAH/PSS, Fig. 4", 9.4e-7, 1.3e-1),
    ("biSphere 1a", 3.3e-5, 9.4e-4),
    ("biSphere 1b", 4.3e-6, 3.2e-4),
    ("Definity, Fig. 7", 6.9e-4, 1.1),
    ("Abou-Saleh, Fig. 9", 7.5e-2, 2.3),
]

# regime sequence -> (legend label, colour)
CLASSES = [
    ("pogorelov", "Reissner then Pogorelov (buckles)", "tab:red"),
    ("pressure", "Reissner then pressure-dominated", "tab:blue"),
    ("cubic", "cubic from the start", "tab:purple"),
    ("other", "Reissner only / stiffening / softening", "tab:gray"),
    ("failed", "failed or stopped early", "black"),
]


def category(row):
    seq = row["regime"]
    if row["status"] != "complete" and not seq:
        return "failed"
    if "pogorelov" in seq:
        return "pogorelov"
    if seq == "cubic":
        return "cubic"
    if seq == "reissner>pressure":
        return "pressure"
    if row["status"] != "complete":
        return "failed"
    return "other"


def run_sweep(a):
    cmd = [a.binary, "sweep", os.path.join(ROOT, "cases", "definity_fig7.toml"),
           "--vary", "kb_hat=%g:%g:%d:log" % (a.kb[0], a.kb[1], a.n),
           "--vary", "PA_hat=%g:%g:%d:log" % (a.pa[0], a.pa[1], a.n),
           "--points", str(a.points), "--integrator", "odeint", "--continuation", "arclength",
           "--max-deformation", a.max_deformation, "--point-timeout", str(a.point_timeout),
           "--threads", str(a.threads), "--at", "100nm,300nm", "-o", a.out]
    if not a.full_curves:
        cmd += ["--stop-at", "buckling", "--warm-start"]
    print(" ".join(cmd), flush=True)
    rc = subprocess.call(cmd)
    if rc not in (0, 3):  # 3: some point stopped or failed; its row says why
        sys.exit("afmshell sweep failed with exit code %d" % rc)


def draw(a, rows):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    kbs = sorted({float(r["kb_hat"]) for r in rows})
    pas = sorted({float(r["PA_hat"]) for r in rows})
    fig, ax = plt.subplots(figsize=(7.5, 6.6))
    # one cell per point, its edges halfway (in the logarithm) between neighbours
    def edges(v):
        lv = [math.log10(x) for x in v]
        step = (lv[-1] - lv[0]) / max(len(lv) - 1, 1) if len(lv) > 1 else 1.0
        return [10 ** (lv[0] - step / 2)] + [10 ** ((lv[i] + lv[i + 1]) / 2) for i in range(len(lv) - 1)] + \
               [10 ** (lv[-1] + step / 2)]
    ek, ep = edges(kbs), edges(pas)
    colour = {k: c for k, _, c in CLASSES}
    for r in rows:
        i, j = kbs.index(float(r["kb_hat"])), pas.index(float(r["PA_hat"]))
        cat = category(r)
        ax.fill([ek[i], ek[i + 1], ek[i + 1], ek[i]], [ep[j], ep[j], ep[j + 1], ep[j + 1]],
                color=colour[cat], alpha=0.55, lw=0)
        label = r["regime"].replace(">", ">\n")
        if r["status"] != "complete":
            label = (label + "\n" if label else "") + "(%s)" % r["status"]
        if len(kbs) > 12:  # a fine map: colours only
            continue
        ax.text(math.sqrt(ek[i] * ek[i + 1]), math.sqrt(ep[j] * ep[j + 1]), label, ha="center", va="center",
                fontsize=6)
    for name, kb, pa in PAPER_CASES:
        if ek[0] <= kb <= ek[-1] and ep[0] <= pa <= ep[-1]:
            ax.plot(kb, pa, "k*", ms=11)
            ax.annotate(name, (kb, pa), xytext=(5, 5), textcoords="offset points", fontsize=8)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlim(ek[0], ek[-1])
    ax.set_ylim(ep[0], ep[-1])
    ax.set_xlabel(r"$\hat k_b = k_b / (\chi R_0^2)$")
    ax.set_ylabel(r"$\hat P_A = P_A R_0 / \chi$")
    ax.set_title("Response type up to $\\Delta_C$ = %s (Definity base: $\\hat W_0$ = 5.2e-4, "
                 "$\\delta_A/R_0$ = 0.024)" % a.max_deformation, fontsize=9)
    handles = [plt.Rectangle((0, 0), 1, 1, color=c, alpha=0.55) for _, _, c in CLASSES]
    ax.legend(handles, [l for _, l, _ in CLASSES], fontsize=7, loc="upper center", bbox_to_anchor=(0.5, -0.12),
              ncol=3, framealpha=0.9)
    png = os.path.join(a.out, "regime_map.png")
    fig.tight_layout()
    fig.savefig(png, dpi=130)
    print("wrote", png)


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--binary", default=os.path.join(ROOT, "build", "afmshell"))
    p.add_argument("--out", default=os.path.join(ROOT, "out", "regime_map"))
    p.add_argument("--n", type=int, default=5, help="points per axis")
    p.add_argument("--kb", type=float, nargs=2, default=[3e-6, 1e-3])
    p.add_argument("--pa", type=float, nargs=2, default=[1e-3, 3.0])
    p.add_argument("--points", type=int, default=10, help="points per curve")
    p.add_argument("--max-deformation", default="500nm")
    p.add_argument("--point-timeout", type=float, default=0,
                   help="seconds after which a point fails (0: none, the table then does not depend on the load)")
    p.add_argument("--full-curves", action="store_true",
                   help="no --stop-at buckling and no --warm-start: every curve from the sphere to the end")
    p.add_argument("--threads", type=int, default=2)
    p.add_argument("--plot-only", action="store_true")
    a = p.parse_args()
    if not a.plot_only:
        run_sweep(a)
    with open(os.path.join(a.out, "sweep.csv")) as f:
        rows = list(csv.DictReader(f))
    counts = {}
    for r in rows:
        counts[category(r)] = counts.get(category(r), 0) + 1
    print("regimes:", ", ".join("%s %d" % kv for kv in sorted(counts.items())))
    for r in rows:
        print("  kb^ %-10.3g PA^ %-10.3g %-9s %s" % (float(r["kb_hat"]), float(r["PA_hat"]), r["status"], r["regime"]))
    draw(a, rows)


if __name__ == "__main__":
    main()
