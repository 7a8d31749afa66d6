#!/usr/bin/env bash
# Runs weave from an installed tree that the build tree cannot help: `cmake --install` into a temporary
# prefix (mode install) or the .deb that CPack builds, extracted with dpkg-deb -x (mode deb); the tree is
# moved elsewhere, and every command runs from an unrelated folder with WEAVE_NO_BUILD_TREE=1.
# usage: installed_tree.sh install|deb BUILD_DIR HAVE_FIRMWARE(ON|OFF|MISSING) [PYTHON (when the module is built)]
set -euo pipefail
mode=$1 build=$2 have_firmware=$3 python=${4:-}

tmp=$(mktemp -d "${TMPDIR:-/tmp}/weave-installed-$mode.XXXXXX")
emulator=""
cleanup() {
  if [ -n "$emulator" ]; then kill "$emulator" 2>/dev/null || true; fi
  rm -rf "$tmp"
}
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
[ "$have_firmware" != MISSING ] || fail "arm-none-eabi-gcc or qemu-system-arm is not installed: run scripts/bootstrap"

# 1. The tree, made in one place and then moved: nothing may remember where it was made.
if [ "$mode" = install ]; then
  cmake --install "$build" --prefix "$tmp/made" > "$tmp/install.log"
  mv "$tmp/made" "$tmp/moved"
  prefix=$tmp/moved
else
  cpack --config "$build/CPackConfig.cmake" -G DEB -B "$tmp/pkg" > "$tmp/cpack.log" || { cat "$tmp/cpack.log"; fail "cpack"; }
  debs=("$tmp"/pkg/weave_*_amd64.deb)
  [ -f "${debs[0]}" ] || fail "no weave_<version>_amd64.deb in $(ls "$tmp/pkg")"
  dpkg-deb -I "${debs[0]}" > "$tmp/info"
  grep -q '^ Depends: .*libc6' "$tmp/info" || { cat "$tmp/info"; fail "dpkg-deb -I lists no computed dependencies"; }
  grep -q '^ Section: ' "$tmp/info" || fail "no Section"
  dpkg-deb -x "${debs[0]}" "$tmp/root"
  [ -f "$tmp/root/usr/share/doc/weave/copyright" ] || fail "no copyright file"
  grep -q 'GPL-3.0' "$tmp/root/usr/share/doc/weave/copyright" || fail "the copyright file lost the meshes' GPL note"
  prefix=$tmp/root/usr
fi
weave=$prefix/bin/weave
[ -x "$weave" ] || fail "no $weave"

# 2. Everything from an unrelated folder, the build tree's fallbacks off, no variable pointing anywhere.
unset WEAVE_STDLIB WEAVE_FIRMWARE
export WEAVE_NO_BUILD_TREE=1
mkdir "$tmp/elsewhere"
cd "$tmp/elsewhere"

"$weave" --version | grep -q '^weave [0-9]' || fail "--version"

# A recipe that imports "materials", from the installed examples: the same W-code as the build tree's weave.
cp "$prefix/share/doc/weave/examples/chart.weave" "$prefix/share/doc/weave/examples/chart.knit" .
"$weave" compile chart.weave -o out || fail "compile from the installed tree"
[ -s out/chart.wcode ] || fail "no out/chart.wcode"
WEAVE_NO_BUILD_TREE= "$build/weave" compile chart.weave -o expected > /dev/null
cmp out/chart.wcode expected/chart.wcode || fail "the installed weave's W-code differs from the build tree's"

# The Python module, installed under dist-packages, finds the stdlib installed beside it.
if [ -n "$python" ]; then
  PYTHONPATH="$prefix/lib/python3/dist-packages" "$python" -c \
    "import weave; [j] = weave.compile('chart.weave'); open('py.wcode', 'w').write(j.wcode)" || fail "python compile"
  cmp py.wcode out/chart.wcode || fail "the installed module's W-code differs from the CLI's"
fi

# The control: the same binary without its share/ finds no stdlib (so the one above came from share/).
mkdir -p "$tmp/lonely/bin"
cp "$weave" "$tmp/lonely/bin/weave"
if "$tmp/lonely/bin/weave" compile chart.weave -o lonely 2> lonely.err; then fail "a weave without share/ compiled"; fi
grep -q "cannot find the standard library: $tmp/lonely/share/weave/stdlib/prelude.weave is missing" lonely.err || { cat lonely.err; fail "control"; }

# The emulator: up, then a job run on it over its socket, then a clean stop.
start_emulator() {  # start_emulator SOCKET ARGS...: waits for the socket (the emulator exits on failure)
  local sock=$1; shift
  "$weave" mcu-emulator --socket "$sock" "$@" 2> "$sock.log" &
  emulator=$!
  while [ ! -S "$sock" ]; do
    kill -0 "$emulator" 2>/dev/null || { cat "$sock.log"; fail "mcu-emulator $* exited"; }
    sleep 0.05
  done
}
stop_emulator() {
  kill -TERM "$emulator"
  local rc=0
  wait "$emulator" || rc=$?
  emulator=""
  [ "$rc" = 0 ] || fail "mcu-emulator exited $rc on SIGTERM"
}
start_emulator "$tmp/native.sock" --native
"$weave" run out/chart.wcode --backend mcu --device "unix:$tmp/native.sock" --yes -q > run-native.txt || fail "run on the native emulator"
stop_emulator
if [ "$have_firmware" = ON ]; then
  [ -f "$prefix/share/weave/firmware/weave-fw-qemu.elf" ] || fail "no installed qemu image"
  # QEMU with the installed image (no --image): the default is found beside the binary.
  start_emulator "$tmp/qemu.sock"
  "$weave" run out/chart.wcode --backend mcu --device "unix:$tmp/qemu.sock" --yes -q > run-qemu.txt || fail "run on QEMU"
  stop_emulator
  if "$tmp/lonely/bin/weave" mcu-emulator --socket "$tmp/lonely.sock" 2> lonely-fw.err; then fail "lonely emulator ran"; fi
  grep -q "$tmp/lonely/share/weave/firmware/weave-fw-qemu.elf" lonely-fw.err || { cat lonely-fw.err; fail "control (firmware)"; }
fi

# The manual and the completion, as installed.
MANWIDTH=100 man -P cat -l "$prefix/share/man/man1/weave-compile.1" > man.txt 2> man.err || { cat man.err; fail "man -l"; }
grep -q -- '--stdlib' man.txt || fail "weave-compile(1) has no --stdlib"
MANWIDTH=100 man -P cat -l "$prefix/share/man/man1/weave.1" | grep -q 'mcu-emulator' || fail "weave(1) lists no mcu-emulator"
bash -c "source '$prefix/share/bash-completion/completions/weave'; complete -p weave" > complete.txt
grep -q -- '-F _weave weave' complete.txt || { cat complete.txt; fail "complete -p weave"; }
echo "ok: $mode tree at $prefix"
