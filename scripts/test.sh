#!/usr/bin/env bash
# Sets up lintel and runs the whole test suite (GoogleTest through ctest). Builds lintel and
# the test programs (not the benchmarks).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh all
# Test-only data from the Debian archive: visp-images-data (~75 MB; real and rendered AprilTag
# images with reference corners and poses, tests/groundtruth/test_tag_detector.cpp) and
# python3-onnx (~2 MB; the detect tests write their small ONNX models with it,
# tests/detect/make_onnx_models.py).
test_packages=(visp-images-data python3-onnx)
for package in "${test_packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    sudo=""
    if [ "$(id -u)" -ne 0 ]; then sudo="sudo"; fi
    $sudo apt-get update -qq
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "$package"
  fi
done
ctest --test-dir build --output-on-failure -j"${LINTEL_JOBS:-2}" --timeout 600
