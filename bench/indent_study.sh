#!/bin/bash
# The indent scene's cases and meshes (issue: apps/indent): runs apps/indent on 2 ranks for each
# gamma_W in GAMMAS and each mesh in MESHES into results/indent/gw<G>_<mesh>/, then draws the
# figures into results/indent/. Each run's summary.json carries its cost (wall, iterations,
# memory) and results; bench/indent_convergence.py tabulates them.
#
# gamma_W = 2.17 is followed as the experiment (-path jump, PATH_217 to change): its traced path
# is a cascade of ring-by-ring snaps (docs/validation.md).
#
# A case whose run stopped (by hand, or at the session's end) goes on from its checkpoint
# (-resume); a completed case is skipped unless RERUN=1. On the fine mesh the runs keep a block
# low-rank factorisation longer (FINE_OPTIONS; docs/performance.md).
#
# Usage: bash bench/indent_study.sh [build dir]   (GAMMAS="1000 10 2.17" MESHES="coarse 15")
set -u
BUILD=${1:-build}
GAMMAS=${GAMMAS:-"1000 10 2.17"}
MESHES=${MESHES:-"coarse 15"}
OUT=results/indent
FINE_OPTIONS=${FINE_OPTIONS:-"-reuse_its 20 -mat_mumps_icntl_35 1 -mat_mumps_cntl_7 1e-5"}
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mkdir -p "$OUT"
for mesh in $MESHES; do
  for g in $GAMMAS; do
    dir="$OUT/gw${g}_${mesh}"
    path=trace
    [ "$g" = 2.17 ] && path=${PATH_217:-jump}
    extra=()
    [ "$mesh" = fine ] && extra=($FINE_OPTIONS)
    if [ -f "$dir/summary.json" ] && grep -q '"completed": "yes"' "$dir/summary.json" && [ "${RERUN:-0}" != 1 ]; then
      echo "== gamma_W $g, mesh $mesh: completed in $dir (RERUN=1 runs it again)"
      continue
    fi
    log="$dir.log"
    if [ -f "$dir/checkpoint.bin" ] && [ "${RERUN:-0}" != 1 ]; then
      extra+=(-resume)
      log="$dir.resume$(ls "$dir".resume*.log 2> /dev/null | wc -l).log"
    fi
    echo "== gamma_W $g, mesh $mesh, -path $path ${extra[*]} -> $dir"
    # A run that stops early (no convergence) keeps its curve and summary; go on with the rest.
    /usr/bin/time -v mpirun -n 2 --oversubscribe --bind-to none "$BUILD/apps/indent" -gamma_w "$g" -mesh "$mesh" -path "$path" \
      -output_dir "$dir" "${extra[@]}" > "$log" 2>&1 || echo "   (exit $?: see $log)"
    tail -n 1 "$log" | head -c 300
    grep -a "^indent:" "$log" || true
  done
done
PY=/usr/bin/python3
runs=()
for g in $GAMMAS; do [ -f "$OUT/gw${g}_coarse/curve.csv" ] && runs+=("$OUT/gw${g}_coarse:gamma_W = $g"); done
$PY scripts/plot_indent.py curves "$OUT/curves.png" "${runs[@]}" --title "P(u), coarse mesh (10 elements along R0)"
$PY scripts/plot_indent.py curves "$OUT/onset.png" "${runs[@]}" --xlim -0.03 0.1 \
  --title "around contact onset: attraction before contact"
for g in $GAMMAS; do
  cmp=()
  for mesh in $MESHES; do
    [ -f "$OUT/gw${g}_${mesh}/curve.csv" ] && cmp+=("$OUT/gw${g}_${mesh}:mesh $mesh")
  done
  [ ${#cmp[@]} -gt 1 ] && $PY scripts/plot_indent.py curves "$OUT/meshes_gw${g}.png" "${cmp[@]}" \
    --title "gamma_W = $g: meshes"
  for mesh in $MESHES; do
    f="$OUT/gw${g}_${mesh}/fields.h5"
    [ -f "$f" ] && $PY scripts/plot_indent.py film "$f" "$OUT/sigma_r_gw${g}_${mesh}.png" \
      --title "gamma_W = $g, mesh $mesh: sigma_r about the tip at u = 0.5 R0"
  done
done
