# The prediction service on the built-in robot and scene. Paths are relative to this file.
robot: robots/builtin.yaml         # robot config (or a URDF)
objects: scenes/builtin_objects.yaml   # objects in the mirror ("" for none)
generators: generators.yaml        # generator parameters ("" for defaults)
fusion: service_fusion.yaml       # integrator + condenser (the `contactfusion fuse` format)
simulator: sampled                 # sampled | mean_pose | off
inside_robot_margin: 0.005         # Null inside the robot's spheres shrunk by this (m); 0: off
null_seen_through: true            # Null where the latest depth image sees through
