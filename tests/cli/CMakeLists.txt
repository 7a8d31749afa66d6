# tests/cli: end-to-end tests of the weave executable.
