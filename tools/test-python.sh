#!/usr/bin/env bash
# The Python package's tests: a venv (target/py-venv, reused when present), maturin, NumPy,
# pytest, Pinocchio (`pin`, pinned as for tools/pinocchio/), pandas, pyarrow and polars (the
# sweep table's readers) and MuJoCo (the independent plant of tests/test_mujoco.py) from PyPI; builds and
# installs crates/frenet-py (`pip install`, as a user would), builds the CLI the tests compare
# against, runs pytest. Needs Rust, CPython >= 3.9 with venv and pip, and PyPI.
set -euo pipefail
cd "$(dirname "$0")/.."
PYTHON=${PYTHON:-python3}
VENV=target/py-venv
if [ ! -x "$VENV/bin/python" ]; then
  "$PYTHON" -m venv "$VENV"
fi
"$VENV/bin/pip" install -q --disable-pip-version-check \
  maturin==1.16.0 pytest pandas pyarrow polars mujoco==4.2.0 -r tools/pinocchio/requirements.txt
export PATH="$PWD/$VENV/bin:$PATH"  # the maturin build backend runs `maturin` from PATH
# --locked: the package's own Cargo.lock (crates/frenet-py is not in the cargo workspace).
MATURIN_PEP517_ARGS="--locked" "$VENV/bin/pip" install -q --disable-pip-version-check \
  --no-build-isolation --force-reinstall --no-deps ./crates/frenet-py
cargo build --locked --profile test -q -p frenet-cli --bin frenet
# From the tests' directory, so that `import frenet` is the installed package.
cd crates/frenet-py
FRENET_CLI="$PWD/../../target/debug/frenet" "../../$VENV/bin/python" -m pytest -q tests
