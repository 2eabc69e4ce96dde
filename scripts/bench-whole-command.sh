#!/usr/bin/env bash
# The whole `setback round` command against Open CASCADE, side by side in
# one run (scripts/bench_whole_command.py): installs Open CASCADE's wheel
# (PyPI cadquery-ocp-novtk) into a virtual environment, builds the release
# binaries, then prints the table of docs/performance.md.
#
#   bash scripts/bench-whole-command.sh [--radius R] [--tolerance T] [MODEL ...]
#
# SETBACK_BENCH_VENV names the environment (default: a temporary one).
set -euo pipefail
cd "$(dirname "$0")/.."

venv="${SETBACK_BENCH_VENV:-}"
if [[ -z "$venv" ]]; then
  venv="$(mktemp -d)"
  trap 'rm -rf "$venv"' EXIT
fi
if [[ ! -x "$venv/bin/python" ]] || ! "$venv/bin/python" -c 'import OCP' 2> /dev/null; then
  python3 -m venv "$venv"
  if ! "$venv/bin/pip" install --quiet cadquery-ocp-novtk; then
    echo "bench-whole-command: could not install Open CASCADE (PyPI cadquery-ocp-novtk) into $venv" >&2
    exit 1
  fi
fi
cargo build --quiet --release -p setback-cli
cargo build --quiet --release -p setback-solid --example write_shape
t="${CARGO_TARGET_DIR:-target}"
"$venv/bin/python" scripts/bench_whole_command.py \
  --setback "$t/release/setback" --write-shape "$t/release/examples/write_shape" "$@"
