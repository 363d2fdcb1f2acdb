#!/usr/bin/env bash
# Create .venv at the repository root with the pinned requirements.
# Idempotent: does nothing when .venv is up to date with requirements.txt.
set -euo pipefail
cd "$(dirname "$0")/.."
stamp=.venv/.requirements.stamp
# The real maps whose licence does not allow redistribution (textures/README.md) are made here, on this machine,
# from Debian's stellarium-data when apt-get is there; without it the procedural maps stay. Never fails.
real_maps() {
  [ -f textures/local/jupiter.jpg ] && [ -f textures/local/saturn.jpg ] && return 0
  command -v apt-get >/dev/null 2>&1 && command -v dpkg-deb >/dev/null 2>&1 || {
    echo "bootstrap: no apt-get: Jupiter and Saturn keep their procedural maps" >&2; return 0; }
  if [ "$(id -u)" = 0 ]; then apt-get update -qq >/dev/null 2>&1 || true; fi
  .venv/bin/python scripts/make_textures.py --fetch-stellarium --only jupiter saturn >/dev/null ||
    echo "bootstrap: could not make the real Jupiter and Saturn maps; the procedural ones stay" >&2
  return 0
}
if [ -f "$stamp" ] && cmp -s requirements.txt "$stamp"; then
  real_maps
  exit 0
fi
PY=${PYTHON:-python3.11}
command -v "$PY" >/dev/null 2>&1 || PY=python3
if ! "$PY" -c 'import sys; assert sys.version_info[:2] == (3, 11)' 2>/dev/null; then
  echo "bootstrap: bpy 5.0.1 needs Python 3.11 (found: $("$PY" --version 2>&1))" >&2
  exit 1
fi
apt_install() {
  if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
    echo "bootstrap: installing system packages: $*" >&2
    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "$@" >/dev/null
  else
    echo "bootstrap: please install these system packages: $*" >&2
    return 1
  fi
}
if ! "$PY" -m venv .venv 2>/dev/null; then
  rm -rf .venv
  apt_install python3-venv
  "$PY" -m venv .venv
fi
.venv/bin/python -m pip install -q --upgrade pip >/dev/null 2>&1 || true
.venv/bin/python -m pip install -q -r requirements.txt
# bpy needs a few X11/GL client libraries that minimal Debian images lack.
if ! .venv/bin/python -c 'import bpy' >/dev/null 2>&1; then
  apt_install libx11-6 libxext6 libxrender1 libxxf86vm1 libxfixes3 libxi6 libxkbcommon0 \
    libsm6 libice6 libgl1 libegl1 libglx-mesa0 libgl1-mesa-dri
  .venv/bin/python -c 'import bpy'
fi
cp requirements.txt "$stamp"
real_maps
