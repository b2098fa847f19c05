#!/usr/bin/env bash
# Installs the Debian 12 packages shadowkit builds and tests with, when they are missing.
# As root it runs apt-get; otherwise it names what is missing and how to install it.
set -euo pipefail

packages=(
  # toolchain
  g++ cmake ninja-build pkg-config git ca-certificates
  # the sanitizer build and the fuzz harnesses: clang with libFuzzer's runtime (the
  # clang_rt.fuzzer libraries), llvm-symbolizer for the reports' stacks
  clang-14 libclang-rt-14-dev llvm-14
  # geometry
  libcgal-dev libgmp-dev libmpfr-dev libboost-dev libopenmesh-dev libglm-dev libtinygltf-dev
  libtbb-dev libeigen3-dev
  # command line, formats, tests
  libcli11-dev nlohmann-json3-dev libstb-dev libgtest-dev libgmock-dev libbenchmark-dev
  # renderer: GL loading, headless EGL on Mesa (llvmpipe), window, ray-traced reference
  libepoxy-dev libegl-dev libegl-mesa0 libgl1-mesa-dri libglfw3-dev libembree-dev
  # benchmark peers
  libbullet-dev
  # bench's figures: tools/plot_bench.py draws them with matplotlib
  python3-matplotlib
)
# The Khronos glTF-Validator runs on Node.js (scripts/install-gltf-validator.sh installs the
# npm package); a machine that already has node and npm keeps its own.
if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  packages+=(nodejs npm)
fi

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} > 0)); then
  if [[ $(id -u) -ne 0 ]]; then
    echo "shadowkit: missing Debian packages: ${missing[*]}" >&2
    echo "shadowkit: install them with: sudo apt-get install ${missing[*]}" >&2
    exit 1
  fi
  echo "shadowkit: installing ${#missing[@]} Debian packages: ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
