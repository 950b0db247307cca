# Host tests (GoogleTest + CTest), Simbody reference, benchmarks.
