#!/usr/bin/env bash
# Build the Python package `meha` (crates/meha-py) into a local .venv and run its pytest
# suite. Needs only Rust and Python 3: the venv and every Python dependency are created here.
# Called by .ci/test; a person runs it unchanged (`bash .ci/python.sh`).
set -euo pipefail
cd "$(dirname "$0")/.."
root="$PWD"

step() { printf '\n==> %s\n' "$*"; }

PYTHON="${PYTHON:-python3}"
if [ ! -x .venv/bin/python ]; then
    step "create .venv ($("$PYTHON" --version 2>&1))"
    "$PYTHON" -m venv .venv
fi
# shellcheck disable=SC1091
source .venv/bin/activate
export PYO3_PYTHON="$root/.venv/bin/python"

step "pip install the build and test dependencies"
python -m pip install --quiet --disable-pip-version-check --upgrade pip
# playwright drives Debian's chromium for tests/browser (its own browser downloads are
# never used: `playwright install` is not run).
python -m pip install --quiet --disable-pip-version-check \
    "maturin>=1.16,<2" numpy pandas pytest "dask[distributed]" matplotlib mypy "playwright>=1.50,<2"

if ! command -v chromium >/dev/null 2>&1; then
    step "apt-get install chromium (for the report's browser test)"
    if [ "$(id -u)" -eq 0 ]; then
        apt-get update -qq
        DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium
    else
        sudo apt-get update -qq
        sudo DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium
    fi
fi

step "build the CLI the tests compare against (cargo build --release -p meha-explore)"
cargo build --release --locked -p meha-explore
export MEHA_EXPLORE_BIN="$root/target/release/meha-explore"

step "maturin develop --release (crates/meha-py)"
(cd crates/meha-py && maturin develop --release --locked --quiet)

step "pytest crates/meha-py/tests tests/browser (report.html in headless chromium)"
set +e
python -m pytest crates/meha-py/tests tests/browser -p no:cacheprovider -ra
status=$?
set -e
if [ "$status" -eq 5 ]; then
    echo "error: pytest collected no tests in crates/meha-py/tests tests/browser" >&2
    exit 1
fi
exit "$status"
