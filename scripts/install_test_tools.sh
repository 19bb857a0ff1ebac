#!/usr/bin/env bash
# Usage: scripts/install_test_tools.sh
# Installs the third-party tools the later steps of scripts/test.sh use,
# each only when missing, so that test.sh can run this in the background
# while cargo compiles (the installs wait on the network and the disk, the
# builds on the CPU): fmpy and matplotlib in target/fmu-venv
# (scripts/fmu/venv.sh: the header test, the FMU checks and the fmpy
# examples), the Python package's pinned test requirements in
# target/python-venv (scripts/python/venv.sh --requirements-only), and
# Debian's chromium and Node.js (scripts/view/install_browser.sh). Every
# step that uses a tool still installs it itself when it is missing, so
# each of those scripts also runs on its own.
set -euo pipefail
cd "$(dirname "$0")/.."

./scripts/fmu/venv.sh "fmpy=fmpy==0.3.32" "matplotlib=matplotlib==3.11.2" >/dev/null
./scripts/python/venv.sh --requirements-only >/dev/null
./scripts/view/install_browser.sh
echo "test tools installed in ${SECONDS} s"
