#!/usr/bin/python3
"""The indent segment's outer boundary: what the far sides and the segment's width do.

MODEL.md §4 fixes the film segment (R0 x 3R0 x 3R0, the quarter) and the bonded substrate, not
the conditions on the far sides. This runs apps/indent, one case at a time, for the far sides
free, roller and clamped (-far_side) and the segment's half-width 3, 4 and 5 R0 (-segment), with a
wide segment (10 R0) standing for the unbounded film, mostly on the pyramid's equal-area cone
(-indenter cone, axisymmetric; the 3D film is too dear for the study), each on a study mesh and
a few cases again on a refined one (the discretisation error beside the boundary's effect), and
a spot check of the 3D pyramid on a very coarse mesh. Runs go to results/indent/boundary/<case>/
(a completed case is skipped unless --rerun); the table, per case: dofs, states, Newton
iterations, wall, P(0.5 R0), the pull-off, and their change against the default (free far sides,
3 R0) and against the wide segment, goes to bench/results/indent_boundary.md.

Usage: bench/indent_boundary.py [--build build] [--ranks 1] [--only cone-1000,cone-10,...] [--rerun]
       [--table-only]
"""
import argparse
import json
import os
import subprocess
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
DEFAULT = ("free", 3.0)
WIDE = 10.0

# (group, indenter, gamma_W, elements per R0, extra options, [(far side, segment), ...]): a
# group is one indenter, adhesion and mesh; its rows are compared with its default and wide rows.
ALL_SIDES = [(s, w) for w in (3.0, 4.0, 5.0) for s in ("free", "roller", "clamped")] + [("free", WIDE), ("clamped", WIDE)]
REFINED = [("free", 3.0), ("clamped", 3.0), ("free", WIDE)]
PLAN = [
    ("cone-1000", "cone", 1000, 25, [], ALL_SIDES),
    ("cone-1000", "cone", 1000, 40, [], REFINED),
    ("cone-10", "cone", 10, 25, [], ALL_SIDES),
    ("cone-10", "cone", 10, 40, [], REFINED),
    # gamma_W = 2.17 as the experiment, on 25 elements per R0: P(0.5 R0) within 1 % there
    # (docs/validation.md, the cone's convergence), its pull-off not (12.7 %: 60 elements resolve
    # the peeling front, at some 15 minutes a case on the shared machine).
    ("cone-2.17", "cone", 2.17, 25, ["-path", "jump"], [("free", 3.0), ("clamped", 3.0), ("free", WIDE)]),
    # The 3D pyramid, 6 elements per R0 (quadrature 9 keeps the contact points within 0.5 r0).
    ("pyramid-1000", "pyramid", 1000, 6, ["-quadrature", "9"], [("free", 3.0), ("clamped", 3.0), ("free", 5.0)]),
]


def case_name(indenter, gamma, mesh, side, width):
    return f"{indenter}_gw{gamma:g}_m{mesh}_{side}_w{width:g}"


