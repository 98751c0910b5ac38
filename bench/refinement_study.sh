#!/bin/bash
# Locally refined film meshes (scene/refined_mesh.hpp) against today's uniform ones: the indent
# scene with the equal-area cone (axisymmetric), 1 rank, for each case in CASES (a name and the
# mesh options, "name:options" with commas for spaces) into results/indent/refine/gw<G>_<name>,
# then a table of dofs, states, Newton iterations, P(0.5 R0), the pull-off, the mesh quality, wall
# and memory (bench/results/refinement.md is written from it by hand, with the commands).
# A case longer than TIMEOUT seconds (0: none) is stopped by SIGUSR1 and saves its checkpoint; run
# again, it goes on from there (-resume), its log appended, until it completes.
#
# Usage: bash bench/refinement_study.sh [build dir]   (GAMMAS="1000" INDENTER=cone RANKS=1 TIMEOUT=0)
set -u
BUILD=${1:-build}
GAMMAS=${GAMMAS:-"1000"}
INDENTER=${INDENTER:-cone}
RANKS=${RANKS:-1}
TIMEOUT=${TIMEOUT:-0}
CASES=${CASES:-"u10:-mesh,10 u25:-mesh,25 u60:-mesh,60 r0.5m10:-refine_h,0.5 r0.5m4:-refine_h,0.5,-mesh,4 r0.4m4:-refine_h,0.4,-mesh,4 r0.25m4:-refine_h,0.25,-mesh,4"}
OUT=results/indent/refine/$INDENTER
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mkdir -p "$OUT"
for g in $GAMMAS; do
  path=trace
  [ "$g" = 2.17 ] && path=jump
  for c in $CASES; do
    name=${c%%:*}
    opts=${c#*:}
    dir="$OUT/gw${g}_${name}"
    if [ -f "$dir/summary.json" ] && grep -q '"completed": "yes"' "$dir/summary.json" && [ "${RERUN:-0}" != 1 ]; then continue; fi
    resume=""
    if [ -f "$dir/checkpoint.bin" ] && [ "${RERUN:-0}" != 1 ]; then resume=-resume; else : > "$dir.log"; fi
    echo "== $INDENTER, gamma_W $g, ${opts//,/ } $resume -> $dir"
    # (timeout's SIGUSR1 reaches mpirun, which forwards it to the ranks: they finish the state,
    # write the checkpoint and the summary, and stop)
    /usr/bin/time -v timeout -s USR1 "$TIMEOUT" mpirun -n "$RANKS" --oversubscribe --bind-to none "$BUILD/apps/indent" -indenter "$INDENTER" \
      -gamma_w "$g" ${opts//,/ } -path "$path" -checkpoint_interval 0 -output_dir "$dir" $resume >> "$dir.log" 2>&1 ||
      echo "   (exit $?: see $dir.log)"
    grep -a "^mesh:\|^indent:" "$dir.log"
  done
done
/usr/bin/python3 - "$OUT" <<'PY'
import json, pathlib, sys
def g(v, spec):  # (a run not yet through the turn or the pull-off has them null)
    return "-" if v is None else format(v, spec)
print("| case | dofs | aspect | min s.J. | states | Newton its | P(0.5 R0) | most attractive before contact | pull-off | completed | wall s | peak MB |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|")
for f in sorted(pathlib.Path(sys.argv[1]).glob("*/summary.json")):
    s = json.loads(f.read_text())
    print(f"| {f.parent.name} | {s['dofs']} | {g(s['mesh_max_aspect_ratio'], '.3g')} | {g(s['mesh_min_scaled_jacobian'], '.3g')} | "
          f"{s['steps']} | {s['newton_iterations']} | {g(s['P_at_u_max_over_ER02'], '.6g')} | "
          f"{g(s['most_attractive_before_contact_over_ER02'], '.6g')} | {g(s['pulloff_over_ER02'], '.6g')} | {s['completed']} | "
          f"{s['wall_seconds']:.0f} ({s.get('runs', 1)} runs) | {s['peak_memory_MB_rank0']:.0f} |")
PY
