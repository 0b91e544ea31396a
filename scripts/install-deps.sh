#!/usr/bin/env bash
# Installs the Debian 12 packages that one purpose needs, skipping those already there:
#
#   install-deps.sh demo    build the library and the command line, run and render the demo
#   install-deps.sh test    demo + what the tests add (GoogleTest, Xvfb, xdotool, gnuplot,
#                           the readers of our exports: xmllint, VTK, meshio, NumPy; Open MPI)
#   install-deps.sh bench   demo + the benchmarks and their peers (Google Benchmark,
#                           Boost.Odeint, SUNDIALS: the peers pull in MPI, HDF5 and Fortran)
#   install-deps.sh fuzz    demo + clang and its libFuzzer runtime
#   install-deps.sh format  clang-format
#   install-deps.sh all     every group above (what CI uses)
#
# Several groups may be named at once. Runs apt-get as root (or through sudo), with
# --no-install-recommends, so a group installs what it names and what that depends on, no more.
set -euo pipefail

# Build and run: compiler, CMake, the library's own dependencies (Eigen; toml++ for scenes;
# CLI11 and fmt for the command line), and what the command line links to see a simulation:
# OpenGL through glvnd (libOpenGL and EGL) with Mesa's software rasteriser (no GPU, no display
# needed), GLFW and Dear ImGui for the viewer, stb for PNG, ffmpeg for video, OpenVDB for
# smoke volumes (`--format vdb`; the build leaves it out with a clear message when absent) with
# the Boost headers its own headers include (libopenvdb-dev does not pull them in).
demo=(
  build-essential cmake pkg-config
  libeigen3-dev libtomlplusplus-dev libcli11-dev libfmt-dev
  libgl-dev libopengl-dev libegl-dev libegl-mesa0 libgl1-mesa-dri
  libglfw3-dev libimgui-dev libstb-dev ffmpeg libopenvdb-dev libboost-dev
)
# The tests: GoogleTest, an X server and xdotool for the viewer tests (the mouse drag), gnuplot
# for the plot test, and the readers users open our files with: xmllint, VTK's Python reader,
# meshio and NumPy for the mesh, VTK and npz exports (the volumes are read back in C++). The
# Python module (pybind11, built when these are present) and its pytest suite, which compares
# phase.solve_ivp with SciPy's. Open MPI for phase::mpi (built when CMake finds MPI) and its
# tests, which run `phase run` under mpirun -np 2 against the one-rank run.
test=(
  libgtest-dev libgmock-dev xvfb xauth xdotool gnuplot-nox libxml2-utils
  python3 python3-numpy python3-vtk9 python3-meshio
  pybind11-dev python3-dev python3-pytest python3-scipy
  libopenmpi-dev openmpi-bin
)
# The benchmarks: Google Benchmark, and the peers measured in the same binaries.
bench=(libbenchmark-dev libboost-dev libsundials-dev libbullet-dev gnuplot-nox)
fuzz=(clang libclang-rt-14-dev)
format=(clang-format)

groups=("$@")
((${#groups[@]})) || groups=(demo)
packages=()
for g in "${groups[@]}"; do
  case "$g" in
    demo) packages+=("${demo[@]}") ;;
    test) packages+=("${demo[@]}" "${test[@]}") ;;
    bench) packages+=("${demo[@]}" "${bench[@]}") ;;
    fuzz) packages+=("${demo[@]}" "${fuzz[@]}") ;;
    format) packages+=("${format[@]}") ;;
    all) packages+=("${demo[@]}" "${test[@]}" "${bench[@]}" "${fuzz[@]}" "${format[@]}") ;;
    *)
      echo "install-deps: unknown group '$g' (expected demo, test, bench, fuzz, format or all)" >&2
      exit 2
      ;;
  esac
done

missing=()
for p in $(printf '%s\n' "${packages[@]}" | sort -u); do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  echo "install-deps (${groups[*]}): all packages present"
  exit 0
fi

echo "install-deps (${groups[*]}): installing ${missing[*]}"
sudo=()
if [ "$(id -u)" -ne 0 ]; then sudo=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -qq
"${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
