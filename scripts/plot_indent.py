#!/usr/bin/python3
"""Figures of the indent scene from the apps/indent result directories.

  plot_indent.py curves OUT.png DIR:LABEL [DIR:LABEL ...] [--xlim U0 U1] [--ylim P0 P1] [--title T]
      P(u) of each run (curve.csv), loading and unloading; unstable parts of the traced path
      dashed, jumps (-path jump) dotted, the least forces located between states (minima.csv,
      where the run wrote one) as crosses. --xlim/--ylim give an enlargement (e.g. around contact onset).
  plot_indent.py film FIELDS.h5 OUT.png [--field sigma_r] [--vmax V] [--extent X] [--title T]
      The deformed film under the indenter coloured by a cell field: the cut through the
      symmetry plane y = 0 (left) and the surface seen from above (right); lengths in R0. The
      field is averaged over the cells around each node (Q1P0's pressure checkerboard removed);
      --raw shows the cell values as written.

Units: u and lengths in R0, P in E R0^2, stresses in E (what the app writes).
"""
import argparse
import csv
import os
import sys

import h5py
import numpy as np

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402
from matplotlib.colors import TwoSlopeNorm  # noqa: E402


def fail(message):
    sys.exit(f"plot_indent.py: {message}")


def read_curve(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        fail(f"{path} has no states")
    u = np.array([float(r["u_over_R0"]) for r in rows])
    P = np.array([float(r["P_over_ER02"]) for r in rows])
    unstable = np.array(["unstable" in r["branch"] for r in rows])
    landed = np.array([r["branch"].endswith("-jump") for r in rows])
    return u, P, unstable, landed


def curves(args):
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    shown = []  # P within the enlargement's u range, for its P range
    for i, spec in enumerate(args.runs):
        d, _, label = spec.partition(":")
        u, P, unstable, landed = read_curve(os.path.join(d, "curve.csv"))
        if args.xlim:
            shown.extend(P[(u >= args.xlim[0]) & (u <= args.xlim[1])])
        colour = f"C{i}"
        # Solid where the state is stable under displacement control, dashed where not, dotted
        # (thin) for a jump of the experiment (-path jump) to the state it landed on.
        for k in range(1, len(u)):
            ax.plot(u[k - 1:k + 1], P[k - 1:k + 1], color=colour, lw=0.7 if landed[k] else 1.3,
                    ls=":" if landed[k] else "--" if unstable[k] else "-", label=(label or d) if k == 1 else None)
        minima = os.path.join(d, "minima.csv")
        if os.path.exists(minima) and os.path.getsize(minima) > 0:
            with open(minima) as f:
                rows = list(csv.DictReader(f))
            if rows:
                ax.plot([float(r["u_over_R0"]) for r in rows], [float(r["P_over_ER02"]) for r in rows], "x",
                        color=colour, ms=7)
    ax.axhline(0, color="0.6", lw=0.6)
    ax.axvline(0.06, color="0.6", lw=0.6, ls=":")  # the tip meets the undeformed film at u = g0
    if args.xlim:
        ax.set_xlim(*args.xlim)
    if args.ylim:
        ax.set_ylim(*args.ylim)
    elif shown:
        lo, hi = min(shown), max(shown)
        pad = 0.08 * (hi - lo or 1.0)
        ax.set_ylim(lo - pad, hi + pad)
    ax.set_xlabel("indenter travel u / R0")
    ax.set_ylabel("P / (E R0^2)  (whole indenter)")
    ax.set_title(args.title or "Vickers indentation of the film")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out, dpi=150)
    print("wrote", args.out)


def patch_average(cells, value, n_nodes):
    """The cell field averaged onto the nodes (mean of the cells around each node).

    Q1P0's cell-wise pressure carries a checkerboard mode (it has no inf-sup stability) that
    alternates between neighbouring cells; the mean over the cells around a node removes it, as
    a 2 x 2 x 2 patch average would. The faces are then coloured by the mean of their nodes.
    """
    total = np.zeros(n_nodes)
    count = np.zeros(n_nodes)
    for nodes, v in zip(cells, value):
        total[nodes] += v
        count[nodes] += 1
    return total / np.maximum(count, 1)


