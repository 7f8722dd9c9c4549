# The default preset without fragment adoption (for BENCHMARK.md's table).
fragments_enabled: false
