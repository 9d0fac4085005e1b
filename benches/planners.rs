//! Criterion benchmarks (filled in by the planners work).

fn main() {}
