#!/usr/bin/env bash
# Creates a virtual environment with the pinned packages; idempotent.
#   bootstrap.sh                      .venv, Python 3.13, requirements.txt
#   bootstrap.sh VENV PYVER REQS      e.g. .venv-bpy42 3.11 requirements-bpy42.txt
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
venv="$root/${1:-.venv}"
pyver="${2:-3.13}"
reqs="$root/${3:-requirements.txt}"
stamp="$venv/.installed-$(sha1sum "$reqs" | cut -c1-12)"
[ -f "$stamp" ] && exit 0

works() {  # a pyenv shim exists even where it cannot run that version, so try each candidate
  "$1" -c "import sys; sys.exit(sys.version_info[:2] != tuple(map(int, '$pyver'.split('.'))))" >/dev/null 2>&1
}
find_python() {
  local c r
  [ "$pyver" = "3.13" ] && [ -n "${OVTIGRE_PYTHON:-}" ] && works "$OVTIGRE_PYTHON" && { echo "$OVTIGRE_PYTHON"; return; }
  c="$(command -v "python$pyver" 2>/dev/null || true)"
  [ -n "$c" ] && works "$c" && { echo "$c"; return; }
  if command -v pyenv >/dev/null 2>&1; then
    r="$(pyenv root)"
    for c in "$r"/versions/"$pyver"*/bin/python"$pyver"; do [ -x "$c" ] && works "$c" && { echo "$c"; return; }; done
  fi
  for c in "$HOME"/.pyenv/versions/"$pyver"*/bin/python"$pyver"; do [ -x "$c" ] && works "$c" && { echo "$c"; return; }; done
  return 1
}
py="$(find_python)" || {
  echo "ovtigre: Python $pyver is needed (for the bpy pinned in $(basename "$reqs"))." >&2
  echo "  Install it (e.g. 'pyenv install $pyver') or, for 3.13, set OVTIGRE_PYTHON=/path/to/python3.13." >&2
  exit 1
}
free_gib() { df -Pk "$root" | awk 'NR == 2 { printf "%.1f", $4 / 1048576 }'; }
# A full disk makes venv's ensurepip or pip fail with a message that does not say so.
trap 'echo "ovtigre: setting up $venv failed; $(free_gib) GiB are free on its disk, and it needs about 2 GiB." >&2' ERR
echo "ovtigre: creating $venv with $py ($(free_gib) GiB free)" >&2
rm -rf "$venv"
"$py" -m venv "$venv"
"$venv/bin/python" -m pip install --quiet --upgrade pip
"$venv/bin/python" -m pip install --quiet -r "$reqs"
touch "$stamp"
