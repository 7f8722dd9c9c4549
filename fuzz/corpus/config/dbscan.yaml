cluster: dbscan
dbscan:
  eps_m: 0.5
  min_points: 4
ground: regionwise
