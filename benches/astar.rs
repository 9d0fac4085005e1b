//! Criterion benchmarks of A* and map loading.

fn main() {}
