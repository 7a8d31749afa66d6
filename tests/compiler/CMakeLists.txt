# tests/compiler
