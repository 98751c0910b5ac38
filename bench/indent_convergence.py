#!/usr/bin/python3
"""Mesh convergence table of the indent scene from the runs of bench/indent_study.sh.

Reads results/indent/gw<G>_<mesh>/summary.json for every case present and writes
bench/results/indent_convergence.md: per gamma_W and mesh the force at u = 0.5 R0, the most
attractive force before contact, the pull-off force, where it is and what it is (a state, a
minimum located between states, or a limit point extrapolated from the states before it: "limit
pt."; runs before that extrapolation have "-"), how many least forces the path located between its states (PathOptions::minimum_du; "-": a run before they were), whether
the run completed, and its cost. Differences are taken against the finest mesh of the same
gamma_W that reached the turn (P at 0.5 R0) or completed the unloading (pull-off; only where
both runs located their minima), marked "ref", so they estimate the discretisation error of the
coarser ones.

Usage: bench/indent_convergence.py [--results results/indent] [--out bench/results/indent_convergence.md]
                                   [--title TEXT] [--command "what made the runs"]
"""
import argparse
import glob
import json
import os
import re

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def fmt(x, spec=".4g"):
    return "-" if x is None else format(x, spec)


def pulloff_source(s):
    at = s.get("least_force_on_unloading_at")
    if at is None:  # (a run before the summary said; its limit points, if it has them, tell)
        off = s.get("least_force_on_unloading_over_ER02")
        return "limit pt." if off is not None and off in s.get("jump_P_limit_over_ER02", []) else "-"
    return {"a state": "state", "a minimum located between states": "minimum"}.get(at, "limit pt." if "limit" in at else at)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--results", default=os.path.join(ROOT, "results", "indent"))
    ap.add_argument("--out", default=os.path.join(HERE, "results", "indent_convergence.md"))
    ap.add_argument("--title", default="Indent scene: mesh convergence per gamma_W")
    ap.add_argument("--command", default="`bash bench/indent_study.sh` (2 ranks)")
    args = ap.parse_args()
    runs = {}
    for path in glob.glob(os.path.join(args.results, "gw*_*", "summary.json")):
        m = re.match(r"gw([0-9.]+)_(\w+)", os.path.basename(os.path.dirname(path)))
        with open(path) as f:
            s = json.load(f)
        runs.setdefault(float(m.group(1)), []).append((m.group(2), s))
    with open(args.out, "w") as f:
        f.write(f"# {args.title}\n\n")
        f.write(f"Runs: {args.command}; table: `bench/indent_convergence.py`. "
                "Forces for the whole indenter in E R0^2; differences against the finest mesh of the same "
                "gamma_W that reached the turn (P) or completed (pull-off).\n\n")
        f.write("| gamma_W | mesh (el./R0) | dofs | completed | P(0.5 R0) | diff | most attractive before contact | "
                "pull-off | at u/R0 | is | diff | minima located | states | Newton its | wall s | peak MB (rank 0) |\n")
        f.write("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n")
        for g in sorted(runs, reverse=True):
            cases = sorted(runs[g], key=lambda c: c[1]["elements_per_R0"])
            # P(0.5 R0) against the finest mesh that reached the turn; the pull-off against the
            # finest one that completed the unloading.
            turned = [s for _, s in cases if s.get("P_at_u_max_over_ER02") is not None]
            done = [s for _, s in cases if s.get("completed") == "yes"]
            ref_P = turned[-1] if turned else None
            ref_off = done[-1] if done else None
            for name, s in cases:
                P = s.get("P_at_u_max_over_ER02")
                off = s.get("pulloff_over_ER02")
                dP = doff = None
                if ref_P is not None and s is not ref_P and P is not None:
                    dP = (P - ref_P["P_at_u_max_over_ER02"]) / abs(ref_P["P_at_u_max_over_ER02"])
                # (a pull-off that one of the two runs took from its states alone is not compared)
                located = "minima_located" in s and ref_off is not None and "minima_located" in ref_off
                if ref_off is not None and s is not ref_off and off is not None and located:
                    doff = (off - ref_off["pulloff_over_ER02"]) / abs(ref_off["pulloff_over_ER02"])
                u_off = s.get("least_force_on_unloading_u_over_R0") if off is not None else None
                f.write(f"| {g:g} | {name} ({s['elements_per_R0']}) | {s['dofs']} | {'yes' if s.get('completed') == 'yes' else 'no'} | "
                        f"{fmt(P)} | {fmt(dP, '+.2%') if dP is not None else ('ref' if s is ref_P else '-')} | "
                        f"{fmt(s.get('most_attractive_before_contact_over_ER02'))} | {fmt(off)} | {fmt(u_off, '.4f')} | {pulloff_source(s) if off is not None else '-'} | "
                        f"{fmt(doff, '+.2%') if doff is not None else ('ref' if s is ref_off else '-')} | "
                        f"{s.get('minima_located', '-')} | {s.get('steps')} | {s.get('newton_iterations')} | "
                        f"{fmt(s.get('wall_seconds'), '.0f')} | {fmt(s.get('peak_memory_MB_rank0'), '.0f')} |\n")
    print("wrote", args.out)


if __name__ == "__main__":
    main()
