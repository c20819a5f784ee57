#!/usr/bin/env bash
# The installed package as a user meets it: cmake --install into a temporary prefix, then
# examples/embed (its own CMake project: find_package(gymsim), gymsim::gymsim) configured, built
# and run from there, and the installed gymsim finding its installed models.
# usage: install_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1 source=$2
prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix/usr" > /dev/null
for f in bin/gymsim lib/libgymsim.so include/gymsim/embed.h lib/cmake/gymsim/gymsimConfig.cmake \
         lib/cmake/gymsim/gymsimConfigVersion.cmake share/gymsim/models/gymnast-grm1.xml; do
  [ -e "$prefix/usr/$f" ] || { echo "install_test: $f was not installed" >&2; exit 1; }
done
cmake -S "$source/examples/embed" -B "$prefix/example" -DCMAKE_PREFIX_PATH="$prefix/usr" > /dev/null
cmake --build "$prefix/example" > /dev/null
# the default scenario is the installed one; the source tree is not needed from here
out=$(cd "$prefix" && "$prefix/example/embed_example" \
      "$prefix/usr/share/gymsim/models/scenarios/ddfc-grm2-fast.xml" 120)
# the first line, without a pipe (head closing it early is a SIGPIPE under pipefail)
first=${out%%$'\n'*}
echo "$first"
[[ $first == *"converged after"* ]] || { echo "install_test: no convergence" >&2; exit 1; }
"$prefix/usr/bin/gymsim" --version
(cd "$prefix" && "$prefix/usr/bin/gymsim" run usr/share/gymsim/models/scenarios/composite-acrobot.xml \
   --duration 1 --out run > /dev/null)
[ -s "$prefix/run/summary.json" ] || { echo "install_test: the installed gymsim did not run" >&2; exit 1; }
