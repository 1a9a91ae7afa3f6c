format: occ3d
grid:
  range: [0, -10, -2, 20, 10, 6]
  voxel_size: 0.2
  sensor_to_ego: [-1, -1.22464679915e-16, 0, 0, 1.22464679915e-16, -1, 0, 0, 0, 0, 1, 0]
