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
bash scripts/install_packages.sh visp-images-data python3-onnx
# learn/ (docs/learn.md): Debian's CPU PyTorch, torchvision and OpenCV for Python (~340 MB
# installed, about a minute) for its unit tests and the training smoke test.
bash scripts/install_packages.sh python3-torch python3-torchvision python3-opencv
ctest --test-dir build --output-on-failure -j"${LINTEL_JOBS:-2}" --timeout 600
