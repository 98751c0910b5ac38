#!/usr/bin/python3
"""The hard-case matrix (issue 21): the sphere (two bodies and rigid flat, finite and small
strain), the cone and the 3D film over the adhesion strength gamma_W, the Poisson ratio nu, the
mesh and the path mode. Each case must end completed, or stopped with a diagnosis (the reason in
summary.json's "completed", e.g. a step size below ds_min at a named u, max_steps, a signal), and
keep what it had: curve.csv of whole rows without NaN, summary.json, the checkpoint (indent).
A case that ends otherwise (no summary, no reason, NaN, a crash) is a bug and is marked FAIL.

Usage: bench/hard_cases.py [--build build] [--set tiny|matrix] [--only SUBSTRING] [--skip SUBSTRING] [--timeout S]
                          [--rerun] [--resume]
  --set tiny    a few seconds per case on tiny meshes (ctest runs it: "hard cases: ...")
  --set matrix  the whole matrix (hours on 2 cores); writes bench/results/hard_cases.{md,json}
The matrix takes longer than a session: each judged case is added to bench/results/hard_cases.json
(and the table hard_cases.md rewritten) as soon as it ends, and a case already there is not run
again (--rerun runs it anyway), so the matrix is run in parts (e.g. --only sphere, --only cone),
one after the other or side by side (each merges its results into the file under a lock).
A case still running at --timeout is stopped by SIGUSR1, saves what it has, and is marked stopped
at the matrix's time limit: a cost, not a diagnosis, which the table shows as such.
--resume goes on with such a case from the checkpoint in its work directory (the indent scene's
-resume, the same states as a run never stopped: tests/kill_resume.py), so a case longer than a
session is run in pieces; its wall is then the whole run's over its pieces (summary.json).
Exit status 1 if any case FAILs.
"""
import argparse
import csv
import fcntl
import json
import math
import os
import signal
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
# Unbound: OpenMPI binds every 1-rank job to core 0, so cases run side by side shared one core
# while the other idled (found 2026-12-24; the matrix's earlier parallel pieces ran so).
MPI = ["mpirun", "--allow-run-as-root", "--oversubscribe", "--bind-to", "none", "-n"]


def sphere_case(body, kinematics, gamma_w, nu, h, path, steps, projection="closest"):
    opts = ["-options_file", os.path.join(ROOT, "data", "sphere.yaml"), "-gamma_w", gamma_w, "-nu1", nu, "-nu2", nu,
            "-h", h, "-kinematics", kinematics, "-path", path, "-max_steps", str(steps), "-projection", projection,
            "-fine_depth", "0"]  # the graded meshes the matrix was started on, before the refined default
    if body == "rigid flat":
        opts.append("-rigid_flat")
    name = f"sphere {body} {kinematics} gW={gamma_w} nu={nu} h={h} {path}"
    if projection != "closest":  # (the cases run before the option existed keep their names)
        name += f" {projection}"
    return dict(name=name, app="sphere", opts=opts)


def indent_case(indenter, gamma_w, nu, mesh, path, steps):
    opts = ["-indenter", indenter, "-gamma_w", gamma_w, "-nu", nu, "-mesh", mesh, "-path", path,
            "-max_steps", str(steps), "-checkpoint_interval", "0"]
    if mesh.isdigit() and int(mesh) < 10:  # contact points 0.5 r0 apart at most: R0 / (mesh quadrature)
        opts += ["-quadrature", "13"]
    name = f"{'cone' if indenter == 'cone' else 'film 3D'} gW={gamma_w} nu={nu} mesh={mesh} {path}"
    return dict(name=name, app="indent", opts=opts)


def tiny_set():
    """Seconds each: the hardest parameters on meshes too coarse to be accurate, to see the
    stops and their diagnoses, not the numbers."""
    return [
        sphere_case("rigid flat", "small", "1", "0.4999", "2", "trace", 40),
        sphere_case("rigid flat", "finite", "2.17", "0.45", "2", "jump", 8),
        indent_case("cone", "2.17", "0.4999", "4", "trace", 20),
        indent_case("cone", "1", "0.499", "4", "jump", 20),
        indent_case("pyramid", "10", "0.4999", "4", "trace", 4),
        # The experiment's path past a record target (a Maugis contact radius) it can neither
        # land on nor pass by a static step at the least step: it looped there for ever (the
        # least step compared without the rounding of u, found by the matrix); 70 states pass it.
        sphere_case("two bodies", "small", "1", "0.45", "1", "jump", 70),
        # Nearly incompressible bodies snapping together: the relaxation after the jump-in cut its
        # pseudo-time step to the floor while the bulk's Newton steps were shortened, and stopped
        # with "no stable state found" (JumpStrategy::pseudo_step); it must land and go on.
        dict(sphere_case("two bodies", "finite", "1", "0.4999", "2", "jump", 30, "normal_field"), must_complete=True),
    ]


