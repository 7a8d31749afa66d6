#!/usr/bin/env bash
# The CMake package from outside: install into a temporary prefix, check which headers it holds, configure and
# build tests/install/consumer against it, compile a recipe in-process (nothing written) and compare with the CLI's W-code.
# usage: consumer.sh BUILD_DIR [CXX_FLAGS] (CXX_FLAGS: the sanitizers of a sanitized build, for compile and link)
set -euo pipefail
build=$1 flags=${2:-}
here=$(cd "$(dirname "$0")" && pwd)
tmp=$(mktemp -d "${TMPDIR:-/tmp}/weave-consumer.XXXXXX")
trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$tmp/prefix" > "$tmp/install.log"
prefix=$tmp/prefix
for h in weave/pipeline/compile.hpp weave/lang/front_end.hpp weave/wcode/knit_map.hpp weave/runtime/plan.hpp weave/hal/machine.hpp; do
  [ -f "$prefix/include/$h" ] || fail "public header $h is not installed"
done
# Private headers (a target's src/) stay out: e.g. the analyser's and the page scripts'.
if find "$prefix/include" -name analyzer.hpp -o -name scripts.hpp | grep -q .; then fail "a private header is installed"; fi
[ -f "$prefix/lib/cmake/weave/weaveConfigVersion.cmake" ] || ls "$prefix"/lib*/cmake/weave/weaveConfigVersion.cmake > /dev/null || fail "no version file"

cmake -S "$here/consumer" -B "$tmp/consumer" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_CXX_FLAGS="$flags" -DCMAKE_EXE_LINKER_FLAGS="$flags" > "$tmp/configure.log" 2>&1 ||
  { cat "$tmp/configure.log"; fail "configuring the consumer"; }
cmake --build "$tmp/consumer" > "$tmp/build.log" 2>&1 || { cat "$tmp/build.log"; fail "building the consumer"; }

mkdir "$tmp/run"
cd "$tmp/run"
cp "$prefix/share/doc/weave/examples/chart.weave" "$prefix/share/doc/weave/examples/chart.knit" .
WEAVE_NO_BUILD_TREE=1 "$tmp/consumer/consumer" chart.weave chart > in-process.wcode || fail "the consumer's compile"
[ -z "$(ls -A | grep -v '^chart\.\(weave\|knit\)$\|^in-process\.wcode$')" ] || fail "the in-process compile wrote files: $(ls)"
"$build/weave" compile chart.weave -o cli > /dev/null
cmp in-process.wcode cli/chart.wcode || fail "the in-process W-code differs from the CLI's"
echo "ok: consumer built against $prefix"
