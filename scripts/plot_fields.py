#!/usr/bin/python3
"""Plot a field of an .h5 file written by cgc::write_xdmf on the 2D (axisymmetric r-z) mesh of each
state as stored (deformed if the writer stored current positions): one panel per state, one shared
colour scale and colour bar, equal aspect.

Usage: /usr/bin/python3 scripts/plot_fields.py FILE.h5 FIELD OUT.png [--component C]
           [--states 0,4,9] [--xlim R0 R1] [--ylim Z0 Z1] [--vmin V] [--vmax V] [--label NAME]
           [--warp POINTFIELD [--scale S]] [--edges] [--cmap NAME]

FIELD is a dataset under /state_i/cell, else under /state_i/point (then averaged over each cell's
nodes). C is a component index or a name on the axes r, z, t (theta), in the order of the stored
geometry (r, z, 0): 'zz' is component 4 of a 9-component tensor (3 of a Tensor6 xx xy xz yy yz zz),
'z' is component 1 of a vector. Panel titles read "NAME = value" with the state's time attribute.
"""
import argparse
import math
import re
import sys

import h5py
import numpy as np

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.collections import PolyCollection  # noqa: E402
from matplotlib.colors import Normalize  # noqa: E402

AXES = "rzt"
TENSOR6 = [(0, 0), (0, 1), (0, 2), (1, 1), (1, 2), (2, 2)]


def fail(message):
    sys.exit(f"plot_fields.py: {message}")


def component_index(spec, ncomp):
    """Index into the stored components, or None for a scalar field."""
    if ncomp == 1:
        if spec not in (None, "0"):
            fail(f"the field is scalar, --component {spec} does not apply")
        return None
    if spec is None:
        fail(f"the field has {ncomp} components: choose one with --component")
    if spec.isdigit():
        index = int(spec)
    elif not set(spec) <= set(AXES):
        fail(f"--component {spec}: use an index or letters from '{AXES}'")
    elif len(spec) == 1 and ncomp == 3:
        index = AXES.index(spec)
    elif len(spec) == 2 and ncomp == 9:
        index = 3 * AXES.index(spec[0]) + AXES.index(spec[1])
    elif len(spec) == 2 and ncomp == 6:
        pair = tuple(sorted(AXES.index(c) for c in spec))
        index = TENSOR6.index(pair)
    else:
        fail(f"--component {spec} does not name one of {ncomp} components")
    if index >= ncomp:
        fail(f"--component {spec}: index {index} out of range for {ncomp} components")
    return index


def state_names(h5):
    names = [n for n in h5 if re.fullmatch(r"state_\d+", n)]
    return sorted(names, key=lambda n: int(n.split("_")[1]))


def read_state(group, args):
    """Quad corner coordinates (ncells, 4, 2), the chosen cell values and the state's time."""
    if int(group.attrs["dim"]) != 2:
        fail(f"{group.name} is a {int(group.attrs['dim'])}D mesh; this script plots 2D (r, z) meshes")
    xy = group["geometry"][:, :2]
    cells = group["topology"][...].astype(int)
    if args.warp:
        if args.warp not in group["point"]:
            fail(f"no point field {args.warp} in {group.name}")
        xy = xy + args.scale * group["point"][args.warp][:, :2]
    if args.field in group["cell"]:
        data = group["cell"][args.field][...]
    elif args.field in group["point"]:
        data = group["point"][args.field][...][cells].mean(axis=1)
    else:
        available = sorted(set(group["cell"]) | set(group["point"]))
        fail(f"no field {args.field} in {group.name}; it has {', '.join(available)}")
    index = component_index(args.component, 1 if data.ndim == 1 else data.shape[1])
    values = data if index is None else data[:, index]
    return xy[cells], values, float(group.attrs["time"])


def panel(ax, polygons, values, time, norm, args):
    edge = dict(edgecolors="k", linewidths=0.2) if args.edges else dict(edgecolors="face", linewidths=0.1)
    collection = PolyCollection(polygons, array=values, cmap=args.cmap, norm=norm, **edge)
    ax.add_collection(collection)
    ax.autoscale_view()
    ax.set_aspect("equal")
    if args.xlim:
        ax.set_xlim(*args.xlim)
    if args.ylim:
        ax.set_ylim(*args.ylim)
    ax.set_title(f"{args.label} = {time:.6g}", fontsize=9)
    ax.set_xlabel("r")
    ax.set_ylabel("z")
    return collection


def parse_args():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("h5")
    p.add_argument("field")
    p.add_argument("png")
    p.add_argument("--component", help="index, or axis letters from r z t (e.g. zz, rz, t)")
    p.add_argument("--states", help="comma-separated state indices (default: all)")
    p.add_argument("--xlim", type=float, nargs=2, metavar=("R0", "R1"))
    p.add_argument("--ylim", type=float, nargs=2, metavar=("Z0", "Z1"))
    p.add_argument("--vmin", type=float)
    p.add_argument("--vmax", type=float)
    p.add_argument("--label", default="t", help="name of the state value in panel titles")
    p.add_argument("--warp", help="point field added to the stored geometry (its r, z components)")
    p.add_argument("--scale", type=float, default=1.0, help="factor on the --warp field")
    p.add_argument("--edges", action="store_true", help="draw cell edges")
    p.add_argument("--cmap", default="viridis")
    return p.parse_args()


def main():
    args = parse_args()
    with h5py.File(args.h5, "r") as h5:
        names = state_names(h5)
        if args.states:
            chosen = [int(s) for s in args.states.split(",")]
            missing = [i for i in chosen if f"state_{i}" not in names]
            if missing:
                fail(f"{args.h5} has states 0..{len(names) - 1}, not {missing}")
            names = [f"state_{i}" for i in chosen]
        if not names:
            fail(f"{args.h5} holds no state_i groups")
        states = [read_state(h5[n], args) for n in names]
    values = np.concatenate([v for _, v, _ in states])
    norm = Normalize(args.vmin if args.vmin is not None else values.min(),
                     args.vmax if args.vmax is not None else values.max())
    ncols = min(len(states), 3)
    nrows = math.ceil(len(states) / ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(4.2 * ncols + 1.0, 3.6 * nrows), squeeze=False,
                             layout="constrained")
    for ax, (polygons, v, time) in zip(axes.flat, states):
        collection = panel(ax, polygons, v, time, norm, args)
    for ax in axes.flat[len(states):]:
        ax.set_visible(False)
    component = f"[{args.component}]" if args.component is not None else ""
    fig.colorbar(collection, ax=axes.ravel().tolist(), label=f"{args.field}{component}")
    fig.savefig(args.png, dpi=150)
    print(f"wrote {args.png}")


if __name__ == "__main__":
    main()
