# A second scene for the validation (config/scenarios/other_objects.yaml): the table and three
# objects of about the built-in ones' size but other shapes (meshes/generate_other_objects.py),
# in the built-in objects' places. Same format as builtin_objects.yaml.
allowed_paths: [../../meshes]   # folders meshes may come from besides this file's own
max_mesh_triangles: 2000000     # per mesh file; a larger one is refused
objects:
  - name: table
    box: [0.8, 1.0, 0.05]
    pose: {xyz: [0.75, 0.0, 0.725], rpy: [0, 0, 0]}
    environment: true
  - name: carton
    mesh: ../../meshes/carton.stl       # 7 x 9 x 22 cm with a gable top, origin at the base centre
    pose: {xyz: [0.62, 0.24, 0.75], rpy: [0, 0, -0.4]}
  - name: bottle
    mesh: ../../meshes/bottle.obj       # r = 3.5 cm, 23 cm tall with shoulder and neck
    pose: {xyz: [0.68, 0.0, 0.75], rpy: [0, 0, 0]}
  - name: prism
    mesh: ../../meshes/prism.stl        # hexagonal tin, circumradius 5 cm, 15 cm tall
    pose: {xyz: [0.62, -0.24, 0.75], rpy: [0, 0, 0.2]}
