#!/usr/bin/env bash
# The whole Lamella test suite on a fresh machine.
#
# Installs the third-party readers the tests use (Debian qpdf, poppler-utils, librsvg2-bin; a Python
# venv with cadquery/OCCT, ezdxf, numpy, shapely; the Khronos glTF validator from npm), cached in
# $LAMELLA_CACHE (default ~/.cache/lamella) so reruns are quick, checks that each one runs, then
# runs `cargo test` on the whole workspace. A validator that cannot be installed fails the run.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cache=${LAMELLA_CACHE:-$HOME/.cache/lamella}
mkdir -p "$cache"
log() { printf '[test.sh] %s\n' "$*"; }

# 1. Debian tools.
missing=()
for pair in qpdf:qpdf pdftoppm:poppler-utils rsvg-convert:librsvg2-bin; do
  command -v "${pair%%:*}" >/dev/null 2>&1 || missing+=("${pair#*:}")
done
if [ ${#missing[@]} -gt 0 ]; then
  log "installing Debian packages: ${missing[*]}"
  sudo=""
  [ "$(id -u)" = 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
qpdf --version >/dev/null
pdftoppm -v >/dev/null 2>&1
rsvg-convert --version >/dev/null

# 2. Python readers in a venv, rebuilt when the requirements change.
req="$root/tests/validators/requirements.txt"
venv="$cache/venv"
stamp="$venv/.requirements.sha256"
want=$(sha256sum "$req" | cut -d' ' -f1)
if [ ! -x "$venv/bin/python" ] || [ "$(cat "$stamp" 2>/dev/null)" != "$want" ]; then
  log "creating the validator venv in $venv (cadquery is large: about a minute)"
  rm -rf "$venv"
  python3 -m venv "$venv"
  "$venv/bin/pip" install -q --disable-pip-version-check -r "$req"
  echo "$want" >"$stamp"
fi
"$venv/bin/python" -c "import cadquery, ezdxf, numpy, shapely, OCP" \
  || { echo "[test.sh] the Python validators do not import" >&2; exit 1; }

# 3. The Khronos glTF validator.
npmdir="$cache/npm"
mkdir -p "$npmdir"
if ! cmp -s "$root/tests/validators/package.json" "$npmdir/package.json" \
  || [ ! -d "$npmdir/node_modules/gltf-validator" ]; then
  log "installing gltf-validator in $npmdir"
  cp "$root/tests/validators/package.json" "$npmdir/package.json"
  (cd "$npmdir" && npm install --no-audit --no-fund --loglevel=error >/dev/null)
fi
(cd "$npmdir" && node -e "require('gltf-validator').version()" >/dev/null) \
  || { echo "[test.sh] gltf-validator does not load" >&2; exit 1; }

export LAMELLA_PYTHON="$venv/bin/python"
export LAMELLA_NODE_MODULES="$npmdir/node_modules"
export LAMELLA_REQUIRE_VALIDATORS=1

# 4. The tests.
cd "$root"
log "cargo test --workspace -- --include-ignored"
cargo test --workspace -- --include-ignored
