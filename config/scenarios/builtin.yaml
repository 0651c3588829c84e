# The validation experiment on the built-in robot and scene (../../README.md "Validation";
# the experiment is described in predictor/validation/README.md). Paths are relative to this file. Every key but the four
# files and the targets is optional; the values below are the contract's defaults.
name: builtin
robot: ../robots/builtin.yaml          # the true robot (the mirror's gets link-offset errors)
objects: ../scenes/builtin_objects.yaml  # the true world: objects at their true poses, fixed
service: ../service.yaml               # what watches it: generators, fusion, mirror objects
max_seeds: 100                         # seeds one `validate --seeds A-B` run may have
targets:            # objects touched; `directions: N` generates N approach directions (3 elevations ×
                    # azimuths over ±azimuth_span_deg/2 around +x, default 120), or `approaches:
                    # [[x, y, z], ...]` lists the motion directions; aim_height overrides protocol's
  - {object: box, directions: 15}
  - {object: cylinder, directions: 15, azimuth_span_deg: 60, aim_height: 0.7}   # between the others, short
  - {object: sprayer, directions: 15}
noise:                                 # sensor noise (predictor/validation/README.md "Sensors")
  force_sigma: 0.2                     # N
  torque_sigma: 0.01                   # N·m
  force_bias_drift: 0.05               # N/√s random walk
  encoder_sigma: 0.001                 # rad
  tactile_rate: 100                    # Hz
  tactile_kernel: 0.002                # m, Gaussian spread of each contact's pressure
  tactile_noise: 0.01                  # of full scale (the generator's threshold is 5 %)
  tactile_full_scale_force: 2.0        # N on one taxel for a full-scale reading
  depth_rate: 30                       # Hz
  depth_delay: 0.04                    # s from capture to delivery
  depth_lateral_px: 0.8                # px
  depth_max_incidence_deg: 75          # steeper surfaces give no depth
  depth_max_range: 5.0                 # m
mirror_errors:
  link_offset: 0.002                   # m, U(±) per axis on every joint origin
  object_position_sigma: 0.02          # m per axis (the paper's N(0, 2 cm))
  object_rotation_sigma_deg: 2.0       # per axis
protocol:
  speed: 0.02                          # m/s guarded move
  standoff: 0.03                       # m before the surface the mirror expects (backed off when in contact)
  overshoot: 0.04                      # m past it: then the touch is dropped
  settle: 0.1                          # s at rest first; the F/T is tared at its end
  hold: 0.2                            # s held after the stop (end of the touch window)
  gap: 1.0                             # s between touches
  tool_link: palm
  tool_point: [0, 0, 0.2]              # the point moved along the approach (near the fingertips)
  aim_height: 0.5                      # aim at this fraction of the object's height, centred
  posture: {finger1_proximal_joint: 0.5, finger2_proximal_joint: 0.5, finger3_proximal_joint: 0.5,
            finger1_distal_joint: 0.3, finger2_distal_joint: 0.3, finger3_distal_joint: 0.3}
  home: {joint2: 0.5, joint4: 1.5}     # IK seed (rad)
  region_distance: 0.015               # m: ground-truth points this close form one region
  detect_radius: 0.05                  # m: a contact this close detects the touch
  min_region_force: 0.05               # N: lighter ground-truth regions are ignored
# rows: omitted = the contract's nine (Tactile, Force paper_lines, Force line_of_action, Range,
# Finger pose, All, All + Simulator mean_pose, All + Simulator sampled, + Refinement). A row is
# {name, sources: [ft, tactile, range, finger, motion], force_method, simulator, refine}.
