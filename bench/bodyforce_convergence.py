#!/usr/bin/python3
"""The body-force formulation (BF) converged in its own parameters and set against the surface
force (SF) in the sphere scene (issue 20), on coarse meshes:

  stiff   gamma_W = 1155 (DMT-like: the sphere hardly deforms), rigid flat;
  soft    the default rubber (gamma_W = 11.55, nu = 0.499), rigid flat;
  two-bodies  the default rubber on the deformable block (the neighbour curved and deforming).

For each, SF without and with the cut-off, and BF over a ladder of volume quadratures
(-body_quadrature) and cut-offs (-cutoff). Against a rigid flat BF integrates through the depth
to E4 exactly (bench/bodyforce_column.cpp), so what is left between converged BF and SF is the
cut-off's tail; on the block the neighbour is curved (the sphere) and deformed, and the
difference is the model's. Writes bench/results/bodyforce_convergence.{json,md}.

Usage: bench/bodyforce_convergence.py [--build build] [--cases stiff,soft,two] [--rerun] [--from-json]
Runs go to /tmp/cgc_bfconv/<case>_<run>, one at a time on 1 rank; finished runs are reused.
"""
import argparse
import os

from common import HERE, ROOT, measured, read_curve, rel, run_app, write_result

COARSE = ["-h", "1", "-quadrature", "4", "-fine_depth", "0"]  # the graded meshes its results were measured on
SOFT = ["-rigid_flat", "-fine_extent", "0.5", "-growth", "1.3", "-minimum_du", "1e-3"]
# The runs: SF (the first, the reference of P at fixed u, without cut-off), SF's own quadrature,
# then BF's ladder of volume quadrature n and cut-off c.
RUNS = dict([("SF", ["-formulation", "SF"]), ("SF c=20", ["-formulation", "SF", "-cutoff", "20"]),
             ("SF q=8", ["-formulation", "SF", "-quadrature", "8"]), ("SF q=16", ["-formulation", "SF", "-quadrature", "16"])] + [
    (f"BF n={n} c={c}", ["-formulation", "BF", "-body_quadrature", str(n), "-cutoff", str(c)])
    for n, c in [(4, 20), (6, 20), (8, 20), (10, 20), (8, 10), (8, 40), (4, 40)]])
LADDER = list(RUNS)[:-1]
CASES = {
    # The stiff sphere as tests/mpi/test_sphere_scene.cpp has it (default grading: with growth 1.3
    # the large tilted cells far out are under-integrated by both formulations).
    "stiff": (COARSE + ["-rigid_flat", "-gamma_w", "1155", "-lambda", "0.1", "-fine_extent", "0.6", "-growth", "1.15",
                        "-minimum_du", "1e-4"], LADDER),
    "soft": (COARSE + SOFT, LADDER),
    # Whether BF - SF on the soft sphere is the densities' (J_k) or the mesh's: the reference
    # densities, and cells of half the depth (h = 0.5 r0, BF's n = 6 then good to 1e-6 T_max).
    "soft-reference-densities": (COARSE + SOFT + ["-densities", "reference"], ["SF", "BF n=8 c=20"]),
    "soft-h0.5": (COARSE + SOFT + ["-h", "0.5"], ["SF", "BF n=6 c=20", "BF n=8 c=40"]),
    # (n = 4 on 0.25 r0 cells: 4e-6 T_max. With n = 6 there the BF residual's roundoff, 1.7e-8,
    # stays above the scene's SNES atol 1e-8 and the first state is refused.)
    "soft-h0.25": (COARSE + SOFT + ["-h", "0.25"], ["SF", "BF n=4 c=20", "BF n=4 c=40"]),
    # The compressible variant, where BF once pulled off 15 % harder than SF (docs/theory.md before issue 20).
    "soft-nu0": (COARSE + SOFT + ["-nu1", "0", "-nu2", "0"], ["SF", "BF n=8 c=20", "BF n=8 c=40"]),
    # Between the two: 10 times stiffer than the rubber (the strain at the tension peak 10 times less).
    "mid": (COARSE + SOFT + ["-gamma_w", "115.5", "-lambda", "0.28"], ["SF", "BF n=8 c=20", "BF n=8 c=40"]),
    # Two deformable bodies: the sphere's neighbour is the deformed block, the block's the curved sphere.
    # (BF against a deformable neighbour costs a closest-point search per quadrature point: the
    # coarse mesh only, and on the stiff sphere one cut-off.)
    "two-bodies": (COARSE + ["-fine_extent", "0.5", "-growth", "1.3", "-minimum_du", "1e-3"], ["SF", "SF c=20", "BF n=8 c=20", "BF n=8 c=40"]),
    "stiff-two": (COARSE + ["-gamma_w", "1155", "-lambda", "0.1", "-fine_extent", "0.6", "-growth", "1.15",
                            "-minimum_du", "1e-4"], ["SF", "SF c=20", "BF n=8 c=20"]),
}


