#!/usr/bin/python3
"""Speed against error on the cone (the pyramid's equal-area cone, axisymmetric): Q1P0 and Q2P1,
the uniform films of the first wave and the locally refined ones, at gamma_W = 1000, 10 and 2.17.

Runs apps/indent -indenter cone (loading to 0.5 R0 and unloading past the pull-off; the default
path of each gamma_W: traced at 1000 and 10, the experiment's at 2.17) on each mesh of MESHES and
each gamma_W, reads summary.json and writes bench/results/cone_order.{csv,md} and the plot
bench/results/cone_order.png: the errors of P(0.5 R0) and of the pull-off against wall and dofs.
The errors are taken against a reference run per gamma_W that is finer than every run it judges
in both things the error is made of: Q2P1 with elements of 0.25 r0 at the surface (nodes 0.125 r0
apart) in a fine box 2.5 R0 wide (the default box, 1.5 R0, cuts the adhesive zone at the turn at
gamma_W = 2.17: bench/results/refinement.md). Counts (dofs, states, Newton iterations) do not
depend on the machine; walls do (run it alone).

Usage: bench/cone_order.py [--build build] [--gammas 1000,10,2.17] [--from-csv]
"""
import argparse
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from common import read_rows, run_app  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
# (family, order, the mesh's name, its options). "uniform": the first wave's films, -mesh N
# elements along R0 through the whole thickness; "refined": elements of -refine_h r0 in a box
# about the axis, coarser by 3 per level beyond it and below, down to the 4-elements film.
MESHES = [("uniform", 1, "10 el/R0", ["-mesh", "10"]),
          ("uniform", 1, "25 el/R0", ["-mesh", "25"]),
          ("refined", 1, "h 1", ["-mesh", "4", "-refine_h", "1"]),
          ("refined", 1, "h 0.5", ["-mesh", "4", "-refine_h", "0.5"]),
          ("refined", 1, "h 0.25", ["-mesh", "4", "-refine_h", "0.25"]),
          ("uniform", 2, "5 el/R0", ["-mesh", "5", "-quadrature", "12"]),
          ("uniform", 2, "10 el/R0", ["-mesh", "10"]),
          ("refined", 2, "h 1", ["-mesh", "4", "-refine_h", "1"]),
          ("refined", 2, "h 0.5", ["-mesh", "4", "-refine_h", "0.5"])]
REFERENCE = ("reference", 2, "h 0.25, box 2.5 R0", ["-mesh", "4", "-refine_h", "0.25", "-refine_radius", "2.5"])
KEYS = ["gamma_w", "family", "order", "mesh", "dofs", "steps", "newton", "wall", "memory_MB", "P_turn", "P_pulloff",
        "err_turn", "err_pulloff"]


def measure(build, gammas):
    rows = []
    for g in gammas:
        for family, order, name, opts in MESHES + [REFERENCE]:
            tag = f"gw{g}_{family}_q{order}_{name.split(',')[0].replace(' ', '').replace('/', '')}"
            s = run_app(build, "indent", os.path.join("/tmp", "cgc_cone_order", tag),
                        ["-indenter", "cone", "-gamma_w", g, "-order", str(order)] + opts, rerun=True)
            if s["completed"] != "yes":
                sys.exit(f"cone_order: {tag} did not complete ({s['completed']}): no error can be taken from it")
            rows.append(dict(gamma_w=g, family=family, order=order, mesh=name, dofs=s["dofs"], steps=s["steps"],
                             newton=s["newton_iterations"], wall=s["wall_seconds"],
                             memory_MB=s["peak_memory_MB_rank0"], P_turn=s["P_at_u_max_over_ER02"],
                             P_pulloff=s["pulloff_over_ER02"]))
            print(f"gamma_W {g:5s} {family:9s} Q{order} {name:18s}: P(0.5 R0) {s['P_at_u_max_over_ER02']:.7g} pull-off "
                  f"{s['pulloff_over_ER02']:.7g}, {s['dofs']} dofs, {s['newton_iterations']} its, "
                  f"{s['wall_seconds']:.1f} s", flush=True)
    return rows


