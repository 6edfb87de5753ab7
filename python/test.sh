#!/usr/bin/env bash
# The Python module's tests: builds `kiln` from this checkout into a virtual environment
# (pip install ./python, maturin as its build backend) and runs pytest on python/tests.
#   bash python/test.sh            VENV=dir to keep the environment elsewhere
set -euo pipefail
cd "$(dirname "$0")/.."
venv=${VENV:-target/python-venv}
if [ ! -x "$venv/bin/python" ]; then
    python3 -m venv "$venv"
fi
"$venv/bin/python" -m pip install --quiet --upgrade pip
"$venv/bin/python" -m pip install --quiet "./python[test]"
"$venv/bin/python" -m pytest -q python/tests
