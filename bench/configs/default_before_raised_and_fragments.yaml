# The default preset as it was before the raised remnant radius and fragment adoption (for
# BENCHMARK.md's table).
fragments_enabled: false
remnants:
  raised_radius_m: 0
