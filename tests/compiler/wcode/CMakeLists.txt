# tests/compiler/wcode: tests of compiler/wcode.
