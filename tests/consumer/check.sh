#!/usr/bin/env bash
# check.sh BUILD_DIR CONSUMER_SOURCE WORK_DIR [CXX_FLAGS] [MPIRUN...]: install BUILD_DIR into
# WORK_DIR/prefix, then configure, build and run the consumer project against that prefix
# alone. With MPIRUN (phase built with MPI) the installed phase::mpi must be there too, and its
# consumer runs under that launcher.
set -euo pipefail
build=$1 source=$2 work=$3 flags=${4:-}
mpirun=("${@:5}")
rm -rf "$work"
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S "$source" -B "$work/build" -DCMAKE_PREFIX_PATH="$work/prefix" \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$flags" >/dev/null
cmake --build "$work/build" >/dev/null
"$work/build/consumer"
"$work/build/consumer_ode"
# The solver side alone links the solver-side library alone.
link="$work/build/CMakeFiles/consumer_ode.dir/link.txt"
if grep -q "phase_particles\|phase_scene" "$link"; then
  echo "consumer_ode links more than phase::ode: $(cat "$link")" >&2
  exit 1
fi
grep -q "libphase_ode.a" "$link"
if ((${#mpirun[@]})); then
  if [[ ! -x "$work/build/consumer_mpi" ]]; then
    echo "phase was built with MPI, but the installed package has no phase::mpi" >&2
    exit 1
  fi
  "${mpirun[@]}" "$work/build/consumer_mpi"
fi
