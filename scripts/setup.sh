#!/usr/bin/env bash
# Installs what the project's commands need on a fresh machine: missing Debian
# packages, and the Python venv with the pinned packages of
# tests/crosstool/requirements.txt. Does nothing when all is in place.
set -euo pipefail
cd "$(dirname "$0")/.."

need=()
command -v nm >/dev/null 2>&1 || need+=(binutils)
command -v cc >/dev/null 2>&1 || need+=(gcc)
command -v valgrind >/dev/null 2>&1 || need+=(valgrind)
python3 -c 'import ensurepip, venv' >/dev/null 2>&1 || need+=(python3-venv)
# libcosimpy's bundled libcosimc.so links libatomic.so.1 (gcc usually brings it).
dpkg -s libatomic1 >/dev/null 2>&1 || need+=(libatomic1)
# bindgen of fmi-sys (rust-fmi's `fmi` crate, crates/crosscheck-rust-fmi) needs libclang.
dpkg -s libclang-dev >/dev/null 2>&1 || need+=(libclang-dev)
if [ ${#need[@]} -gt 0 ]; then
  echo "installing Debian packages: ${need[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq "${need[@]}"
fi

req=tests/crosstool/requirements.txt
if [ ! -x .venv/bin/python ] || ! cmp -s "$req" .venv/requirements.installed; then
  echo "setting up .venv from $req"
  python3 -m venv .venv
  .venv/bin/pip install -q --disable-pip-version-check -r "$req"
  cp "$req" .venv/requirements.installed
fi
