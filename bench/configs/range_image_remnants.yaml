# Range-image ground + range-image clustering with the default's ground remnants (BENCHMARK.md).
ground: range-image
cluster: range-image
remnants_enabled: true
