//! Criterion benchmarks (filled in by the gait work).

fn main() {}
