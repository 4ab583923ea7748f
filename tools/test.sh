#!/usr/bin/env bash
# The whole test suite, as README's test command and CI (.ci/run) run it on a fresh clone.
# `cargo test --workspace` alone is the quick core suite.
set -euo pipefail
cd "$(dirname "$0")/.."
# CI's disk is shared and has been seen with under 1 GB free: say how much there is, and build
# without incremental caches (they are half a fresh test build's 6.7 GB and only help rebuilds).
df -h . | tail -1 | awk '{print "disk: " $4 " free of " $2}'
export CARGO_INCREMENTAL="${CARGO_INCREMENTAL:-0}"
cargo test --workspace --locked
# The examples, which `cargo test` does not run: the paper case built in code (it must print the
# paper's table digits) and a controller written outside the library, plugged into the simulator.
for example in paper_in_code own_controller; do
  echo "example $example:"
  cargo run --locked --profile test -q -p frenet-sim --example "$example"
done
# The Python package (crates/frenet-py): a venv, the package built by pip, pytest against Pinocchio and the CLI.
bash tools/test-python.sh
# Sweeps on a cluster: the sbatch script against a real single-node Slurm (installed from
# Debian's packages if missing; needs root), and the Kubernetes manifest's structure (no cluster).
cargo build --locked --profile test -q -p frenet-cli --bin frenet
bash tools/test-slurm.sh target/debug/frenet
# The C ABI from C: examples/torque_cycle.c built with cc against the static and shared library,
# run for 3 s at 1 kHz against `frenet arm-sim --udp` on loopback (docs/realtime.md).
bash tools/test-capi.sh target/debug/frenet
# The 3D replay in headless Chromium (installed from Debian's packages if missing; needs root):
# the tip the page computes from q equals timeseries.csv's p to 1e-6 m (docs/view.md).
bash tools/test-browser.sh target/debug/frenet
python3 -c 'import yaml' 2>/dev/null || python3 -m pip install -q pyyaml
python3 tools/check-k8s-job.py deploy/k8s/sweep-job.yaml
