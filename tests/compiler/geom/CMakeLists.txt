# tests/compiler/geom: tests of compiler/geom.
