#!/usr/bin/env bash
# The Python package as a user installs it: a copy of the checkout, pip install into a venv with
# Debian's packages only (no index, no build isolation), then tests/python/installed_check.py
# from a folder outside both. The extension is built in BUILD_DIR (GYMSIM_BUILD_DIR), which the
# suite has already built, so nothing is compiled twice.
# usage: pip_test.sh BUILD_DIR SOURCE_DIR PYTHON
set -euo pipefail
build=$1 source=$2 python=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir "$work/src" "$work/elsewhere"
tar -C "$source" --exclude='./build*' --exclude=./.git -cf - . | tar -C "$work/src" -xf -
"$python" -m venv --system-site-packages "$work/venv"
(cd "$work/src" && GYMSIM_BUILD_DIR="$build" "$work/venv/bin/pip" install -q --no-build-isolation \
   --no-index --disable-pip-version-check .)
cd "$work/elsewhere"
"$work/venv/bin/python" "$source/tests/python/installed_check.py" "$work/venv"
