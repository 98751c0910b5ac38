#!/usr/bin/env python3
"""A run killed by SIGKILL (as a queue's time limit or the OOM killer ends it: no handler runs)
mid-path, twice, and resumed each time: after each kill curve.csv holds whole rows only,
summary.json is absent (the run had not ended) and the checkpoint is the state the curve ends on
or the one before; the run resumed to the end reports the states of the same run never killed.

Usage: kill_resume.py INDENT_APP WORK_DIR"""
import json
import os
import shutil
import signal
import subprocess
import sys
import time

# A coarse quarter film (4 elements through R0, 13 contact points per element side resolve r0)
# pressed to 0.2 R0 and retracted to 0: 45 states of about 0.1 s, every state checkpointed.
CASE = ["-mesh", "4", "-quadrature", "13", "-u_max", "0.2", "-u_end", "0", "-checkpoint_interval", "0"]
HEADER = "u_over_R0,P_over_ER02,branch,newton_its,seconds"
BRANCHES = {"approach", "retract", "approach-jump", "retract-jump", "approach-unstable", "retract-unstable"}
KILL_AT = (12, 27)  # rows of curve.csv at which the run is killed

# Each state is solved to |R| <= 1e-8 E r0^2 (bordered.cpp's SNES absolute tolerance), and the
# resumed run refactors where the unbroken one reused an older factorisation: their iterates
# differ at that level, 1e-8 E r0^2 = 1.6e-11 E R0^2 in P (R0 = 25 r0). The CSV prints 10
# significant digits: a relative 1e-9 of the largest value covers the last digit printed.
P_TOL_ABS, REL_DIGITS = 1e-10, 1e-9


def fail(message):
    print("kill_resume: " + message)
    sys.exit(1)


def run(app, out, *extra):
    done = subprocess.run([app, *CASE, "-output_dir", out, *extra], capture_output=True, text=True, timeout=300)
    if done.returncode != 0:
        fail(f"{' '.join(extra) or 'the run'} in {out}: exit {done.returncode}\n{done.stdout}{done.stderr}")
    return done.stdout


def rows_of(out):
    """curve.csv's rows, checked whole: the header, then rows of five fields that parse."""
    path = os.path.join(out, "curve.csv")
    with open(path, "rb") as f:
        text = f.read().decode()
    if not text.endswith("\n"):
        fail(f"{path} ends inside a row: {text[-80:]!r}")
    lines = text.splitlines()
    if lines[0] != HEADER:
        fail(f"{path}: header {lines[0]!r}")
    rows = []
    for line in lines[1:]:
        fields = line.split(",")
        try:
            u, P, branch, its, seconds = fields
            rows.append((float(u), float(P), branch, int(its), float(seconds)))
        except ValueError:
            fail(f"{path}: not a whole row: {line!r}")
        if branch not in BRANCHES:
            fail(f"{path}: not a whole row (branch {branch!r}): {line!r}")
    return rows


def killed_at(app, out, rows, log, *extra):
    """Starts the case, SIGKILLs it once curve.csv has `rows` rows: the rows it left, its output."""
    curve = os.path.join(out, "curve.csv")
    with open(log, "w") as stdout:
        proc = subprocess.Popen([app, *CASE, "-output_dir", out, *extra], stdout=stdout, stderr=subprocess.STDOUT)
        start = time.time()
        while proc.poll() is None and time.time() - start < 300:
            try:
                with open(curve, "rb") as f:
                    if f.read().count(b"\n") - 1 >= rows:
                        break
            except FileNotFoundError:
                pass
            time.sleep(0.002)
        if proc.poll() is not None:
            fail(f"the run ended (exit {proc.returncode}) before it had {rows} rows to be killed at")
        proc.send_signal(signal.SIGKILL)
        proc.wait()
    left = rows_of(out)
    if os.path.exists(os.path.join(out, "summary.json")):
        fail(f"a summary.json in {out} from a run killed mid-path")
    with open(log) as f:
        return left, f.read()


def check_resumed(stdout, left):
    """The checkpoint a killed run left holds the state its curve ends on or the one before
    ('indent: resuming after state N' names its last state, N)."""
    for line in stdout.splitlines():
        if line.startswith("indent: resuming after state "):
            saved = int(line.split()[4]) + 1
            if saved not in (left - 1, left):
                fail(f"killed with {left} rows in curve.csv, the checkpoint holds {saved} states "
                     "(the last state's or the one before expected)")
            return
    fail("the resumed run did not say where it resumed:\n" + stdout)


def compare(reference, final):
    """The resumed run's states against the run never killed; the largest differences."""
    if len(final) != len(reference):
        fail(f"resumed run: {len(final)} states, the run never killed {len(reference)}")
    P_max = max(abs(r[1]) for r in reference)
    u_max = max(abs(r[0]) for r in reference)
    worst_u = worst_P = 0.0
    for i, (a, b) in enumerate(zip(reference, final)):
        du, dP = abs(a[0] - b[0]), abs(a[1] - b[1])
        worst_u, worst_P = max(worst_u, du), max(worst_P, dP)
        if a[2] != b[2] or du > REL_DIGITS * u_max or dP > P_TOL_ABS + REL_DIGITS * P_max:
            fail(f"state {i}: never killed {a[:3]}, killed and resumed {b[:3]}")
    return worst_u, worst_P


def main():
    app, work = sys.argv[1], sys.argv[2]
    shutil.rmtree(work, ignore_errors=True)
    whole, pieces = os.path.join(work, "whole"), os.path.join(work, "pieces")
    run(app, whole)
    reference = rows_of(whole)
    left = None
    for i, k in enumerate(KILL_AT):  # the first piece afresh, each after it resumed
        extra = ["-resume"] if left else []
        rows, stdout = killed_at(app, pieces, k, os.path.join(work, f"piece_{i}.log"), *extra)
        if left:
            check_resumed(stdout, len(left))
        left = rows
        if len(left) >= len(reference):
            fail(f"killed after the last state ({len(left)} rows)")
    check_resumed(run(app, pieces, "-resume"), len(left))
    summary_path = os.path.join(pieces, "summary.json")
    with open(summary_path) as f:
        summary = json.load(f)
    if summary["completed"] != "yes" or summary["runs"] != len(KILL_AT) + 1:
        fail(f"{summary_path}: completed {summary['completed']!r}, runs {summary['runs']}")
    worst_u, worst_P = compare(reference, rows_of(pieces))
    print(f"kill_resume: killed at {KILL_AT} rows, resumed {len(KILL_AT)} times: the {len(reference)} states of "
          f"the run never killed (largest differences: u {worst_u:.3g} R0, P {worst_P:.3g} E R0^2)")


if __name__ == "__main__":
    main()
