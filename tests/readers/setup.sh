#!/usr/bin/env bash
# Installs the readers the file-format tests use: a Python virtual environment with ASE, OVITO
# and MDAnalysis from PyPI (pinned), and ParaView's pvbatch from Debian's packages. Prints the
# environment the test suite reads (`eval "$(bash tests/readers/setup.sh)"` sets it).
#   VENV=DIR (default .venv-readers)
set -euo pipefail
cd "$(dirname "$0")/../.."
VENV=${VENV:-.venv-readers}
if [ ! -x "$VENV/bin/python" ]; then
    python3 -m venv "$VENV" >&2
fi
"$VENV/bin/pip" install --quiet --disable-pip-version-check \
    ase==3.30.0 ovito==3.17.2 MDAnalysis==2.11.0 numpy==2.4.6 >&2
if ! command -v pvbatch >/dev/null; then
    if [ "$(id -u)" = 0 ]; then sudo=""; else sudo="sudo"; fi
    $sudo apt-get update -q >&2
    DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends paraview python3-paraview >&2
fi
echo "export VIBROBED_READERS_PYTHON=$(pwd)/$VENV/bin/python"
echo "export VIBROBED_PVBATCH=$(command -v pvbatch)"
