cluster: euclidean
euclidean:
  tolerance_m: 0.35
  min_points: 5
voxel_enabled: true
roi:
  box_min_m: [-40, -20, -3]
