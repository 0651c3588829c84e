# contactfusion sensor hypothesis generators (paper §IV–V). Every key is optional; the values
# below are the defaults. Units: m, N, N·m, s, rad (angles in degrees where the key says so).
# Input conventions (README "Output contract" and predictor/generators/README.md): a wrench is what the environment exerts on the hand, in the
# F/T sensor frame about its origin; depth images are float metres along the optical axis
# (0 or NaN = invalid), pinhole intrinsics from the robot config; joint states by name.

force_torque:                 # single-contact (Σ p = 1 over voxels), Regular, gating
  method: line_of_action      # line_of_action (exact line ∩ hand surface) | paper_lines (Eq. 7)
  detection_threshold: 3.0    # N: contact when the compensated force reaches this
  force_noise: 0.2            # σ_f (N): sizes the line-of-action neighbourhood
  torque_noise: 0.01          # σ_τ (N·m)
  surface_distance: 0.005     # paper_lines: keep line points this close to the hand (m)
  filter_window: 0.01         # s: mean of the compensated wrenches over this window (0: none)
  gravity: [0, 0, -9.81]      # world gravity for the hand-weight compensation (m/s²)

tactile:                      # multi-contact, Eq. 4 with the pad's full_scale as floor
  threshold: 0.05             # sensor units: taxels below are ignored

range:                        # multi-contact, Eq. 5
  workspace_min: [0.2, -0.7, 0.7]   # world box kept (m)
  workspace_max: [1.3, 0.7, 1.8]
  robot_margin: 0.01          # points this close to the robot's spheres are the robot (m)
  near_distance: 0.05         # object points closer than this to the robot give hypotheses (m)
  lambda: 0.01                # distance at which p = 0.5 (m), the paper's value
  drop: 0.01                  # hypotheses with p <= drop are left out
  stride: 1                   # use every stride-th pixel
  scene_point_stride: 4       # every 4th pixel (each way) not the robot: what the camera sees of the
                              # objects, for the simulator's pose posterior (0: the points near the robot)
  object_motion: false        # the paper's object-motion cue (point-to-point ICP between images)
  motion_radius: 0.15         # object points this close to the robot enter the ICP (m)
  motion_threshold: 0.002     # translation that counts as motion (m)
  motion_boost: 0.5           # p <- 1 - (1 - p)(1 - boost) when the object moves along the hand

finger_pose:                  # single-contact per finger, uniform on the pushed side
  deflection_threshold: 0.005 # rad: compliant joint deflection from its reference (5σ of the encoders)
  reference_window: 0.1       # s: the reference is the mean of the readings over this long after a reset (0: the first reading)

motion_support:               # Support, binary (Eq. 3, 8)
  window: 0.05                # s: least-squares velocity window
  horizon: 0.05               # s: the hand is predicted this far ahead
  likelihood: 0.3             # the paper's weight
  min_speed: 0.002            # m/s: slower surface points give no Support
  max_angle_deg: 60           # surface normals within this angle of the motion