def add_errors(rows):
    for r in rows:
        ref = next(x for x in rows if x["gamma_w"] == r["gamma_w"] and x["family"] == "reference")
        r["err_turn"] = abs(r["P_turn"] - ref["P_turn"]) / abs(ref["P_turn"])
        r["err_pulloff"] = abs(r["P_pulloff"] - ref["P_pulloff"]) / abs(ref["P_pulloff"])


def write_table(rows):
    with open(os.path.join(HERE, "results", "cone_order.md"), "w") as f:
        f.write("`bench/cone_order.py` (1 rank; `apps/indent -indenter cone -gamma_w G -order K MESH`, the default "
                "path of each gamma_W). Errors against the reference row of the same gamma_W (Q2P1, 0.25 r0 at the "
                "surface in a box 2.5 R0 wide); walls on this machine, indicative if anything ran beside it.\n\n")
        f.write("| gamma_W | mesh | order | dofs | states | Newton | wall [s] | MB | P(0.5 R0) [E R0^2] | err | "
                "pull-off [E R0^2] | err |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n")
        for r in rows:
            f.write(f"| {r['gamma_w']} | {r['family']} {r['mesh']} | {'Q1P0' if int(r['order']) == 1 else 'Q2P1'} | "
                    f"{int(r['dofs'])} | {int(r['steps'])} | {int(r['newton'])} | {float(r['wall']):.1f} | "
                    f"{float(r['memory_MB']):.0f} | {float(r['P_turn']):.7g} | {float(r['err_turn']):.1e} | "
                    f"{float(r['P_pulloff']):.7g} | {float(r['err_pulloff']):.1e} |\n")


def plot(rows, gammas):
    """Per gamma_W (columns) the errors of P(0.5 R0) (top) and of the pull-off (bottom) against the
    wall, each family and order a line (the reference itself has no error to draw)."""
    fig, axes = plt.subplots(2, len(gammas), figsize=(4.2 * len(gammas), 7.5), squeeze=False)
    styles = {("uniform", 1): "o:", ("refined", 1): "o-", ("uniform", 2): "s:", ("refined", 2): "s-"}
    for col, g in enumerate(gammas):
        for (family, order), style in styles.items():
            pts = [r for r in rows if r["gamma_w"] == g and r["family"] == family and int(r["order"]) == order]
            for ax, key in zip(axes[:, col], ("err_turn", "err_pulloff")):
                # (an error below 1e-6 is the reference's own digits: drawn at 1e-6)
                ax.loglog([r["wall"] for r in pts], [max(r[key], 1e-6) for r in pts], style,
                          label=f"{family}, {'Q1P0' if order == 1 else 'Q2P1'}")
        axes[0, col].set_title(f"cone, gamma_W = {g}")
        axes[1, col].set_xlabel("wall time [s] (1 rank)")
    axes[0, 0].set_ylabel("P(0.5 R0): error vs the reference")
    axes[1, 0].set_ylabel("pull-off: error vs the reference")
    for ax in axes.flat:
        ax.grid(True, which="both", alpha=0.3)
    axes[0, 0].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(HERE, "results", "cone_order.png"), dpi=120)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--gammas", default="1000,10,2.17", help="comma-separated; the others' rows are kept from the csv")
    ap.add_argument("--from-csv", action="store_true", help="redo the table and plot from the last results")
    a = ap.parse_args()
    path = os.path.join(HERE, "results", "cone_order.csv")
    rows = read_rows(path, ("gamma_w", "family", "mesh"))
    gammas = a.gammas.split(",")
    if not a.from_csv:
        rows = [r for r in rows if r["gamma_w"] not in gammas] + measure(a.build, gammas)
    add_errors(rows)
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=KEYS, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    write_table(rows)
    plot(rows, sorted({r["gamma_w"] for r in rows}, key=lambda g: -float(g)))
    print("wrote bench/results/cone_order.{csv,md,png}")


if __name__ == "__main__":
    sys.exit(main())
