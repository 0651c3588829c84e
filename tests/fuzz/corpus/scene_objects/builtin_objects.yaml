# The built-in scene around the built-in robot (config/robots/builtin.yaml): the table and the
# paper's three objects (§VI-A), fixed on the table. Each object is exactly one of
# mesh (path relative to this file, optional mesh_scale), box [x, y, z], cylinder
# [radius, length] or sphere (radius); pose {xyz, rpy} places its frame in the world;
# environment: true marks benign permanent geometry (never a contact target).
allowed_paths: [../../meshes]   # folders meshes may come from besides this file's own
objects:
  - name: table
    box: [0.8, 1.0, 0.05]
    pose: {xyz: [0.75, 0.0, 0.725], rpy: [0, 0, 0]}
    environment: true
  - name: box
    mesh: ../../meshes/box.stl          # 8 x 12 x 20 cm, origin at the base centre
    pose: {xyz: [0.62, 0.24, 0.75], rpy: [0, 0, 0.3]}
  - name: cylinder
    mesh: ../../meshes/cylinder.obj     # r = 4 cm, h = 18 cm
    pose: {xyz: [0.68, 0.0, 0.75], rpy: [0, 0, 0]}
  - name: sprayer
    mesh: ../../meshes/sprayer.dae      # a sprayer bottle, 24.5 cm tall (DAE in mm, Y up)
    pose: {xyz: [0.62, -0.24, 0.75], rpy: [0, 0, -1.2]}
