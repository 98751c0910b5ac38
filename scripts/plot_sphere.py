#!/usr/bin/python3
"""Plot the output of apps/sphere beside Maugis-Dugdale.

Writes into DIR (or --out DIR2):
  curve.png     P/(E R0^2) over u/R0: the CGC path (stable solid, unstable under displacement
                control dashed), Maugis' curve, the displacement-control jumps and the
                load-control pull-offs; second panel zoomed on the S-shaped part.
  pressure.png  p/E over r/R0 at the recorded states, CGC beside Maugis.

Usage: /usr/bin/python3 scripts/plot_sphere.py DIR [--out DIR2]
"""
import argparse
import csv
import json
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

COLOUR = {"approach": "tab:blue", "retract": "tab:red"}
ZOOM_U = (-0.06, 0.0)


def read_rows(path, numeric):
    """The rows of a CSV file as dicts, the columns named in numeric as floats; [] when it is
    missing. Rows that do not parse (a run killed while writing its last line) are left out."""
    if not path.is_file():
        return []
    rows = []
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            try:
                rows.append({**row, **{k: float(row[k]) for k in numeric}})
            except (KeyError, TypeError, ValueError):
                continue
    return rows


def column(rows, key):
    return np.array([r[key] for r in rows])


def get(tree, *keys):
    """tree[k1][k2]...; None where a key is missing or the value is null or not finite."""
    for k in keys:
        if not isinstance(tree, dict) or tree.get(k) is None:
            return None
        tree = tree[k]
    if isinstance(tree, (int, float)) and not math.isfinite(tree):
        return None
    return tree


def fmt(x, spec=".3e"):
    return "n/a" if x is None else format(x, spec)


def runs(mask):
    """(start, stop) index ranges of equal consecutive values of mask; stop is exclusive."""
    edges = [0] + [k for k in range(1, len(mask)) if mask[k] != mask[k - 1]] + [len(mask)]
    return list(zip(edges[:-1], edges[1:]))


# ---------------------------------------------------------------- data


def load_curve(directory):
    rows = read_rows(directory / "curve.csv", ("u_over_R0", "P_over_ER02"))
    rows = [r for r in rows if r.get("branch")]
    if not rows:
        return None
    return {
        "u": column(rows, "u_over_R0"),
        "P": column(rows, "P_over_ER02"),
        "retract": np.array([r["branch"].startswith("retract") for r in rows]),
        "stable": np.array([not r["branch"].endswith("unstable") for r in rows]),
    }


def load_maugis(directory):
    rows = read_rows(directory / "maugis.csv", ("u_over_R0", "P_over_ER02", "a_over_R0"))
    if len(rows) < 2:
        return None
    u, a = column(rows, "u_over_R0"), column(rows, "a_over_R0")
    # Stable under displacement control where u grows with a along the ordered rows; a state's
    # stability is that of the segment leaving it (the last row takes its predecessor's).
    du, da = np.diff(u), np.diff(a)
    seg_stable = np.where(da != 0, du * np.sign(da) >= 0, True)
    stable = np.append(seg_stable, seg_stable[-1])
    return {"u": u, "P": column(rows, "P_over_ER02"), "a": a, "stable": stable}


def find_jumps(curve):
    """The displacement-control jumps as the app defines them (src/path.cpp find_jumps): from the
    last stable state before an unstable one in the same direction of travel, to the first stable
    segment further along the path that crosses the same u (None if the run stopped before)."""
    u, P, st, rt = curve["u"], curve["P"], curve["stable"], curve["retract"]
    jumps = []
    for k in range(1, len(u)):
        if not (st[k - 1] and not st[k] and rt[k - 1] == rt[k]):
            continue
        j = {"kind": "pull-off" if rt[k] else "jump-in", "u": u[k - 1], "P_from": P[k - 1], "P_to": None}
        for m in range(k + 1, len(u)):
            if st[m - 1] and st[m] and u[m] != u[m - 1] and (u[m - 1] - j["u"]) * (u[m] - j["u"]) <= 0:
                t = (j["u"] - u[m - 1]) / (u[m] - u[m - 1])
                j["P_to"] = P[m - 1] + t * (P[m] - P[m - 1])
                break
        jumps.append(j)
    return jumps


def maugis_limit_points(maugis):
    """Interior rows where Maugis' stability under displacement control changes."""
    st = maugis["stable"]
    return [k for k in range(1, len(st)) if st[k] != st[k - 1]]


# ---------------------------------------------------------------- curve.png


