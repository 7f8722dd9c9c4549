# The default before issue 4's borrowed ground planes (session of 2026-12-15, morning).
regionwise:
  borrow_neighbour_ground: false
