# Range-image ground + range-image clustering (BENCHMARK.md's table).
ground: range-image
cluster: range-image
