#!/usr/bin/python3
"""Linear solver study of the indent scene (3D, nu = 0.499, Q1P0, bordered path system).

Runs apps/indent on the first --states states (from before contact into contact, gamma_W =
1000) with each solver configuration, --repeat times, and reads from PETSc's -log_view the
time of the factorisations, triangular solves, KSP solves and Jacobian assemblies, and the
Newton and linear iteration counts from the progress output. Writes
bench/results/indent_solvers.md (medians over the repetitions).

Usage: bench/indent_solvers.py [--build build] [--ranks 2] [--mesh coarse] [--states 15]
                               [--repeat 3] [--only NAME ...]
"""
import argparse
import os
import re
import statistics
import subprocess
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)

FIELDSPLIT = ("-ksp_type gmres -ksp_rtol 1e-8 -ksp_gmres_restart 300 -ksp_max_it 1000 "
              "-pc_type fieldsplit -pc_fieldsplit_type multiplicative -fieldsplit_u_pc_type jacobi "
              "-fieldsplit_x_ksp_type preonly ")
CONFIGS = [
    ("lu", "MUMPS LU at every Newton iteration", "-reuse_its 0"),
    ("lu-reuse", "MUMPS LU kept while GMRES needs <= 10 more iterations", "-reuse_its 10"),
    ("blr-reuse", "MUMPS block low-rank LU (eps 1e-5), kept likewise",
     "-reuse_its 10 -mat_mumps_icntl_35 1 -mat_mumps_cntl_7 1e-5"),
    ("gamg", "GMRES, field split u | x, GAMG on x with the rigid-body near-nullspace, 4 smoothing steps",
     FIELDSPLIT + "-fieldsplit_x_pc_type gamg -fieldsplit_x_mg_levels_ksp_max_it 4"),
    ("hypre", "GMRES, field split u | x, BoomerAMG on x",
     FIELDSPLIT + "-fieldsplit_x_pc_type hypre -fieldsplit_x_pc_hypre_boomeramg_strong_threshold 0.5"),
]
SLOW = {"gamg", "hypre"}  # run once: minutes each, and far from the direct solvers
EVENTS = ["MatLUFactorNum", "MatSolve", "KSPSolve", "SNESJacobianEval", "SNESFunctionEval", "PCSetUp"]


def run(args, opts):
    out = f"/tmp/cgc-indent-solvers-{os.getpid()}"
    cmd = [os.path.join(args.build, "apps", "indent"), "-mesh", args.mesh, "-max_steps", str(args.states),
           "-output_dir", out, "-log_view", "-ksp_converged_reason"] + opts.split()
    if args.ranks > 1:
        cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "--bind-to", "none", "-n", str(args.ranks)] + cmd
    t0 = time.monotonic()
    text = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    wall = time.monotonic() - t0
    r = {"wall": wall, "states": 0, "newton": 0, "linear": 0, "solves": 0}
    for line in text.splitlines():
        m = re.match(r"step\s+\d+\s+u\s+(\S+)\s+P\s+(\S+).*its\s+(\d+)", line)
        if m:
            r["states"] += 1
            r["newton"] += int(m.group(3))
            r["u_last"], r["P_last"] = float(m.group(1)), float(m.group(2))
        m = re.search(r"Linear solve (?:converged|did not converge).* iterations (\d+)", line)
        if m:
            r["linear"] += int(m.group(1))
            r["solves"] += 1
        for ev in EVENTS:
            m = re.match(ev + r"\s+(\d+)\s+\S+\s+(\S+)", line)
            if m:
                r[ev + "_n"], r[ev + "_t"] = int(m.group(1)), float(m.group(2))
    return r


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--ranks", type=int, default=2)
    ap.add_argument("--mesh", default="coarse")
    ap.add_argument("--states", type=int, default=15)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--only", nargs="*", help="configuration names to run")
    ap.add_argument("--out", default=os.path.join(HERE, "results", "indent_solvers.md"))
    args = ap.parse_args()
    load = subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()
    rows = []
    for name, what, opts in CONFIGS:
        if args.only and name not in args.only:
            continue
        runs = [run(args, opts) for _ in range(1 if name in SLOW else args.repeat)]
        med = {k: statistics.median(r.get(k, 0) for r in runs) for k in runs[0]}
        med["runs"] = len(runs)
        rows.append((name, what, opts, med, runs[0]))
        print(f"{name}: {med['wall']:.1f} s, {med['newton']:.0f} Newton, {med['linear']:.0f} linear its", flush=True)
    base = rows[0][3]["wall"] if rows else 1
    with open(args.out, "w") as f:
        f.write(f"# Indent scene: linear solvers ({args.mesh} mesh, first {args.states} states, "
                f"gamma_W = 1000, {args.ranks} ranks)\n\n")
        f.write(f"Command: `bench/indent_solvers.py --mesh {args.mesh} --states {args.states} "
                f"--repeat {args.repeat} --ranks {args.ranks}`; medians over the runs; load at start: {load}.\n\n")
        f.write("| solver | runs | wall s | vs first | Newton its | linear its | factorisations | s each | "
                "triangular solves | s each | Jacobians | s each | last P (E r0^2) |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n")
        for name, what, opts, m, r in rows:
            def each(ev):
                n = m.get(ev + "_n", 0)
                return f"{m.get(ev + '_t', 0) / n:.3g}" if n else "-"
            f.write(f"| {name} | {m['runs']} | {m['wall']:.1f} | {m['wall'] / base:.2f} | {m['newton']:.0f} | {m['linear']:.0f} | "
                    f"{m.get('MatLUFactorNum_n', 0):.0f} | {each('MatLUFactorNum')} | {m.get('MatSolve_n', 0):.0f} | "
                    f"{each('MatSolve')} | {m.get('SNESJacobianEval_n', 0):.0f} | {each('SNESJacobianEval')} | "
                    f"{r.get('P_last', float('nan')):.9g} |\n")
        f.write("\nConfigurations (options added to the run):\n\n")
        for name, what, opts, m, r in rows:
            f.write(f"- **{name}**: {what}: `{opts}`\n")
    print("wrote", args.out)


if __name__ == "__main__":
    main()
