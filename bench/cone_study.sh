#!/bin/bash
# The indent scene with the pyramid's equal-area cone (`apps/indent -indenter cone`: a round film,
# axisymmetric, 2D): mesh convergence per gamma_W at element sizes that the 3D pyramid cannot
# afford with a direct solver, to see how fine is fine enough (docs/validation.md). Runs
# apps/indent for each gamma_W in GAMMAS and each number of elements along R0 in MESHES into
# results/indent/cone/gw<G>_<N>/ (gamma_W = 2.17 as the experiment, -path jump, as in
# bench/indent_study.sh), then tabulates them (bench/results/cone_convergence.md) and draws P(u)
# per gamma_W over the meshes. A completed case is skipped unless RERUN=1.
#
# Usage: bash bench/cone_study.sh [build dir]   (GAMMAS="1000 10 2.17" MESHES="10 15 25 40 60" RANKS=1)
set -u
BUILD=${1:-build}
GAMMAS=${GAMMAS:-"1000 10 2.17"}
MESHES=${MESHES:-"10 15 25 40 60"}
RANKS=${RANKS:-1}
OUT=results/indent/cone
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
mkdir -p "$OUT"
for g in $GAMMAS; do
  for n in $MESHES; do
    dir="$OUT/gw${g}_${n}"
    path=trace
    [ "$g" = 2.17 ] && path=jump
    if [ -f "$dir/summary.json" ] && grep -q '"completed": "yes"' "$dir/summary.json" && [ "${RERUN:-0}" != 1 ]; then
      echo "== cone, gamma_W $g, $n elements along R0: completed in $dir"
      continue
    fi
    echo "== cone, gamma_W $g, $n elements along R0, -path $path -> $dir"
    /usr/bin/time -v mpirun -n "$RANKS" --oversubscribe --bind-to none "$BUILD/apps/indent" -indenter cone -gamma_w "$g" -mesh "$n" \
      -path "$path" -output_dir "$dir" > "$dir.log" 2>&1 || echo "   (exit $?: see $dir.log)"
    grep -a "^indent:" "$dir.log" || tail -n 1 "$dir.log"
  done
done
PY=/usr/bin/python3
$PY bench/indent_convergence.py --results "$OUT" --out bench/results/cone_convergence.md \
  --title "Indent scene with the equal-area cone (axisymmetric): mesh convergence per gamma_W" \
  --command "\`bash bench/cone_study.sh\` ($RANKS rank(s))"
for g in $GAMMAS; do
  runs=()
  for n in $MESHES; do [ -f "$OUT/gw${g}_${n}/curve.csv" ] && runs+=("$OUT/gw${g}_${n}:$n el./R0"); done
  [ ${#runs[@]} -gt 0 ] && $PY scripts/plot_indent.py curves "$OUT/meshes_gw${g}.png" "${runs[@]}" \
    --title "cone, gamma_W = $g: meshes"
done