def run_case(args, out, indenter, gamma, mesh, extra, side, width):
    cmd = ["mpirun", "-n", str(args.ranks), "--oversubscribe", "--bind-to", "none", os.path.join(args.build, "apps", "indent"),
           "-indenter", indenter, "-gamma_w", f"{gamma:g}", "-mesh", str(mesh), "-far_side", side,
           "-segment", f"{width:g}", "-output_dir", out] + extra
    summary = os.path.join(out, "summary.json")
    if os.path.exists(summary) and not args.rerun:
        with open(summary) as f:
            if json.load(f).get("completed") == "yes":
                print(f"== {out}: completed", flush=True)
                return
    print("== " + " ".join(cmd[4:]), flush=True)
    os.makedirs(out, exist_ok=True)
    started = time.time()
    with open(out + ".log", "w") as log:
        rc = subprocess.call(cmd, stdout=log, stderr=subprocess.STDOUT, cwd=ROOT,
                             env=dict(os.environ, OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1"))
    print(f"   exit {rc}, {time.time() - started:.0f} s", flush=True)


def load(out):
    try:
        with open(os.path.join(out, "summary.json")) as f:
            return json.load(f)
    except OSError:
        return None


def change(value, ref):
    if value is None or ref is None or ref == 0:
        return "-"
    return format((value - ref) / abs(ref), "+.2%")


def fmt(x, spec=".5g"):
    return "-" if x is None else format(x, spec)


def table(rows_by_group, command, load_avg):
    lines = [
        "# The indent segment's far sides and width\n",
        f"Runs: {command}, one case at a time on a shared 2-core machine (load average {load_avg} when "
        "this table was written); results/indent/boundary/<case>/. "
        "Forces for the whole indenter in E R0^2. \"vs default\": the change against the free far "
        f"sides on the 3 R0 segment (MODEL.md's) with the same mesh; \"vs wide\": against the free "
        f"{WIDE:g} R0 segment, which stands for the unbounded film. The pull-off is the least force on "
        "unloading (located between states, or at a limit point with -path jump).\n",
        "| case | indenter | gamma_W | el./R0 | far side | segment (R0) | dofs | completed | states | Newton its | wall s | "
        "P(0.5 R0) | vs default | vs wide | pull-off | at u/R0 | vs default | vs wide |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for group, rows in rows_by_group:
        meshes = sorted({r[0] for r in rows})
        for mesh in meshes:
            here = {(side, width): s for m, side, width, s in rows if m == mesh}
            ref, wide = here.get(DEFAULT), here.get(("free", WIDE))
            for (side, width), s in here.items():
                if s is None:
                    lines.append(f"| {group} | | | {mesh} | {side} | {width:g} | not run | | | | | | | | | | | |")
                    continue
                P, off = s.get("P_at_u_max_over_ER02"), s.get("pulloff_over_ER02")
                refP = ref.get("P_at_u_max_over_ER02") if ref else None
                refo = ref.get("pulloff_over_ER02") if ref else None
                wideP = wide.get("P_at_u_max_over_ER02") if wide else None
                wideo = wide.get("pulloff_over_ER02") if wide else None
                is_ref, is_wide = (side, width) == DEFAULT, (side, width) == ("free", WIDE)
                lines.append(
                    f"| {group} | {s['indenter']} | {s['gamma_w']:g} | {mesh} | {side} | {width:g} | {s['dofs']} | "
                    f"{'yes' if s.get('completed') == 'yes' else 'no'} | {s['steps']} | {s['newton_iterations']} | "
                    f"{s['wall_seconds']:.0f} | {fmt(P)} | {'ref' if is_ref else change(P, refP)} | "
                    f"{'ref' if is_wide else change(P, wideP)} | {fmt(off)} | "
                    f"{fmt(s.get('least_force_on_unloading_u_over_R0') if off is not None else None, '.4f')} | "
                    f"{'ref' if is_ref else change(off, refo)} | {'ref' if is_wide else change(off, wideo)} |")
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--ranks", type=int, default=1)
    ap.add_argument("--only", default="", help="comma-separated groups of PLAN (default: all)")
    ap.add_argument("--rerun", action="store_true")
    ap.add_argument("--table-only", action="store_true")
    ap.add_argument("--results", default=os.path.join(ROOT, "results", "indent", "boundary"))
    ap.add_argument("--out", default=os.path.join(HERE, "results", "indent_boundary.md"))
    args = ap.parse_args()
    only = set(filter(None, args.only.split(",")))
    load_avg = os.getloadavg()[0]
    rows_by_group = []  # every group of PLAN, with the results there are (None: not run)
    for group, indenter, gamma, mesh, extra, cases in PLAN:
        rows = []
        for side, width in cases:
            out = os.path.join(args.results, case_name(indenter, gamma, mesh, side, width))
            if not args.table_only and (not only or group in only):
                run_case(args, out, indenter, gamma, mesh, extra, side, width)
            rows.append((mesh, side, width, load(out)))
        if rows_by_group and rows_by_group[-1][0] == group:
            rows_by_group[-1][1].extend(rows)
        else:
            rows_by_group.append((group, rows))
    command = f"`bench/indent_boundary.py --ranks {args.ranks}` (groups one at a time with --only)"
    with open(args.out, "w") as f:
        f.write(table(rows_by_group, command, f"{load_avg:.1f}"))
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
