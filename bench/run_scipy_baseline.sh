#!/usr/bin/env bash
# Side-by-side baseline: epicyclic's integrators against scipy.integrate.solve_ivp (RK45, Radau)
# on the same exported system, window and tolerances. Creates its own virtual environment.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/.." && pwd)"
venv="$here/.venv"
if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --upgrade pip
  "$venv/bin/pip" install --quiet numpy scipy
fi
(cd "$root" && cargo build --release -q -p epicyclic-cli)
exec "$venv/bin/python" "$here/scipy_baseline.py" --binary "$root/target/release/epicyclic" "$@"