def draw_cgc(ax, curve):
    labelled = set()
    for i, j in runs(list(zip(curve["retract"], curve["stable"]))):
        retract, stable = curve["retract"][i], curve["stable"][i]
        name = "retract" if retract else "approach"
        key = (name, stable)
        label = None if key in labelled else f"CGC {name}" + ("" if stable else ", unstable")
        labelled.add(key)
        stop = min(j + 1, len(curve["u"]))  # join to the next run's first state
        # Retraction retraces the approach closely: the approach is drawn wide and pale below it.
        width, alpha = (1.3, 1.0) if retract else (3.2, 0.45)
        ax.plot(curve["u"][i:stop], curve["P"][i:stop], color=COLOUR[name], ls="-" if stable else "--",
                lw=width, alpha=alpha, label=label)


def draw_maugis(ax, maugis, lam):
    labelled = set()
    name = "Maugis-Dugdale" + ("" if lam is None else f", $\\lambda$ = {lam:g}")
    for i, j in runs(list(maugis["stable"])):
        stable = bool(maugis["stable"][i])
        label = None if stable in labelled else name + ("" if stable else ", unstable")
        labelled.add(stable)
        stop = min(j + 1, len(maugis["u"]))
        ax.plot(maugis["u"][i:stop], maugis["P"][i:stop], color="k", lw=0.8, ls="-" if stable else "--",
                label=label)


def draw_jumps(ax, jumps, labels):
    for j in jumps:
        colour = COLOUR["retract" if j["kind"] == "pull-off" else "approach"]
        marker = "s" if j["kind"] == "pull-off" else "^"
        if j["P_to"] is None:
            label = f"DC {j['kind']} limit point, u/R0 = {j['u']:.4f} (no landing: run stopped)"
        else:
            label = (f"DC {j['kind']}: u/R0 = {j['u']:.4f}, "
                     f"P/(E R0$^2$) {j['P_from']:.2e} $\\to$ {j['P_to']:.2e}")
            ax.annotate("", xy=(j["u"], j["P_to"]), xytext=(j["u"], j["P_from"]),
                        arrowprops=dict(arrowstyle="-|>", color=colour, lw=1.3, mutation_scale=14))
            if not labels:  # name the arrow beside it, away from the S-curve's unstable part
                side, t = (-1, 0.75) if j["kind"] == "pull-off" else (1, 0.4)
                ax.annotate(j["kind"], xy=(j["u"], (1 - t) * j["P_from"] + t * j["P_to"]), xytext=(5 * side, 0),
                            textcoords="offset points", ha="left" if side > 0 else "right", va="center",
                            color=colour, fontsize=9)
        ax.plot(j["u"], j["P_from"], marker, color=colour, mfc="white", mew=1.5, ms=7,
                label=label if labels else None)


def draw_pulloffs(ax, curve, maugis, labels):
    if curve is not None:
        k = int(np.argmin(curve["P"]))
        # A minimum at the path's last state is where the run stopped, not a pull-off.
        name = "CGC LC pull-off" if k < len(curve["P"]) - 1 else "CGC lowest P (run stopped there)"
        ax.plot(curve["u"][k], curve["P"][k], "v", color="tab:purple", ms=8,
                label=f"{name}, P/(E R0$^2$) = {curve['P'][k]:.3e}" if labels else None)
    if maugis is not None:
        k = int(np.argmin(maugis["P"]))
        ax.plot(maugis["u"][k], maugis["P"][k], "v", color="k", mfc="white", mew=1.3, ms=8,
                label=f"Maugis LC pull-off, P/(E R0$^2$) = {maugis['P'][k]:.3e}" if labels else None)
        limits = maugis_limit_points(maugis)
        for k in limits:
            ax.plot(maugis["u"][k], maugis["P"][k], "o", color="k", mfc="white", ms=5,
                    label=(f"Maugis DC limit point: u/R0 = {maugis['u'][k]:.4f}, "
                           f"P/(E R0$^2$) = {maugis['P'][k]:.2e}") if labels else None)
        if maugis["a"][0] == 0:
            ax.plot(maugis["u"][0], maugis["P"][0], "D", color="k", mfc="white", ms=5,
                    label=f"Maugis a $\\to$ 0 end (its jump-in), u/R0 = {maugis['u'][0]:.4f}" if labels else None)


