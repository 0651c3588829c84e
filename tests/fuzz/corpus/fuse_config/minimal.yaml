integrator:
  voxel_size: 0.005
