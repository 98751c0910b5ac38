#!/usr/bin/python3
"""Plot the output of apps/maugis: DIR/maugis.png (Pbar over Dbar with the pull-offs and the
jump-in marked, zoomed on the S-shaped part, and P over u in E R^2) and DIR/maugis_pressure.png (one panel per contact radius).

Usage: /usr/bin/python3 scripts/plot_maugis.py DIR
"""
import csv
import json
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {key: [float(r[key]) for r in rows] for key in rows[0]}


def mark(ax, state, x, y, style, label):
    ax.plot(state[x], state[y], style, ms=7, label=label)


def plot_curve(ax_bar, ax_dim, curve, summary):
    ax_bar.plot(curve["Dbar"], curve["Pbar"], "k-", lw=1.2, label=f"Maugis, $\\lambda$ = {summary['lambda']:g}")
    ax_dim.plot(curve["u_over_R"], curve["P_over_ER2"], "k-", lw=1.2, label="Maugis")
    marks = [
        (summary["load_control_pulloff"]["state"], "rv", "pull-off, load control"),
        (summary["displacement_control_pulloff"]["state"], "bs", "pull-off, displacement control"),
        (summary["contact_edge"], "ko", "contact edge (A $\\to$ 0)"),
    ]
    jump = summary["jump_in"]
    if jump["where"] != "none":
        marks.append((jump["to"], "g^", f"jump-in landing ({jump['where']})"))
        for ax, x, y in ((ax_bar, "Dbar", "Pbar"), (ax_dim, "u_over_R", "P_over_ER2")):
            ax.annotate("", xy=(jump["to"][x], jump["to"][y]), xytext=(jump["from"][x], jump["from"][y]),
                        arrowprops=dict(arrowstyle="->", color="g", ls="--"))
    for state, style, label in marks:
        mark(ax_bar, state, "Dbar", "Pbar", style, label)
        mark(ax_dim, state, "u_over_R", "P_over_ER2", style, None)
    for level, name in ((-1.5, "JKR"), (-2.0, "DMT")):
        ax_bar.axhline(level, color="0.6", ls=":", lw=0.8)
        ax_bar.text(ax_bar.get_xlim()[1], level, " " + name, va="center", fontsize=8, color="0.4")
    ax_bar.set_xlabel(r"$\bar\Delta = \delta / (\pi^2 w^2 R / K^2)^{1/3}$")
    ax_bar.set_ylabel(r"$\bar P = P / (\pi w R)$")
    ax_bar.legend(fontsize=8)
    ax_dim.set_xlabel(r"$u/R$ ($u = \delta - 15^{-1/6} r_0$, CGC approach)")
    ax_dim.set_ylabel(r"$P / (E R^2)$")
    ax_dim.set_title(f"R = {summary['R']:g} r0, $\\Delta\\gamma$ = {summary['dgamma']:.4g}, "
                     f"$\\sigma_0$ = {summary['sigma0']:.4g} (law: {summary['sigma0_law']:.4g})", fontsize=9)
    for ax in (ax_bar, ax_dim):
        ax.grid(alpha=0.3)


def zoom(ax, curve, summary):
    """The S-shaped part: from the contact edge to where the load is back at zero."""
    ax.plot(curve["Dbar"], curve["Pbar"], "k-", lw=1.2)
    edge = summary["contact_edge"]
    for state, style in ((summary["load_control_pulloff"]["state"], "rv"),
                         (summary["displacement_control_pulloff"]["state"], "bs"), (edge, "ko")):
        mark(ax, state, "Dbar", "Pbar", style, None)
    jump = summary["jump_in"]
    if jump["where"] != "none":
        mark(ax, jump["to"], "Dbar", "Pbar", "g^", None)
        ax.annotate("", xy=(jump["to"]["Dbar"], jump["to"]["Pbar"]), xytext=(jump["from"]["Dbar"], jump["from"]["Pbar"]),
                    arrowprops=dict(arrowstyle="->", color="g", ls="--"))
    ax.set_xlim(min(curve["Dbar"]) - 0.1, 0.6)
    ax.set_ylim(-2.05, 0.6)
    ax.axhline(0, color="0.6", lw=0.6)
    ax.set_xlabel(r"$\bar\Delta$")
    ax.set_ylabel(r"$\bar P$")
    ax.set_title("unstable parts and jumps", fontsize=9)
    ax.grid(alpha=0.3)


def plot_pressures(fig, pressure):
    radii = sorted(set(pressure["a_over_R"]))
    axes = fig.subplots(1, len(radii), squeeze=False)[0]
    for ax, a in zip(axes, radii):
        idx = [i for i, v in enumerate(pressure["a_over_R"]) if v == a]
        r = [pressure["r_over_R"][i] for i in idx]
        p = [pressure["p_over_E"][i] for i in idx]
        c, rs = pressure["c_over_R"][idx[0]], pressure["rs_over_R"][idx[0]]
        ax.plot(r, p, "k-", lw=1.2)
        ax.axhline(0, color="0.6", lw=0.6)
        for x, style, label in ((a, "b--", "a"), (c, "r--", "c"), (rs, "g:", "$r_s$")):
            ax.axvline(x, color=style[0], ls=style[1:], lw=0.8, label=f"{label} = {x:.3f} R")
        ax.set_title(f"a = {a:.3f} R,  P = {pressure['P_over_ER2'][idx[0]]:.3e} E R$^2$", fontsize=9)
        ax.set_xlabel("r / R")
        ax.legend(fontsize=7)
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("p / E (compressive > 0)")


def main():
    if len(sys.argv) != 2:
        sys.exit(__doc__)
    out = Path(sys.argv[1])
    summary = json.loads((out / "summary.json").read_text())
    fig, (ax_bar, ax_zoom, ax_dim) = plt.subplots(1, 3, figsize=(17, 5))
    curve = read_csv(out / "maugis.csv")
    plot_curve(ax_bar, ax_dim, curve, summary)
    zoom(ax_zoom, curve, summary)
    fig.tight_layout()
    fig.savefig(out / "maugis.png", dpi=130)
    fig = plt.figure(figsize=(16, 4))
    plot_pressures(fig, read_csv(out / "pressure.csv"))
    fig.tight_layout()
    fig.savefig(out / "maugis_pressure.png", dpi=130)
    print(f"plot_maugis: wrote {out / 'maugis.png'} and {out / 'maugis_pressure.png'}")


if __name__ == "__main__":
    main()