def set_window(ax, window, curve, maugis):
    """u limits window, P limits fitted to what of both curves lies inside."""
    ax.set_xlim(*window)
    inside = [s["P"][(s["u"] >= window[0]) & (s["u"] <= window[1])] for s in (curve, maugis) if s is not None]
    inside = np.concatenate(inside) if inside else np.array([])
    if inside.size:
        lo, hi = inside.min(), inside.max()
        pad = 0.06 * (hi - lo) if hi > lo else 1e-4
        ax.set_ylim(lo - pad, hi + pad)


def full_window(curve, maugis):
    """The CGC path's u range and the zoom's (Maugis' curve goes further than the path), padded."""
    u = curve["u"] if curve is not None else maugis["u"]
    lo, hi = min(u.min(), ZOOM_U[0]), max(u.max(), ZOOM_U[1])
    pad = 0.04 * (hi - lo) if hi > lo else 0.01
    return lo - pad, hi + pad


def legend(fig, ax):
    """Below both panels, clear of the curves: the curves first (Maugis, then CGC; each stable
    before unstable), then the marked points."""
    handles, labels = ax.get_legend_handles_labels()

    def rank(label):
        if label.startswith("Maugis-Dugdale"):
            return 0, label
        if label.startswith(("CGC approach", "CGC retract")):
            return 1, label
        return 2, ""

    order = sorted(range(len(labels)), key=lambda i: rank(labels[i]))
    ncol = 3
    fig.legend([handles[i] for i in order], [labels[i] for i in order], fontsize=8, loc="lower center",
               ncol=ncol, frameon=False)
    return -(-len(order) // ncol)


def plot_curve(curve, maugis, summary, path):
    fig, (ax, az) = plt.subplots(1, 2, figsize=(15, 7.4), gridspec_kw={"width_ratios": [1.15, 1]})
    jumps = find_jumps(curve) if curve is not None else []
    for axis, labels in ((ax, True), (az, False)):
        if maugis is not None:
            draw_maugis(axis, maugis, get(summary, "lambda"))
        if curve is not None:
            draw_cgc(axis, curve)
        draw_jumps(axis, jumps, labels)
        draw_pulloffs(axis, curve, maugis, labels)
        axis.axhline(0, color="0.6", lw=0.6)
        axis.set_xlabel(r"$u / R_0$  (approach; $u = \delta - 15^{-1/6} r_0$ for Maugis)")
        axis.set_ylabel(r"$P / (E R_0^2)$  (compressive > 0)")
        axis.grid(alpha=0.3)
    set_window(ax, full_window(curve, maugis), curve, maugis)
    set_window(az, ZOOM_U, curve, maugis)
    ax.axvspan(*ZOOM_U, color="0.5", alpha=0.08, lw=0)
    legend_rows = legend(fig, ax)
    cost = ", ".join(f"{fmt(get(summary, key), spec)} {name}" for key, name, spec in (
        ("steps", "states", ".0f"), ("newton_iterations", "Newton iterations", ".0f"),
        ("wall_seconds", "s wall", ".1f"), ("dofs", "dofs", ".0f"), ("ranks", "rank(s)", ".0f"))
        if isinstance(get(summary, key), (int, float)))
    title = "equilibrium path; DC = displacement control, LC = load control"
    ax.set_title(title + (f"\n({cost})" if cost else ""), fontsize=10)
    az.set_title(f"zoom: S-shaped part, {ZOOM_U[0]:g} $\\leq u/R_0 \\leq$ {ZOOM_U[1]:g}", fontsize=10)
    completed = get(summary, "completed")
    top = 1.0
    if completed is not None and completed != "yes":
        fig.suptitle(f"run incomplete: {str(completed).removeprefix('no: ')}", color="tab:red", fontsize=10)
        top = 0.95
    fig.tight_layout(rect=(0, 0.03 * legend_rows + 0.01, 1, top))
    fig.savefig(path, dpi=130)
    plt.close(fig)
    return jumps


# ---------------------------------------------------------------- pressure.png


def load_states(directory):
    """{label: (r, p_cgc, p_maugis)} sorted by r, in the order the labels first appear."""
    states = {}
    for row in read_rows(directory / "states.csv", ("r_over_R0", "p_over_E", "p_maugis_over_E")):
        states.setdefault(row["state"], []).append((row["r_over_R0"], row["p_over_E"], row["p_maugis_over_E"]))
    return {k: np.array(sorted(v)).T for k, v in states.items()}


def label_radius(label):
    """Maugis' a/R0 of a state label, None if the label is not a number."""
    try:
        return float(label)
    except ValueError:
        return None


def radius_range(a, r, p_maugis):
    """Up to 1.3 times Maugis' a, or past the end of its cohesive zone (c, the last r where its
    pressure is nonzero) where that lies further out; 0.5 R0 when a is unknown."""
    if a is None:
        return min(0.5, r.max())
    nonzero = r[p_maugis != 0]
    c = nonzero.max() if nonzero.size else 0.0
    return min(max(1.3 * a, 1.15 * c), r.max())


def state_title(label, a, record):
    head = f"Maugis a/R$_0$ = {a:.3f}" if a is not None else f"state {label}"
    cgc = (f"CGC: P/(E R$_0^2$) = {fmt(get(record, 'P_over_ER02'))}, "
           f"a/R$_0$ = {fmt(get(record, 'a_over_R0'), '.4f')}")
    mau = (f"Maugis: P/(E R$_0^2$) = {fmt(get(record, 'maugis_P_over_ER02'))}, "
           f"$r_s$/R$_0$ = {fmt(get(record, 'maugis_rs_over_R0'), '.4f')}")
    return f"{head}\n{cgc}\n{mau}"


def plot_pressures(states, summary, path):
    n = len(states)
    shape = (1, n) if n <= 2 else ((n + 1) // 2, 2)
    fig, axes = plt.subplots(*shape, figsize=(6.4 * shape[1], 4.6 * shape[0]), squeeze=False)
    axes = axes.ravel()
    for ax, (label, (r, p, pm)) in zip(axes, states.items()):
        record = get(summary, "states", f"a={label}")
        a_maugis = label_radius(label)
        r_max = radius_range(a_maugis, r, pm)
        keep = r <= r_max * 1.001
        ax.plot(r[keep], p[keep], color="tab:blue", lw=1.6, label="CGC")
        ax.plot(r[keep], pm[keep], "k--", lw=1.1, label="Maugis-Dugdale")
        ax.axhline(0, color="0.5", lw=0.7)
        for x, style, name in ((get(record, "a_over_R0"), ("tab:blue", ":"), "CGC contact radius"),
                               (get(record, "maugis_rs_over_R0"), ("k", ":"), "Maugis $r_s$"),
                               (a_maugis, ("0.5", "-."), "Maugis a")):
            if x is not None and 0 < x <= r_max:
                ax.axvline(x, color=style[0], ls=style[1], lw=0.9, label=f"{name} = {x:.4f} R$_0$")
        ax.set_xlim(0, r_max)
        ax.set_xlabel(r"$r / R_0$")
        ax.set_ylabel(r"$p / E$  (compressive > 0)")
        ax.set_title(state_title(label, a_maugis, record), fontsize=9)
        ax.legend(fontsize=7.5, loc="best")
        ax.grid(alpha=0.3)
    for ax in axes[n:]:
        ax.set_visible(False)
    fig.tight_layout()
    fig.savefig(path, dpi=130)
    plt.close(fig)


# ---------------------------------------------------------------- main


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("dir", type=Path, help="output directory of apps/sphere")
    parser.add_argument("--out", type=Path, default=None, help="where to write the figures (default DIR)")
    args = parser.parse_args()
    out = args.out or args.dir
    out.mkdir(parents=True, exist_ok=True)
    summary_path = args.dir / "summary.json"
    try:
        summary = json.loads(summary_path.read_text())
    except (OSError, ValueError):
        print(f"plot_sphere: {summary_path} is missing or not JSON, plotting without it")
        summary = {}

    curve, maugis = load_curve(args.dir), load_maugis(args.dir)
    if curve is None and maugis is None:
        print(f"plot_sphere: {args.dir / 'curve.csv'} and maugis.csv are missing or have no rows, "
              "curve.png not written")
    else:
        jumps = plot_curve(curve, maugis, summary, out / "curve.png")
        n = 0 if curve is None else len(curve["u"])
        found = ", ".join(f"{j['kind']} at u/R0 = {j['u']:.4f}" for j in jumps) or "no jumps"
        print(f"plot_sphere: wrote {out / 'curve.png'} ({n} CGC states; {found})")

    states = load_states(args.dir)
    if not states:
        print(f"plot_sphere: {args.dir / 'states.csv'} is missing or has no rows, pressure.png not written")
    else:
        plot_pressures(states, summary, out / "pressure.png")
        print(f"plot_sphere: wrote {out / 'pressure.png'} (states a/R0 = {', '.join(states)})")


if __name__ == "__main__":
    main()
