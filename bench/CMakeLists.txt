# Benchmarks (not run by the test suite): see bench/README.md.
