# The default preset before issue 4's ground-remnant stage (for BENCHMARK.md's table).
remnants_enabled: false
