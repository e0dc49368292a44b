# Benchmarks (Google Benchmark) that print states/s and bytes per stored state.