def p_at(rows, u):
    """P on the stable contact branch of the approach at u (linear between the states about it)."""
    unstable = [i for i, r in enumerate(rows) if r["branch"] == "approach-unstable"]  # none without a jump-in
    contact = [r for r in rows[(unstable[-1] + 1 if unstable else 0):] if r["branch"] == "approach"]
    for a, b in zip(contact, contact[1:]):
        if a["u_over_R0"] <= u <= b["u_over_R0"]:
            t = (u - a["u_over_R0"]) / (b["u_over_R0"] - a["u_over_R0"])
            return a["P_over_ER02"] + t * (b["P_over_ER02"] - a["P_over_ER02"])
    return float("nan")


def u_max(rows):
    return max(r["u_over_R0"] for r in rows)


def measure(build, cases, rerun):
    results = []
    for case in cases:
        u_fix = None
        options, runs = CASES[case]
        for name in runs:
            tag = (case + "_" + name).replace(", ", "_").replace(" ", "_").replace("=", "")
            out = os.path.join("/tmp", "cgc_bfconv", tag)
            s = run_app(build, "sphere", out, options + RUNS[name], rerun=rerun,
                        options_file=os.path.join(ROOT, "data", "sphere.yaml"))
            rows = read_curve(out)
            if u_fix is None:
                u_fix = 0.5 * u_max(rows)  # half the reference run's deepest approach
            p = s["pulloff_P_over_ER02"]
            results.append(dict(case=case, run=name, cmd=s["_cmd"], dofs=s["dofs"], states=s["steps"],
                                completed=s["completed"].split(":")[0],
                                its=s["newton_iterations"], wall=s["_wall"], load=p["load_control"],
                                disp=p["displacement_control"], u_fix=u_fix, P_fix=p_at(rows, u_fix)))
            print(case, name, f"{s['_wall']:.0f} s", flush=True)
    return results


def cell(value, reference, fmt):
    """A value and its difference from the reference run, or dashes where the run has none (no limit point)."""
    if value is None or reference is None or value != value:
        return "- | -"
    return f"{value:{fmt}} | {100 * rel(value, reference):+.3f} %"


def table(results):
    lines = []
    for case in dict.fromkeys(r["case"] for r in results):
        rs = [r for r in results if r["case"] == case]
        sf = rs[0]
        cmd = sf["cmd"].replace(" -formulation SF", "").replace(ROOT + "/", "")
        lines += [f"### {case}: `{cmd}` plus the run's options", "",
                  f"P at fixed u: u = {sf['u_fix']:.5f} R0 on the approach's contact branch, linear between states "
                  "(its sampling error: ~0.5 %, SF q=8 against q=4 and q=16). The displacement-control pull-off is the "
                  "state before the limit point, sampled (a few per cent); the load-control one is located. "
                  "Differences relative to SF without cut-off (+: stronger adhesion, or larger |P|).", "",
                  "| run | pull-off, load control [E R0^2] | vs SF | pull-off, displacement control | vs SF "
                  "| P at fixed u | vs SF | dofs | states | completed | Newton its | wall s |",
                  "|---|---|---|---|---|---|---|---|---|---|---|---|"]
        for r in rs:
            lines.append(f"| {r['run']} | {cell(r['load'], sf['load'], '.6e')} | {cell(r['disp'], sf['disp'], '.6e')} | "
                         f"{cell(r['P_fix'], sf['P_fix'], '.6e')} | {r['dofs']} | {r['states']} | {r['completed']} | {r['its']} | "
                         f"{r['wall']:.0f} |")
        lines.append("")
    return "\n".join(lines)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--cases", default=",".join(CASES), help="comma list of " + ", ".join(CASES))
    ap.add_argument("--rerun", action="store_true", help="run again even where /tmp/cgc_bfconv holds a finished run")
    ap.add_argument("--from-json", action="store_true", help="redo the table from the last results")
    args = ap.parse_args()
    cases = [c.strip() for c in args.cases.split(",")]
    results = measured(os.path.join(HERE, "results", "bodyforce_convergence.json"), args.from_json,
                       lambda: measure(args.build, cases, args.rerun))
    md = ("# Body force (BF) converged against the surface force (SF) in the sphere scene\n\n"
          "`bench/bodyforce_convergence.py` (1 rank, one run at a time; the element-level tables are in "
          "bench/results/bodyforce_column.md, `build/bench/bench_bodyforce_column`; what the numbers mean: "
          "docs/theory.md, \"When SF approximates BF\"). Wall times on a shared 2-core machine (load average 2-8 "
          "while measured): compare them only within a case. A run whose path stopped early (completed: no) "
          "still has its least load if it lies before the stop.\n\n" + table(results))
    write_result("bodyforce_convergence.md", md)


if __name__ == "__main__":
    main()
