# tests/compiler/passes: tests of compiler/passes.
