#!/usr/bin/env bash
# Creates .venv with Python 3.13 and the pinned packages; idempotent.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
venv="$root/.venv"
stamp="$venv/.installed-$(sha1sum "$root/requirements.txt" | cut -c1-12)"
[ -f "$stamp" ] && exit 0

works() {  # a pyenv shim exists even where it cannot run 3.13, so try each candidate
  "$1" -c 'import sys; sys.exit(sys.version_info[:2] != (3, 13))' >/dev/null 2>&1
}
find_python() {
  local c r
  for c in "${OVTIGRE_PYTHON:-}" "$(command -v python3.13 2>/dev/null)"; do
    [ -n "$c" ] && works "$c" && { echo "$c"; return; }
  done
  if command -v pyenv >/dev/null 2>&1; then
    r="$(pyenv root)"
    for c in "$r"/versions/3.13*/bin/python3.13; do [ -x "$c" ] && works "$c" && { echo "$c"; return; }; done
  fi
  for c in "$HOME"/.pyenv/versions/3.13*/bin/python3.13; do [ -x "$c" ] && works "$c" && { echo "$c"; return; }; done
  return 1
}
py="$(find_python)" || {
  echo "ovtigre: Python 3.13 is needed (bpy 5.3 is built for it)." >&2
  echo "  Install it (e.g. 'pyenv install 3.13') or set OVTIGRE_PYTHON=/path/to/python3.13." >&2
  exit 1
}
echo "ovtigre: creating $venv with $py" >&2
rm -rf "$venv"
"$py" -m venv "$venv"
"$venv/bin/python" -m pip install --quiet --upgrade pip
"$venv/bin/python" -m pip install --quiet -r "$root/requirements.txt"
ln -sfn "$root" "$venv/ovtigre-src" 2>/dev/null || true
touch "$stamp"