def matrix_set():
    cases = []
    for gamma_w in ["1000", "10", "2.17", "1"]:
        for nu in ["0.45", "0.499", "0.4999"]:
            for body in ["two bodies", "rigid flat"]:
                for kinematics in ["finite", "small"]:
                    for h in ["1", "0.5"]:
                        cases.append(sphere_case(body, kinematics, gamma_w, nu, h, "trace", 2000))
                        if gamma_w in ("2.17", "1"):  # where the trace stops in node-by-node snapping
                            cases.append(sphere_case(body, kinematics, gamma_w, nu, h, "jump", 2000))
                        # Two bodies at finite strain: the closest point's residual jumps behind
                        # concave nodes stop the relaxations (docs/theory.md); the normal field.
                        if gamma_w in ("2.17", "1") and body == "two bodies" and kinematics == "finite":
                            for path in ["trace", "jump"]:
                                cases.append(sphere_case(body, kinematics, gamma_w, nu, h, path, 2000, "normal_field"))
            for mesh in ["10", "25"]:
                for path in ["trace", "jump"]:
                    cases.append(indent_case("cone", gamma_w, nu, mesh, path, 2000))
            cases.append(indent_case("pyramid", gamma_w, nu, "coarse", "jump", 2000))
    return cases


def curve_ok(path):
    """Whole rows, every number finite; (rows, reason if not)."""
    try:
        with open(path) as f:
            rows = list(csv.reader(f))
    except OSError as e:
        return 0, f"no curve.csv ({e.strerror})"
    if not rows:
        return 0, "curve.csv empty"
    width = len(rows[0])
    for k, row in enumerate(rows[1:], start=2):
        if len(row) != width:
            return k - 2, f"curve.csv row {k} has {len(row)} fields, the header {width}"
        for v in row:
            try:
                x = float(v)
            except ValueError:
                continue  # a text column (the branch)
            if not math.isfinite(x):
                return k - 2, f"curve.csv row {k} holds {v}"
    return len(rows) - 1, ""


def resumable(case, out):
    """An unfinished indent run left a checkpoint in out (a time limit, a kill, a crashed machine)."""
    if case["app"] != "indent" or not os.path.exists(os.path.join(out, "checkpoint.bin")):
        return False
    try:
        with open(os.path.join(out, "summary.json")) as f:
            return json.load(f).get("completed") != "yes"
    except (OSError, ValueError):
        return True  # (killed before it wrote one: the checkpoint is what it kept)


def run_case(build, case, ranks, out, timeout, resume):
    os.makedirs(out, exist_ok=True)
    cmd = MPI + [str(ranks), os.path.join(build, "apps", case["app"])] + case["opts"] + ["-output_dir", out]
    if resume:
        cmd.append("-resume")
    t0 = time.time()
    timed_out = False
    with open(os.path.join(out, "log.txt"), "a" if resume else "w") as log:
        proc = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)
        try:
            status = proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            # The polite stop: SIGUSR1, which mpirun forwards to the ranks; they finish the state
            # in hand and save what they have. (SIGTERM to mpirun kills the ranks 1 s after it,
            # OpenMPI's odls_base_sigkill_timeout: a 3D state and its files take longer.)
            os.killpg(proc.pid, signal.SIGUSR1)
            timed_out = True
            try:
                status = proc.wait(timeout=600)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)
                status = proc.wait()
    return status, time.time() - t0, timed_out


