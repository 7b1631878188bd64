#!/usr/bin/env bash
# Installs hpn's build and run dependencies from Debian 12 packages.
# A no-op (seconds) when everything is present. Needs root for apt-get.
#   --with-fuzz   also clang 16, its libFuzzer/sanitizer runtimes and OpenMP (which
#                 SUNDIALS' CMake config asks of the compiler), for `make fuzz`
#   --with-torch  also PyTorch (python3-torch), for the Python module's torch converters'
#                 tests and the Python notebooks (without it those tests say they skipped)
#   --with-peers  also PyTorch, POT and SciPy, for the peer programs of `make bench-report`
set -euo pipefail

with_fuzz=0
with_torch=0
with_peers=0
for arg in "$@"; do
  case "$arg" in
    --with-fuzz) with_fuzz=1 ;;
    --with-torch) with_torch=1 ;;
    --with-peers) with_peers=1 ;;
    *) echo "install_deps.sh: unknown option '$arg' (known: --with-fuzz, --with-torch, --with-peers)" >&2; exit 2 ;;
  esac
done

PACKAGES=(
  cmake g++ make pkg-config
  libeigen3-dev libceres-dev coinor-libipopt-dev libsundials-dev
  libboost-program-options-dev libboost-math-dev
  libboost-mpi-dev openmpi-bin libopenmpi-dev  # hpn-mpi (HPN_MPI), the tool on MPI ranks
  liblemon-dev libhdf5-dev nlohmann-json3-dev libtbb-dev
  libmujoco-dev libqhull-dev libgl-dev libopengl-dev  # the stack world; MuJoCo's CMake config needs GL and qhull headers
  libosmesa6-dev libpng-dev  # rendered observations (MuJoCo offscreen through OSMesa) and their PNG figures
  libplplot-dev plplot-driver-cairo gnuplot-nox
  libgtest-dev libgmock-dev libbenchmark-dev
  python3-h5py  # tests: the HDF5 layout must be readable without hpn
  python3-jsonschema  # tests: reports match their schemas in docs/schemas/
  pybind11-dev python3-pybind11 python3-dev python3-numpy python3-pytest  # the Python module hpn (python/)
)
# GCC has no libFuzzer: the fuzz build (build-fuzz/) uses clang 16.
if [ "$with_fuzz" -eq 1 ]; then
  PACKAGES+=(clang-16 libclang-rt-16-dev libomp-16-dev)
fi

if [ "$with_torch" -eq 1 ]; then
  PACKAGES+=(python3-torch)
fi
if [ "$with_peers" -eq 1 ]; then
  PACKAGES+=(python3-torch python3-pot python3-scipy python3-threadpoolctl)
fi

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "hpn: installing missing packages: ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
  if command -v sudo >/dev/null 2>&1; then SUDO="sudo"; else
    echo "hpn: need root to install ${missing[*]} (run as root or install them yourself)" >&2
    exit 1
  fi
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
