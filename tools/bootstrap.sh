#!/usr/bin/env bash
# Creates .venv with Python 3.13 and the pinned packages; idempotent.
set -euo pipefail
root="$(cd "$(dirname "$0")/.." && pwd)"
venv="$root/.venv"
stamp="$venv/.installed-$(sha1sum "$root/requirements.txt" | cut -c1-12)"
[ -f "$stamp" ] && exit 0

find_python() {
  for c in "${OVTIGRE_PYTHON:-}" python3.13; do
    [ -n "$c" ] && command -v "$c" >/dev/null 2>&1 && { command -v "$c"; return; }
  done
  if command -v pyenv >/dev/null 2>&1; then
    local r; r="$(pyenv root)"
    for p in "$r"/versions/3.13*/bin/python3.13; do [ -x "$p" ] && { echo "$p"; return; }; done
  fi
  for p in "$HOME"/.pyenv/versions/3.13*/bin/python3.13; do [ -x "$p" ] && { echo "$p"; return; }; done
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