def judge(case, out, status, wall, timed_out, timeout):
    r = dict(name=case["name"], exit=status, wall=wall)
    rows, bad_curve = curve_ok(os.path.join(out, "curve.csv"))
    r["rows"] = rows
    try:
        with open(os.path.join(out, "summary.json")) as f:
            s = json.load(f)
    except (OSError, ValueError) as e:
        s = None
        r["verdict"], r["why"] = "FAIL", f"no readable summary.json ({e})"
    if s is not None:
        done = str(s.get("completed", ""))
        r.update(states=s.get("steps"), its=s.get("newton_iterations"), dofs=s.get("dofs"))
        if s.get("runs", 1) > 1:  # resumed: the whole run's wall over its pieces
            r.update(wall=s["wall_seconds"], pieces=s["runs"])
        if done == "yes":
            r["verdict"], r["why"] = "completed", ""
        elif done.startswith("no: ") and len(done) > 4:
            r["verdict"], r["why"] = "stopped", done[4:]
        else:
            r["verdict"], r["why"] = "FAIL", f"summary.json says completed = {done!r}"
    if bad_curve:
        r["verdict"], r["why"] = "FAIL", bad_curve
    if case["app"] == "indent" and rows > 0 and not os.path.exists(os.path.join(out, "checkpoint.bin")):
        r["verdict"], r["why"] = "FAIL", "no checkpoint.bin"
    if r["verdict"] == "completed" and status != 0:
        r["verdict"], r["why"] = "FAIL", f"completed but exit status {status}"
    if timed_out and r["verdict"] == "stopped":
        piece = " of its last run" if r.get("pieces", 1) > 1 else ""
        r["verdict"], r["why"] = "time limit", f"{r['why']} (SIGUSR1 at the matrix's {timeout:.0f} s limit{piece})"
    return r


def table(results):
    lines = ["| case | verdict | why stopped | states | Newton its | dofs | ranks | wall s |",
             "|---|---|---|---|---|---|---|---|"]
    for r in results:
        pieces = f" ({r['pieces']} runs)" if r.get("pieces", 1) > 1 else ""
        lines.append(f"| {r['name']} | {r['verdict']} | {r['why']} | {r.get('states', '-')} | {r.get('its', '-')} | "
                     f"{r.get('dofs', '-')} | {r.get('ranks', '-')} | {r['wall']:.1f}{pieces} |")
    return "\n".join(lines)


def read_judged():
    path = os.path.join(HERE, "results", "hard_cases.json")
    if not os.path.exists(path):
        return {}
    with open(path) as f:
        return {r["name"]: r for r in json.load(f)}


