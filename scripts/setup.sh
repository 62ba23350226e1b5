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
# tests/isolate.rs signals a running tune with kill(1) (`command -v` would find the shell builtin).
[ -x /bin/kill ] || [ -x /usr/bin/kill ] || need+=(procps)
python3 -c 'import ensurepip, venv' >/dev/null 2>&1 || need+=(python3-venv)
# libcosimpy's bundled libcosimc.so links libatomic.so.1 (gcc usually brings it).
dpkg -s libatomic1 >/dev/null 2>&1 || need+=(libatomic1)
# bindgen of fmi-sys (rust-fmi's `fmi` crate, crates/crosscheck-rust-fmi) needs libclang.
dpkg -s libclang-dev >/dev/null 2>&1 || need+=(libclang-dev)
# The win64 FMU binaries (build.rs cross-compiles them with mingw-w64) and their
# tests under Wine (tests/windows.rs); Debian's wine64 puts its loader at
# /usr/lib/wine/wine64. Without recommends: no fonts, no X, no 32-bit Wine.
command -v x86_64-w64-mingw32-gcc >/dev/null 2>&1 || need+=(gcc-mingw-w64-x86-64)
norec=()
[ -x /usr/lib/wine/wine64 ] || command -v wine64 >/dev/null 2>&1 || norec+=(wine64)
if [ ${#need[@]} -gt 0 ] || [ ${#norec[@]} -gt 0 ]; then
  sudo=()
  if [ "$(id -u)" != 0 ]; then
    if command -v sudo >/dev/null 2>&1; then
      sudo=(sudo)
    else
      echo "not root and no sudo: install the Debian packages ${need[*]} and (with --no-install-recommends) ${norec[*]}" >&2
      exit 1
    fi
  fi
  export DEBIAN_FRONTEND=noninteractive
  echo "installing Debian packages: ${need[*]} ${norec[*]}"
  "${sudo[@]}" apt-get update -qq
  if [ ${#need[@]} -gt 0 ]; then
    "${sudo[@]}" apt-get install -y -qq "${need[@]}"
  fi
  if [ ${#norec[@]} -gt 0 ]; then
    "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${norec[@]}"
  fi
fi

# Rust's standard library for the win64 binaries.
win=x86_64-pc-windows-gnu
if ! rustc --print target-libdir --target "$win" 2>/dev/null | xargs -r test -d; then
  if command -v rustup >/dev/null 2>&1; then
    rustup target add "$win"
  else
    echo "no rustup: install the Rust standard library for $win to get win64 FMU binaries" >&2
    exit 1
  fi
fi

req=tests/crosstool/requirements.txt
if [ ! -x .venv/bin/python ] || ! cmp -s "$req" .venv/requirements.installed; then
  echo "setting up .venv from $req"
  python3 -m venv .venv
  .venv/bin/pip install -q --disable-pip-version-check -r "$req"
  cp "$req" .venv/requirements.installed
fi
