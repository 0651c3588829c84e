# The prediction service on the built-in robot and scene. Paths are relative to this file.
robot: robots/builtin.yaml         # robot config (or a URDF)
objects: scenes/builtin_objects.yaml   # objects in the mirror ("" for none)
generators: generators.yaml        # generator parameters ("" for defaults)
fusion: service_fusion.yaml       # integrator + condenser (the `contactfusion fuse` format)
confidence: confidence.yaml        # the contacts' confidence model ("" for none: every contact 0.5)
min_confidence: 0.5                # contacts less likely than this to be real are not reported (0: all)
require_felt: true                 # only contacts that F/T, tactile or finger deflection feel are reported
keep_strongest: true               # none confident enough: the strongest felt one is still reported
simulator: sampled                 # sampled | mean_pose | off
inside_robot_margin: 0.005         # Null inside the robot's spheres shrunk by this (m); 0: off
null_seen_through: true            # Null where the latest depth image sees through
sources: [ft, tactile, range, finger, motion]   # generators whose hypotheses are fused (the F/T always paces the cycles)
refine: true                       # refine an object's pose from three or more distinct touches
contacts_in_camera_frame: true     # a contact on a refined object moved by the kinematic error its touches estimated (where the camera sees it)
surprise_hold: 0.01                # s: an unexpected contact is a surprise once it held this long (one tactile period at 100 Hz); 0: at once
simulator_rate: 100                # Hz: simulator predictions (its Support looks 50 ms ahead)
motion_rate: 100                   # Hz: motion-support predictions (its Support looks 50 ms ahead too)
null_refresh_rate: 100             # Hz: stored entries re-checked against the moving robot interior
