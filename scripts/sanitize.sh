#!/usr/bin/env bash
# cgc under AddressSanitizer and UndefinedBehaviorSanitizer: configures BUILD (default
# build-asan) with -DCGC_SANITIZE=ON, builds it, and runs under the sanitizers the unit suite,
# the cli refusals, the kill-and-resume test and a subset of the MPI cases on 1 and 2 ranks
# (the quick ones, the path's checkpoint and stop cases, the indent run in two pieces: the whole
# MPI suite takes hours so slowed down; a coarse scene case is 5 to 10 times slower).
# Leaks of the MPI stack itself are suppressed (scripts/sanitize.supp); cgc's and PETSc's are not.
# Usage: scripts/sanitize.sh [BUILD] ; JOBS (default 2) build jobs and ctest jobs; MPI_CASES a
# ctest regex in place of the default subset.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build-asan}
jobs=${JOBS:-2}
cases=${MPI_CASES:-'mpi [12]: (gathers|distributed box|options|choices|need|gmsh|sphere scene DMPlex|cells and contact|a CSV|a stop signal|a checkpoint resumes|coarse indent in two)|mpi: every'}

cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCGC_SANITIZE=ON -DCGC_WERROR=ON \
      ${CMAKE_CXX_COMPILER_LAUNCHER:+-DCMAKE_CXX_COMPILER_LAUNCHER=$CMAKE_CXX_COMPILER_LAUNCHER}
ninja -C "$build" -j"$jobs"

# halt_on_error: the first error ends the process (ctest sees a failure); detect_leaks at exit.
export ASAN_OPTIONS=detect_leaks=1:halt_on_error=1:abort_on_error=0:strict_string_checks=1:check_initialization_order=1
# Leaks are matched against the suppressions by their whole stack: the slow unwinder, since the
# libraries under cgc keep no frame pointers, and OpenMPI's plugins kept loaded to the end (else
# their frames are an unknown module by the time the leaks are reported).
export LSAN_OPTIONS=suppressions=$here/scripts/sanitize.supp:print_suppressions=0:fast_unwind_on_malloc=0
export OMPI_MCA_mca_base_component_disable_dlclose=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
cd "$build"
start=$(date +%s)
# (Not the install test: a downstream program built without the sanitizers cannot load an
# instrumented libcgc.)
ctest -j"$jobs" --output-on-failure --timeout 3600 -R "^(unit|cli|kill|layers)|$cases"
echo "sanitize.sh: clean, $(( $(date +%s) - start )) s of tests"