def film(args):
    with h5py.File(args.fields, "r") as f:
        states = sorted((k for k in f if k.startswith("state_")), key=lambda k: int(k.split("_")[1]))
        if not states:
            fail(f"{args.fields} has no states")
        s = f[states[-1]]
        if int(s.attrs.get("dim", 3)) != 3:
            fail("film plots need the 3D indent fields")
        x = s["geometry"][()]
        disp = s["point/displacement"][()]
        cells = s["topology"][()]
        if args.field not in s["cell"]:
            fail(f"no cell field {args.field} (have {', '.join(s['cell'])})")
        value = s["cell/" + args.field][()]
        u = float(s.attrs.get("time", float("nan")))
    if not args.raw:
        value = patch_average(cells, value, len(x))
    X = x - disp  # reference positions
    R0 = args.gamma_l
    x, X = x / R0, X / R0
    tol = 1e-9 * np.abs(X).max()

    def polygons(select, axes):
        polys, vals = [], []
        for c, nodes in enumerate(cells):
            on = [n for n in nodes if select(X[n])]
            if len(on) != 4:
                continue
            p = x[on][:, axes]
            centre = p.mean(axis=0)
            order = np.argsort(np.arctan2(p[:, 1] - centre[1], p[:, 0] - centre[0]))
            polys.append(p[order])
            vals.append(value[c] if args.raw else value[on].mean())
        return polys, np.array(vals)

    cut, vcut = polygons(lambda p: abs(p[1]) < tol, [0, 2])
    top, vtop = polygons(lambda p: abs(p[2]) < tol, [0, 1])
    vmax = args.vmax or np.percentile(np.abs(np.concatenate([vcut, vtop])), 99)
    norm = TwoSlopeNorm(vmin=-vmax, vcenter=0.0, vmax=vmax)
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), gridspec_kw={"width_ratios": [1.6, 1]})
    for ax, polys, vals, xlabel, ylabel in ((axes[0], cut, vcut, "x / R0", "z / R0"),
                                            (axes[1], top, vtop, "x / R0", "y / R0")):
        pc = PolyCollection(polys, array=vals, cmap="RdBu_r", norm=norm, edgecolors="face", linewidths=0.2)
        ax.add_collection(pc)
        ax.set_xlim(0, args.extent)
        ax.set_aspect("equal")
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
    axes[0].set_ylim(-1.0, 0.15)
    axes[1].set_ylim(0, args.extent)
    axes[0].set_title("cut y = 0 (deformed)")
    axes[1].set_title("surface from above (deformed)")
    fig.colorbar(pc, ax=axes, label=f"{args.field} / E", shrink=0.85)
    fig.suptitle(args.title or f"{args.field} at u = {u:.3f} R0")  # the state time is u / R0
    fig.savefig(args.out, dpi=150)
    print("wrote", args.out)


def main():
    ap = argparse.ArgumentParser()
    sub = ap.add_subparsers(dest="mode", required=True)
    c = sub.add_parser("curves")
    c.add_argument("out")
    c.add_argument("runs", nargs="+", help="DIR:LABEL")
    c.add_argument("--xlim", nargs=2, type=float)
    c.add_argument("--ylim", nargs=2, type=float)
    c.add_argument("--title")
    m = sub.add_parser("film")
    m.add_argument("fields")
    m.add_argument("out")
    m.add_argument("--field", default="sigma_r")
    m.add_argument("--vmax", type=float)
    m.add_argument("--extent", type=float, default=2.0, help="lateral extent shown, R0")
    m.add_argument("--gamma_l", type=float, default=25.0, help="R0 / r0 of the run (the fields are in r0)")
    m.add_argument("--raw", action="store_true",
                   help="colour by the cell values as written (default: averaged over the cells around each node)")
    m.add_argument("--title")
    args = ap.parse_args()
    curves(args) if args.mode == "curves" else film(args)


if __name__ == "__main__":
    main()