def save_matrix(order, fresh):
    """The judged cases in the matrix's order, the json and the table, rewritten whole each time.
    Parts may run side by side (e.g. --only film beside --only cone): under a lock, the file is
    read again and this run's fresh results merged into it, so neither loses the other's."""
    with open(os.path.join(HERE, "results", ".hard_cases.lock"), "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        judged = read_judged()
        judged.update(fresh)
        # In the matrix's order; cases another version of this script added (a part started
        # before them) are kept after those.
        names = [c["name"] for c in order]
        results = [judged[n] for n in names if n in judged] + [r for n, r in judged.items() if n not in set(names)]
        tmp = os.path.join(HERE, "results", "hard_cases.json.tmp")
        with open(tmp, "w") as f:
            json.dump(results, f, indent=1)
        os.replace(tmp, os.path.join(HERE, "results", "hard_cases.json"))
        write_table(order, results)


# What a stop says, in a few words (the reason in full is in the table).
STOP_KINDS = [("turned back", "turned back"), ("not continuous", "residual not continuous"),
              ("no stable state", "no stable state after a limit point"), ("ds_min", "step below ds_min"),
              ("max_steps", "max_steps"), ("no equilibrium", "no equilibrium at the start")]


def stop_kind(r):
    if r["verdict"] in ("completed", "time limit", "FAIL"):
        return r["verdict"]
    return next((label for key, label in STOP_KINDS if key in r["why"]), "stopped: " + r["why"][:40])


def group_of(name):
    """The case's name without its gamma_W, nu and mesh: the row of the summary."""
    words = [w for w in name.split() if not w.startswith(("gW=", "nu=", "h=", "mesh="))]
    return " ".join(words)


def summary(results):
    """Per group and gamma_W: how many completed of those judged, and how the others ended."""
    gammas = ["1000", "10", "2.17", "1"]
    cells = {}
    for r in results:
        g = r["name"].split("gW=")[1].split()[0]
        cells.setdefault(group_of(r["name"]), {}).setdefault(g, []).append(stop_kind(r))
    lines = ["| cases | " + " | ".join(f"gamma_W = {g}" for g in gammas) + " |", "|---|" + "---|" * len(gammas)]
    for group, by_g in cells.items():
        row = []
        for g in gammas:
            kinds = by_g.get(g, [])
            if not kinds:
                row.append("-")
                continue
            others = {}
            for k in kinds:
                if k != "completed":
                    others[k] = others.get(k, 0) + 1
            text = f"{kinds.count('completed')} of {len(kinds)}"
            if others:
                text += ": " + ", ".join(f"{n} {k}" for k, n in sorted(others.items()))
            row.append(text)
        lines.append(f"| {group} | " + " | ".join(row) + " |")
    return "\n".join(lines)


def write_table(order, results):
    counts = {}
    for r in results:
        counts[r["verdict"]] = counts.get(r["verdict"], 0) + 1
    with open(os.path.join(HERE, "results", "hard_cases.md"), "w") as f:
        f.write("# Hard cases\n\n`bench/hard_cases.py --set matrix` (wall on a shared 2-core machine, other work "
                "running beside it: indicative only; states, Newton iterations and dofs do not depend on it).\n\n")
        f.write(f"{len(results)} of {len(order)} cases judged: " +
                ", ".join(f"{n} {v}" for v, n in sorted(counts.items())) + ".\n\n")
        f.write("Completed of the cases judged, by group and gamma_W (each group over nu and the meshes), "
                "and how the others ended:\n\n" + summary(results) + "\n\nCase by case:\n\n")
        f.write(table(results) + "\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--set", choices=["tiny", "matrix"], default="tiny")
    ap.add_argument("--only", default="", help="the cases whose name holds this")
    ap.add_argument("--skip", default="", help="not the cases whose name holds this (parts side by side)")
    ap.add_argument("--ranks", type=int, default=2)
    ap.add_argument("--timeout", type=float, default=0, help="seconds per case before SIGUSR1 (0: tiny 600, matrix 1800)")
    ap.add_argument("--work", default="")
    ap.add_argument("--rerun", action="store_true", help="run cases already in hard_cases.json again")
    ap.add_argument("--resume", action="store_true",
                    help="go on with a case stopped at its time limit (or killed) from its checkpoint in --work")
    a = ap.parse_args()
    tiny = a.set == "tiny"
    # A tiny case takes seconds to a minute on an idle machine; its limit only catches a run that
    # never ends (a loop at a record target did once), so it is set for a loaded, slow machine of
    # the kind (2 cores shared with other jobs, 3-4x slower ones exist): the two-body case took
    # 121 s beside two other jobs and a 2-rank suite, and hit the 120 s it had.
    timeout = a.timeout or (600 if tiny else 1800)
    work = a.work or (os.path.join("/tmp", "cgc_hard") if not tiny else os.path.join(os.getcwd(), "hard_cases"))
    cases = tiny_set() if tiny else matrix_set()
    judged = {} if tiny else read_judged()
    fresh = {}
    results = []
    for case in cases:
        if a.only not in case["name"] or (a.skip and a.skip in case["name"]):
            continue
        out = os.path.join(work, case["name"].replace(" ", "_").replace("=", ""))
        resume = a.resume and resumable(case, out)
        if not tiny and case["name"] in judged and not a.rerun and not (resume and judged[case["name"]]["verdict"] == "time limit"):
            continue
        status, wall, timed_out = run_case(a.build, case, a.ranks, out, timeout, resume)
        r = judge(case, out, status, wall, timed_out, timeout)
        if tiny and r["verdict"] == "time limit":  # (a tiny case takes seconds: at its limit it runs away)
            r["verdict"] = "FAIL"
        if case.get("must_complete") and r["verdict"] == "stopped" and r["why"] != "max_steps reached":
            r["verdict"], r["why"] = "FAIL", f"must complete or reach max_steps: {r['why']}"
        r["ranks"] = a.ranks
        results.append(r)
        print(f"{r['verdict']:9s} {r['name']}: {r['why'] or 'ok'} ({r.get('states')} states, {r['wall']:.1f} s)", flush=True)
        if not tiny:
            fresh[r["name"]] = r
            save_matrix(cases, fresh)
    sys.exit(1 if any(r["verdict"] == "FAIL" for r in results) else 0)


if __name__ == "__main__":
    main()
