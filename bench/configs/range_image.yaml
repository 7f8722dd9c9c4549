# Range-image ground + range-image clustering, as before issue 4's remnant stage (BENCHMARK.md).
ground: range-image
cluster: range-image
remnants_enabled: false
