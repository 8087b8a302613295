#!/usr/bin/env bash
# The Python environment of the peer benchmarks (bench/peer_pytreegrav.py): pytreegrav and what
# it pulls in (numba, llvmlite, numpy, scipy) from PyPI, pinned, installed once; a stamp records
# what was installed, so a second call installs nothing. scripts/bootstrap.sh peers calls it.
#   bench/make_peer_venv.sh [VENV_DIR]     (default build/peer-venv)
set -euo pipefail
cd "$(dirname "$0")/.."
venv=${1:-build/peer-venv}
requirements=("pytreegrav==1.5.0")
python=${SPH_PEER_PYTHON:-python3}
stamp_text="$("$python" -c 'import sys; print(sys.version.split()[0])') ${requirements[*]}"
stamp=$venv/sph-peer.stamp
if [ -f "$stamp" ] && [ "$(cat "$stamp")" = "$stamp_text" ] && [ -x "$venv/bin/python" ]; then
  echo "$venv"
  exit 0
fi
rm -rf "$venv"
mkdir -p "$(dirname "$venv")"
"$python" -m venv "$venv" || { echo "make_peer_venv: '$python -m venv' failed (Debian: apt-get install python3-venv)" >&2; exit 1; }
log=$venv.pip.log
if ! "$venv/bin/python" -m pip --disable-pip-version-check install --quiet "${requirements[@]}" >"$log" 2>&1; then
  echo "make_peer_venv: pip install ${requirements[*]} failed (log: $log):" >&2
  tail -n 20 "$log" >&2
  rm -rf "$venv"
  exit 1
fi
"$venv/bin/python" -c 'import pytreegrav' || { echo "make_peer_venv: pytreegrav does not import" >&2; rm -rf "$venv"; exit 1; }
printf '%s' "$stamp_text" >"$stamp"
echo "$venv"
