#!/usr/bin/env bash
# Installs what is missing on Debian 12 (Debian packages only), then configures and builds
# shearcell in Release (-O3, -ffp-contract=off) into ./build. Safe to run again.
set -euo pipefail
cd "$(dirname "$0")/.."

packages=(build-essential cmake ninja-build pkg-config git
          libeigen3-dev libhdf5-dev hdf5-tools libzstd-dev catch2
          libtomlplusplus-dev libcli11-dev libfmt-dev libxxhash-dev
          python3-numpy python3-matplotlib python3-h5py python3-vtk9
          slurm-wlm munge clang libomp-dev
          g++-aarch64-linux-gnu qemu-user)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  as_root=()
  [ "$(id -u)" -eq 0 ] || as_root=(sudo)
  "${as_root[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${as_root[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# A build directory that an earlier setup configured with GCC is configured afresh, so that
# it gets Clang now that Clang is installed (unless CXX asks for a compiler).
if [ -f build/CMakeCache.txt ] && [ -z "${CXX:-}" ] && command -v clang++ > /dev/null &&
   ! grep -q '^SHEARCELL_COMPILER_ID:INTERNAL=Clang' build/CMakeCache.txt; then
  echo "setup: build/ was configured with another compiler; configuring it afresh with Clang"
  rm -rf build/CMakeCache.txt build/CMakeFiles
fi
cmake -S . -B build -G Ninja -DCMAKE_BUILD_TYPE=Release > build.log 2>&1 || { cat build.log; exit 1; }
cmake --build build -j"$(nproc)" >> build.log 2>&1 || { tail -50 build.log; exit 1; }
echo "setup: built build/shearcell (log: build.log)"
