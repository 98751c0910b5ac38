#!/usr/bin/python3
"""Mesh and quadrature refinement of the sphere scene: error and cost of each run.

Runs apps/sphere (data/sphere.yaml, the default run, with the mesh size h and the contact
quadrature changed) for every (model, h, quadrature) in the study, reads each
summary.json and writes bench/results/sphere_refinement.csv, a Markdown table
(bench/results/sphere_refinement.md) and the speed-versus-error plot
(bench/results/sphere_speed_vs_error.png). Errors are taken against the finest run of the same
model and kinematics (the reference is named in the table), so they measure discretisation only.

Usage: bench/sphere_refinement.py [--build build] [--ranks 2] [--quick]
"""
import argparse
import csv
import json
import os
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def run(build, ranks, out, opts):
    # The graded meshes its results were measured on; the refined meshes (the default since) are
    # compared with them in docs/validation.md, "The refined sphere meshes".
    cmd = [os.path.join(build, "apps", "sphere"), "-options_file", os.path.join(ROOT, "data", "sphere.yaml"),
           "-output_dir", out, "-fine_depth", "0"] + opts
    if ranks > 1:
        cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "--bind-to", "none", "-n", str(ranks)] + cmd
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    with open(os.path.join(out, "summary.json")) as f:
        return json.load(f)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--ranks", type=int, default=2)
    ap.add_argument("--quick", action="store_true", help="two meshes, one quadrature (a smoke run)")
    ap.add_argument("--from-csv", action="store_true", help="redo the table and plot from the last results")
    args = ap.parse_args()
    hs = [1.0, 0.5] if args.quick else [1.0, 0.5, 0.25]
    quads = [6] if args.quick else [4, 6]
    studies = [("rigid flat", ["-rigid_flat"]), ("two bodies", [])]
    rows = []
    if args.from_csv:
        with open(os.path.join(HERE, "results", "sphere_refinement.csv")) as f:
            for r in csv.DictReader(f):
                rows.append({k: (r[k] if k in ("model", "reference") else float(r[k]) if r[k] else None) for k in r})
        quads = sorted({int(r["quadrature"]) for r in rows})
    for model, mopts in ([] if args.from_csv else studies):
        for h in hs:
            for q in quads:
                if h / q > 0.5:
                    continue
                out = os.path.join("/tmp", "cgc_refine", f"{model.replace(' ', '_')}_h{h}_q{q}")
                s = run(args.build, args.ranks, out, mopts + ["-h", str(h), "-quadrature", str(q)])
                rows.append(dict(model=model, h=h, quadrature=q, dofs=s["dofs"], steps=s["steps"],
                                 newton=s["newton_iterations"], wall=s["wall_seconds"],
                                 P_lc=s["pulloff_P_over_ER02"]["load_control"],
                                 P_dc=s["pulloff_P_over_ER02"]["displacement_control"],
                                 u_in=s["jumpin_u_over_R0"],
                                 maugis_lc=s["maugis"]["pulloff_load_control_P_over_ER02"]))
                print(f"{model:10s} h={h:<6} q={q}: P_lc={rows[-1]['P_lc']:.6e} wall={rows[-1]['wall']:.1f}s",
                      flush=True)
    # Discretisation error: each run against the finest mesh with the same quadrature rule.
    for model, _ in studies:
      for q in quads:
        mine = [r for r in rows if r["model"] == model and r["quadrature"] == q]
        if not mine:
            continue
        ref = min(mine, key=lambda r: r["h"])
        for r in mine:
            r["reference"] = f"h={ref['h']} q={int(ref['quadrature'])}"
            r["err_lc"] = abs(r["P_lc"] - ref["P_lc"]) / abs(ref["P_lc"])
            r["err_dc"] = (abs(r["P_dc"] - ref["P_dc"]) / abs(ref["P_dc"])
                           if r["P_dc"] is not None and ref["P_dc"] is not None else float("nan"))
            if "maugis_lc" in r:
                r["vs_maugis_lc"] = (r["P_lc"] - r["maugis_lc"]) / abs(r["maugis_lc"])
    os.makedirs(os.path.join(HERE, "results"), exist_ok=True)
    keys = ["model", "h", "quadrature", "dofs", "steps", "newton", "wall", "P_lc", "P_dc", "u_in",
            "err_lc", "err_dc", "vs_maugis_lc", "maugis_lc", "reference"]
    for r in rows:
        r.setdefault("maugis_lc", r["P_lc"] / (1 + r["vs_maugis_lc"]) if r.get("vs_maugis_lc", -1) > -1 else None)
    with open(os.path.join(HERE, "results", "sphere_refinement.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys, extrasaction="ignore")
        w.writeheader()
        w.writerows(rows)
    with open(os.path.join(HERE, "results", "sphere_refinement.md"), "w") as f:
        f.write(f"Ranks: {args.ranks}. Errors of the pull-off forces relative to the finest mesh of the same model and "
                "quadrature (0 on that mesh); 'vs Maugis' is (P_c - P_c,Maugis)/|P_c,Maugis| at lambda = 1.3.\n\n")
        f.write("| model | h [r0] | quad | dofs | steps | Newton | wall [s] | P_c load ctrl [E R0^2] | "
                "err vs finest | P_c displ. ctrl | err vs finest | vs Maugis |\n")
        f.write("|---|---|---|---|---|---|---|---|---|---|---|---|\n")
        for r in rows:
            def fmt(x, spec):  # a run that stopped before its pull-off under displacement control has none
                return "-" if x is None or x != x else format(x, spec)
            f.write(f"| {r['model']} | {r['h']} | {int(r['quadrature'])} | {int(r['dofs'])} | {int(r['steps'])} | {int(r['newton'])} | "
                    f"{r['wall']:.1f} | {r['P_lc']:.5e} | {r['err_lc']:.2e} | {fmt(r['P_dc'], '.5e')} | {fmt(r['err_dc'], '.2e')} | "
                    f"{fmt(r['vs_maugis_lc'], '+.3f')} |\n")
    fig, ax = plt.subplots(figsize=(6, 4.5))
    for model, _ in studies:
        for q in quads:
            pts = [r for r in rows if r["model"] == model and r["quadrature"] == q and r["err_lc"] > 0]
            if pts:
                ax.loglog([r["wall"] for r in pts], [r["err_lc"] for r in pts], "o-", label=f"{model}, {q} pts")
                for r in pts:
                    ax.annotate(f"h={r['h']}", (r["wall"], r["err_lc"]), fontsize=7)
    ax.set_xlabel(f"wall time [s] ({args.ranks} ranks)")
    ax.set_ylabel("pull-off force: relative error vs finest mesh")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(HERE, "results", "sphere_speed_vs_error.png"), dpi=120)
    print("wrote bench/results/sphere_refinement.{csv,md} and sphere_speed_vs_error.png")


if __name__ == "__main__":
    sys.exit(main())
