"""Benchmarks behind `switchsim bench …`: each measures and prints; none asserts."""
