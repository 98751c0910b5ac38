#!/usr/bin/python3
"""Cost of the jumps of the indent scene followed as the experiment (-path jump, gamma_W = 2.17).

Runs apps/indent with -gamma_w 2.17 -path jump on the first --states states (the film jumps to
the tip at once, then one jump per ring of the contact front: six jumps by u = 0.2 R0 on the
coarse mesh) with -log_view, and reports from curve.csv the Newton iterations and seconds of
the jumps against the ordinary states, and from -log_view the time in the path's stages (cgc
path step, cgc jump relax, cgc tangent) with their Newton iterations, factorisations and linear
solves, and the events inside the relaxations. Writes bench/results/indent_jumps.md (--output).

Usage: bench/indent_jumps.py [--build build] [--ranks 2] [--mesh coarse] [--states 60] [--output FILE]
"""
import argparse
import csv
import os
import re
import subprocess
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
STAGES = ["Main Stage", "cgc path step", "cgc jump relax", "cgc tangent"]
EVENTS = ["SNESJacobianEval", "SNESFunctionEval", "MatLUFactorNum", "MatSolve", "KSPSolve"]


def stage_times(text):
    times = {}
    for line in text.splitlines():
        m = re.match(r"\s*\d+:\s+(.+?): (\S+)\s+(\S+)%", line)
        if m and m.group(1).strip() in STAGES:
            times[m.group(1).strip()] = float(m.group(2))
    return times


def stage_events(text):
    """Per stage of -log_view, each event's count and time: {stage: {event: (count, seconds)}}."""
    stages, stage = {}, None
    for line in text.splitlines():
        m = re.match(r"--- Event Stage \d+: (.+)", line)
        if m:
            stage = m.group(1).strip()
            stages.setdefault(stage, {})  # (the object table repeats the stage headers)
        elif stage:
            fields = line.split()
            if fields and fields[0] in EVENTS:
                stages[stage][fields[0]] = (int(fields[1]), float(fields[3]))
    return stages


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--ranks", type=int, default=2)
    ap.add_argument("--mesh", default="coarse")
    ap.add_argument("--states", type=int, default=60)
    ap.add_argument("--output", default=os.path.join(HERE, "results", "indent_jumps.md"))
    args = ap.parse_args()
    out = f"/tmp/cgc-indent-jumps-{os.getpid()}"
    cmd = [os.path.join(args.build, "apps", "indent"), "-gamma_w", "2.17", "-path", "jump", "-mesh", args.mesh,
           "-max_steps", str(args.states), "-output_dir", out, "-log_view"]
    if args.ranks > 1:
        cmd = ["mpirun", "--allow-run-as-root", "--oversubscribe", "--bind-to", "none", "-n", str(args.ranks)] + cmd
    t0 = time.monotonic()
    text = subprocess.run(cmd, check=True, capture_output=True, text=True).stdout
    wall = time.monotonic() - t0
    with open(os.path.join(out, "curve.csv")) as f:
        rows = list(csv.DictReader(f))
    jumps = [r for r in rows if r["branch"].endswith("-jump")]
    ordinary = [r for r in rows if not r["branch"].endswith("-jump")]

    def total(rs, key):
        return sum(float(r[key]) for r in rs)

    stages = stage_times(text)
    per_stage = stage_events(text)
    events = per_stage.get("cgc jump relax", {})
    load = os.getloadavg()[0]
    lines = [
        "# Jumps of the indent scene followed as the experiment (gamma_W = 2.17)",
        "",
        f"`bench/indent_jumps.py --mesh {args.mesh} --states {args.states} --ranks {args.ranks}`: "
        f"`{' '.join(cmd[cmd.index(os.path.join(args.build, 'apps', 'indent')):])}`; "
        f"wall {wall:.1f} s, load average {load:.2f} at the end.",
        "",
        f"States {len(rows)} up to u = {float(rows[-1]['u_over_R0']):.4f} R0, of which {len(jumps)} landed by a jump.",
        "",
        "| | states | Newton iterations | seconds | seconds per state | seconds per iteration |",
        "|---|---|---|---|---|---|",
    ]
    for name, rs in (("jumps (relaxation)", jumps), ("static states", ordinary)):
        its, secs = total(rs, "newton_its"), total(rs, "seconds")
        lines.append(f"| {name} | {len(rs)} | {its:.0f} | {secs:.1f} | {secs / max(len(rs), 1):.2f} | "
                     f"{secs / max(its, 1):.3f} |")
    lines += ["", "A state's Newton iterations and seconds (curve.csv) are all the path spent since the state",
              "before it: its own solve and the tries rejected on the way (the halvings that locate a limit",
              "point to jump_du; for a jump, the static step that found no state before the relaxation).",
              "", "Each jump: u / R0, P after (E R0^2), iterations, seconds:", "",
              "| u / R0 | P after | iterations | seconds |", "|---|---|---|---|"]
    for r in jumps:
        lines.append(f"| {float(r['u_over_R0']):.4f} | {float(r['P_over_ER02']):+.4e} | {r['newton_its']} | "
                     f"{float(r['seconds']):.1f} |")
    lines += ["", "PETSc log stages (-log_view, rank 0): seconds, Newton iterations (Jacobian evaluations),",
              "LU factorisations, linear solves:", "",
              "| stage | seconds | Newton iterations | factorisations | linear solves |", "|---|---|---|---|---|"]
    totals = [0.0, 0, 0, 0]
    for s in STAGES:
        if s in stages:
            ev = per_stage.get(s, {})
            row = [stages[s]] + [ev.get(e, (0, 0))[0] for e in ("SNESJacobianEval", "MatLUFactorNum", "KSPSolve")]
            totals = [t + r for t, r in zip(totals, row)]
            lines.append(f"| {s} | {row[0]:.1f} | {row[1]} | {row[2]} | {row[3]} |")
    lines.append(f"| all | {totals[0]:.1f} | {totals[1]} | {totals[2]} | {totals[3]} |")
    lines += ["", "Inside the relaxations (stage cgc jump relax): count and seconds of each event:", "",
              "| event | count | seconds |", "|---|---|---|"]
    for e in EVENTS:
        if e in events:
            lines.append(f"| {e} | {events[e][0]} | {events[e][1]:.1f} |")
    path = args.output
    os.makedirs(os.path.dirname(os.path.abspath(path)), exist_ok=True)
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    print(f"-> {path}")


if __name__ == "__main__":
    main()
