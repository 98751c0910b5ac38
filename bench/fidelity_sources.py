#!/usr/bin/python3
"""Where the sphere scene's difference from Maugis-Dugdale comes from, each source against its
own reference (issue 20):

  law                        the half-space oracle (apps/halfspace: linear theory, the smooth law E4)
                             against Maugis (the Dugdale zone), same lambda and dgamma;
  finite body + mesh         the finite elements in the linear theory (-kinematics small)
                             against the oracle on the same profile and law;
  kinematics and densities   the finite elements at finite strain against the same mesh in the
                             linear theory.

For the two bodies and the rigid flat, at the default rubber (nu = 0.499) and the compressible
variant (nu = 0), on the scene's default mesh. Writes bench/results/fidelity_sources.{json,md}.

Usage: bench/fidelity_sources.py [--build build] [--ranks 2] [--nu 0.499,0] [--from-json] [--rerun oracle,small,finite]
Finished runs in /tmp/cgc_sources are reused unless named in --rerun.
"""
import argparse
import json
import os
import subprocess
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
CASES = [("two bodies", "0.499", []), ("rigid flat", "0.499", ["-rigid_flat"]),
         ("two bodies", "0", []), ("rigid flat", "0", ["-rigid_flat"])]
QUANTITIES = [("pull-off, load control", "load"), ("pull-off, displacement control", "disp")]


def run(build, ranks, app, out, opts, rerun):
    summary = os.path.join(out, "summary.json")
    if os.path.exists(summary) and not rerun:  # a finished run of an earlier sitting
        with open(summary) as f:
            return json.load(f)
    cmd = [os.path.join(build, "apps", app), "-options_file", os.path.join(ROOT, "data", "sphere.yaml"),
           "-output_dir", out] + opts
    if app == "sphere":
        cmd += ["-fine_depth", "0"]  # the graded meshes its results were measured on
    if ranks > 1 and app == "sphere":
        cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "--bind-to", "none", "-n", str(ranks)] + cmd
    t0 = time.time()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    with open(summary) as f:
        s = json.load(f)
    s["_wall"] = time.time() - t0
    with open(summary, "w") as f:
        json.dump(s, f)
    return s


def fe_values(s):
    p = s["pulloff_P_over_ER02"]
    return {"load": p["load_control"], "disp": p["displacement_control"],
            "its": s["newton_iterations"], "wall": s["_wall"], "dofs": s["dofs"]}


def oracle_values(s):
    return {"load": s["pulloff_load_control"]["P_over_ER02"], "disp": s["pulloff_displacement_control"]["P_over_ER02"],
            "wall": s["_wall"]}


def maugis_values(s):
    m = s["maugis"]
    return {"load": m["pulloff_load_control_P_over_ER02"], "disp": m["pulloff_displacement_control_P_over_ER02"]}


def measure(build, ranks, rerun, nus):
    results = []
    for model, nu, extra in CASES:
        if nu not in nus:
            continue
        opts = ["-nu1", nu, "-nu2", nu] + extra
        tag = f"{model.replace(' ', '_')}_nu{nu}"
        base = os.path.join("/tmp", "cgc_sources", tag)
        oracle = run(build, 1, "halfspace", base + "_oracle", opts, "oracle" in rerun)
        small = run(build, ranks, "sphere", base + "_small", opts + ["-kinematics", "small"], "small" in rerun)
        finite = run(build, ranks, "sphere", base + "_finite", opts, "finite" in rerun)
        results.append(dict(model=model, nu=float(nu), maugis=maugis_values(finite), oracle=oracle_values(oracle),
                            small=fe_values(small), finite=fe_values(finite)))
        print(model, nu, "done", flush=True)
    return results


def rel(a, b):
    """How much stronger (+) or weaker (-) the adhesive force a is than b, in per cent."""
    return 100.0 * (abs(a) - abs(b)) / abs(b)


def table(results):
    lines = ["| case | quantity | Maugis | oracle | law: oracle vs Maugis | FE small | body + mesh: small vs oracle "
             "| FE finite | kinematics: finite vs small | total: finite vs Maugis |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in results:
        for name, q in QUANTITIES:
            m, o, s, f = r["maugis"][q], r["oracle"][q], r["small"][q], r["finite"][q]
            lines.append(f"| {r['model']}, nu = {r['nu']:g} | {name} | {m:.5e} | {o:.5e} | {rel(o, m):+.2f} % | "
                         f"{s:.5e} | {rel(s, o):+.2f} % | {f:.5e} | {rel(f, s):+.2f} % | {rel(f, m):+.2f} % |")
    lines += ["", "Cost of each run (2 ranks for the finite elements, 1 for the oracle):", "",
              "| case | dofs | FE small: Newton its, wall s | FE finite: Newton its, wall s | oracle wall s |",
              "|---|---|---|---|---|"]
    for r in results:
        s, f = r["small"], r["finite"]
        lines.append(f"| {r['model']}, nu = {r['nu']:g} | {f['dofs']} | {s['its']}, {s['wall']:.0f} | "
                     f"{f['its']}, {f['wall']:.0f} | {r['oracle']['wall']:.1f} |")
    return "\n".join(lines) + "\n"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--ranks", type=int, default=2)
    ap.add_argument("--from-json", action="store_true", help="redo the table from the last results")
    ap.add_argument("--nu", default="0.499,0", help="comma list of the Poisson ratios to run (0.499, 0)")
    ap.add_argument("--rerun", default="", help="comma list of oracle,small,finite to run again even if "
                    "/tmp/cgc_sources holds a finished run (default: only what is missing)")
    args = ap.parse_args()
    path = os.path.join(HERE, "results", "fidelity_sources.json")
    if args.from_json:
        with open(path) as f:
            results = json.load(f)
    else:
        results = measure(args.build, args.ranks, args.rerun.split(","), args.nu.split(","))
        with open(path, "w") as f:
            json.dump(results, f, indent=1)
    md = ("# Sources of the sphere scene's difference from Maugis-Dugdale\n\n"
          "`bench/fidelity_sources.py` (data/sphere.yaml: h = 0.5 r0, 6 contact Gauss points; "
          "the oracle at its default rings). Each column compares one model with the next: "
          "how much stronger (+) or weaker (-) each pull-off force is than the one it is compared with. The "
          "displacement-control pull-off of the finite elements is the state before the limit point (sampled), the "
          "oracle's is located.\n\n" + table(results))
    with open(os.path.join(HERE, "results", "fidelity_sources.md"), "w") as f:
        f.write(md)
    print(md)


if __name__ == "__main__":
    main()
