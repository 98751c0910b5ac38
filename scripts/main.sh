#!/usr/bin/env bash
# Set-up (packages, configure, build), then the main job.
# Until apps/sphere exists, the main job is the Maugis-Dugdale oracle for the sphere scene's
# parameters: its curve and pressures go to results/maugis/.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=$here/build
"$here/scripts/setup.sh" "$build"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
cd "$here"
"$build/apps/maugis" -options_file data/maugis_sphere.yaml -output_dir results/maugis
/usr/bin/python3 scripts/plot_maugis.py results/maugis
