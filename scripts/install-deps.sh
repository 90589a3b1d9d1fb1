#!/usr/bin/env bash
# Installs the Debian 12 packages the renderer needs, only those that are missing.
# Idempotent: a second run does nothing and prints nothing but a summary line.
#   --with-blender   also Blender (Cycles), for the cross-check scripts/cycles-check.sh
#   --with-chromium  also Chromium, for the test of the benchmark report in a browser
#   --with-mpi       also Open MPI, for the MPI build (-DEARS_MPI=ON, docs/mpi.md)
set -euo pipefail

packages=(
  cmake g++ make pkg-config
  libembree-dev libopenvdb-dev libboost-iostreams-dev libopenexr-dev libimath-dev
  libtbb-dev libgtest-dev libpugixml-dev libcli11-dev nlohmann-json3-dev libstb-dev
  libtinyobjloader-dev libfmt-dev zlib1g-dev
)
for arg in "$@"; do
  case "$arg" in
    --with-blender) packages+=(blender) ;;
    --with-chromium) packages+=(chromium) ;;
    --with-mpi) packages+=(openmpi-bin libopenmpi-dev) ;;
    *) echo "install-deps: unknown option '$arg' (known: --with-blender, --with-chromium, --with-mpi)" >&2
       exit 2 ;;
  esac
done

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
