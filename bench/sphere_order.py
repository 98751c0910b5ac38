#!/usr/bin/python3
"""Element order against cost on the sphere: Q1P0 and Q2P1 over mesh sizes.

Runs apps/sphere (data/sphere.yaml, at the rigid flat or two bodies) at order 1 and 2 on a sequence of mesh
sizes h for each model, reads summary.json and writes bench/results/sphere_order.{csv,md} and
the speed-versus-error plot bench/results/sphere_order.png. The error of each run is taken
against the finest order-2 run of the same model (named in the table): discretisation only.
Counts (dofs, states, Newton iterations) do not depend on the machine; walls do (run it alone).

Models: "reduced" (-E2 1e12 -nu1 0: an E = 1, nu = 0 hemisphere on a rigid flat, the case of
issue 19's table, on the graded tensor mesh), "reduced_refined" (the same on the refined mesh,
-fine_depth 3: its errors against the graded mesh's finest order-2 run), "reduced_refdens" (the same with the reference densities, J_k = 1: what the
cell-mean density factor costs each order) and "rubber" (nu = 0.499 on the rigid flat of the
same E*); "two_bodies" (the default scene: two deformable bodies, nu = 0.499, the refined mesh,
the normal field; at order 2 each body's 3-node faces against the other's curved segments) and
"two_bodies_nu0" (the same at nu = 0).
Usage: bench/sphere_order.py [--build build] [--ranks 1] [--models reduced,reduced_refined,reduced_refdens,rubber,two_bodies,two_bodies_nu0] [--quick] [--from-csv]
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
GRADED = ["-fine_depth", "0"]
MODELS = [("reduced", ["-rigid_flat", "-E2", "1e12", "-nu1", "0"] + GRADED),
          ("reduced_refined", ["-rigid_flat", "-E2", "1e12", "-nu1", "0", "-fine_depth", "3"]),
          ("reduced_refdens", ["-rigid_flat", "-E2", "1e12", "-nu1", "0", "-densities", "reference"] + GRADED),
          ("rubber", ["-rigid_flat"] + GRADED),
          ("two_bodies", []),
          ("two_bodies_nu0", ["-nu1", "0", "-nu2", "0"])]
# A model whose errors are taken against another's finest order-2 run: the refined mesh against
# the graded one's, an independent mesh family.
REFERENCE = {"reduced_refined": "reduced"}
SIZES = {1: [1.0, 0.5, 0.25, 0.125], 2: [2.0, 1.0, 0.5, 0.25]}
# The two-body scenes have twice the dofs of the rigid flat's at each h: one level less.
MODEL_SIZES = {"two_bodies": {1: [1.0, 0.5, 0.25], 2: [2.0, 1.0, 0.5]},
               "two_bodies_nu0": {1: [1.0, 0.5, 0.25], 2: [2.0, 1.0, 0.5]}}
# The least load located between states (to 1e-3 r0 in u), not the least sampled state: the
# states lie ~0.004 R0 apart at the pull-off, where the sampled least load scatters by ~1 %.
LOCATE = ["-minimum_du", "1e-3"]
KEYS = ["model", "order", "h", "dofs", "steps", "newton", "wall", "P_lc", "P_dc", "err_lc", "err_dc", "reference"]


def measure(build, ranks, quick, models):
    rows = []
    for model, opts in MODELS:
        if model not in models:
            continue
        for order, hs in MODEL_SIZES.get(model, SIZES).items():
            for h in (hs[:2] if quick else hs):
                out = os.path.join("/tmp", "cgc_order", f"{model}_q{order}_h{h}")
                s = run_app(build, "sphere", out, opts + LOCATE + ["-order", str(order), "-h", str(h)], ranks=ranks,
                            rerun=True, options_file=os.path.join(ROOT, "data", "sphere.yaml"))
                p = s["pulloff_P_over_ER02"]
                rows.append(dict(model=model, order=order, h=h, dofs=s["dofs"], steps=s["steps"],
                                 newton=s["newton_iterations"], wall=s["wall_seconds"],
                                 P_lc=p["load_control"], P_dc=p["displacement_control"]))
                print(f"{model:8s} order {order} h={h:<5}: P_lc={p['load_control']:.6e} "
                      f"P_dc={p['displacement_control']} {s['dofs']} dofs {s['newton_iterations']} its "
                      f"{s['wall_seconds']:.1f} s", flush=True)
    return rows


def relative(x, ref):
    return abs(x - ref) / abs(ref) if x is not None and ref is not None else None


# The load-control pull-off's limit where a study has one, an independent reference (the finest
# run of an order is not: it sits inside the sequence it judges): docs/validation.md, "The
# refined sphere meshes" (the refined Q2P1 sequence's extrapolation), "The projection onto the
# neighbour" (the graded Q1P0 meshes' Richardson limit); at nu = 0 with two bodies this study's
# own Q1P0 sequence h = 1, 0.5, 0.25 extrapolated at its observed order 1.19 (Q2P1's h = 2, 1,
# 0.5 gives -6.911e-3, order 1.13: that limit is uncertain by 0.2 %).
LIMITS = {"reduced_refined": (-7.5427e-3, "refined Q2P1 limit"),
          "two_bodies": (-7.7543e-3, "graded Q1P0 limit"),
          "two_bodies_nu0": (-6.9268e-3, "Q1P0 Richardson, +-0.2 %")}


def add_errors(rows):
    for model, _ in MODELS:
        mine = [r for r in rows if r["model"] == model]
        if not mine:
            continue
        of = REFERENCE.get(model, model)
        ref = min((r for r in rows if r["model"] == of and r["order"] == 2), key=lambda r: r["h"])
        limit, named = LIMITS.get(model, (ref["P_lc"], f"{of} order 2 h={ref['h']}"))
        for r in mine:
            r["reference"] = f"load ctrl: {named}; displ. ctrl: {of} order 2 h={ref['h']}"
            r["err_lc"] = relative(r["P_lc"], limit)
            r["err_dc"] = relative(r["P_dc"], ref["P_dc"])


def fmt(x, spec):
    return "-" if x is None or x == "" else format(float(x), spec)


def write_table(rows, ranks):
    with open(os.path.join(HERE, "results", "sphere_order.md"), "w") as f:
        f.write(f"`bench/sphere_order.py --ranks {ranks}`. Pull-off forces (load control, and displacement control "
                "located between states) and their differences from the model's limit where one is known "
                "(load control: the reference column), else from the finest order-2 mesh of the same model "
                "(errors only where that has converged: docs/validation.md, 'Q2P1 in the scenes'); "
                "walls on this machine, beside nothing else only if it was quiet (the two-body rows: beside "
                "two 1-rank matrix jobs, indicative).\n\n")
        f.write("| model | order | h [r0] | dofs | states | Newton | wall [s] | P_c load ctrl [E R0^2] | err | "
                "P_c displ. ctrl | err | reference |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n")
        for r in rows:
            f.write(f"| {r['model']} | {int(r['order'])} | {r['h']} | {int(r['dofs'])} | {int(r['steps'])} | "
                    f"{int(r['newton'])} | {float(r['wall']):.1f} | {fmt(r['P_lc'], '.6e')} | {fmt(r['err_lc'], '.1e')} | "
                    f"{fmt(r['P_dc'], '.6e')} | {fmt(r['err_dc'], '.1e')} | {r['reference']} |\n")


# The models on the refined meshes (the default since issue 19) go into the plot.
PLOTTED = ["reduced_refined", "two_bodies", "two_bodies_nu0"]


def plot(rows, ranks):
    """The load-control pull-off's error against the wall (left) and the dofs (right, the count
    that does not depend on the machine), each plotted model with both orders."""
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5), sharey=True)
    for model in PLOTTED:
        for order in (1, 2):
            pts = [r for r in rows if r["model"] == model and r["order"] == order and r["err_lc"]]
            if not pts:
                continue
            style, label = ("o-" if order == 1 else "s--"), f"{model}, {'Q1P0' if order == 1 else 'Q2P1'}"
            for ax, key in zip(axes, ("wall", "dofs")):
                line, = ax.loglog([r[key] for r in pts], [r["err_lc"] for r in pts], style, label=label)
                for r in pts:
                    ax.annotate(f"h={r['h']}", (r[key], r["err_lc"]), fontsize=6, color=line.get_color())
    axes[0].set_xlabel(f"wall time [s] ({ranks} rank{'s' if ranks > 1 else ''})")
    axes[1].set_xlabel("dofs")
    axes[0].set_ylabel("pull-off (load control): error vs the model's limit")
    for ax in axes:
        ax.grid(True, which="both", alpha=0.3)
    axes[1].legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(os.path.join(HERE, "results", "sphere_order.png"), dpi=120)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--ranks", type=int, default=1)
    ap.add_argument("--quick", action="store_true", help="the two coarsest meshes of each order")
    ap.add_argument("--models", default="reduced,reduced_refined,reduced_refdens,rubber",
                    help="comma-separated, of MODELS; the rows of the others are kept from the csv")
    ap.add_argument("--from-csv", action="store_true", help="redo the table and plot from the last results")
    a = ap.parse_args()
    path = os.path.join(HERE, "results", "sphere_order.csv")
    rows = read_rows(path, ("model", "reference"))
    if not a.from_csv:  # the models measured replace their rows; the others' are kept
        models = a.models.split(",")
        rows = [r for r in rows if r["model"] not in models] + measure(a.build, a.ranks, a.quick, models)
        rows.sort(key=lambda r: ([m for m, _ in MODELS].index(r["model"]), r["order"], -r["h"]))
    add_errors(rows)
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=KEYS, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    write_table(rows, a.ranks)
    plot(rows, a.ranks)
    print("wrote bench/results/sphere_order.{csv,md,png}")


if __name__ == "__main__":
    sys.exit(main())
