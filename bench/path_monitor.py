#!/usr/bin/env python3
"""Where a traced path's Newton iterations go, from the log of a run with -path_monitor.

Every step tried prints "  try ds D  its N  predictor error E  u U  OUTCOME" (OUTCOME: accepted,
diverged, turned, end turned), a step that crosses a limit point "  (crosses a limit point:
shortened)" after its try line, and every accepted state a "step ..." line (the state's own
Newton iterations); located minima a "minimum ..." line. A try whose outcome is "accepted" and
that is followed by no state line is a step repeated: shortened at a limit point, or a try of
the regula falsi that lands on a record target.

Usage: bench/path_monitor.py LOG [LOG...]   (prints a markdown table per log)
"""
import re
import sys
from collections import defaultdict

TRY = re.compile(r"^\s+try ds (\S+)\s+its\s+(\d+)\s+predictor error (\S+)\s+u (\S+)\s+(.*)$")
STATE = re.compile(r"^step\s+\d+\s+u (\S+)\s+P (\S+)\s+a\s+(\S+)\s+its\s+(\d+)")
MINIMUM = re.compile(r"^minimum\s+u .*its\s+(\d+)")


def tally(lines):
    n = defaultdict(int)
    its = defaultdict(int)
    by_error = defaultdict(list)  # Newton its of accepted steps by decade of predictor error
    ds_accepted = []
    pending = None  # the last try that converged and passed its checks
    for line in lines:
        m = TRY.match(line)
        if m:
            if pending is not None:  # repeated without a state: landing on a record target
                n["landing"] += 1
                its["landing"] += pending[1]
            ds, k, err, _, outcome = float(m[1]), int(m[2]), float(m[3]), m[4], m[5].strip()
            pending = None
            if outcome == "accepted":
                pending = (ds, k, err)
            else:
                n[outcome] += 1
                its[outcome] += k
            continue
        if "crosses a limit point" in line and pending is not None:
            n["limit"] += 1
            its["limit"] += pending[1]
            pending = None
            continue
        m = STATE.match(line)
        if m:
            k = int(m[4])
            n["states"] += 1
            its["states"] += k
            if pending is not None:
                ds, _, err = pending
                ds_accepted.append(ds)
                if err > 0:
                    decade = int(f"{err:.0e}".split("e")[1])
                    by_error[decade].append(k)
            pending = None
            continue
        m = MINIMUM.match(line)
        if m:
            n["minima"] += 1
            its["minima"] += int(m[1])
    return n, its, by_error, ds_accepted


def report(path):
    with open(path, errors="replace") as f:
        n, its, by_error, ds = tally(f)
    total = sum(its.values())
    print(f"## {path}\n")
    print("| attempts | count | Newton its | share |")
    print("|---|---|---|---|")
    for key in ["states", "diverged", "turned", "end turned", "limit", "landing", "minima"]:
        if n[key] or its[key]:
            print(f"| {key} | {n[key]} | {its[key]} | {100 * its[key] / max(total, 1):.1f} % |")
    print(f"| all | | {total} | |\n")
    print("| predictor error (decade) | accepted steps | mean Newton its |")
    print("|---|---|---|")
    for d in sorted(by_error):
        k = by_error[d]
        print(f"| 1e{d} | {len(k)} | {sum(k) / len(k):.2f} |")
    if ds:
        big = sum(1 for s in ds if s >= 0.999 * max(ds))
        print(f"\naccepted steps: {len(ds)}, at the largest ds ({max(ds):.4g}): {big}\n")


if __name__ == "__main__":
    for p in sys.argv[1:]:
        report(p)
