format: wildocc-v1
grid:
  range: [-20, -10, -2, 0, 10, 6]
  voxel_size: 0.2
  sensor_to_ego: [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0]
