# The grasping experiment (paper §VI-B; predictor/validation/README.md "The grasping experiment"):
# a 0.5 kg bottle in the hand's path, off where the robot believes it, grasped by each
# controller on the same trials. Paths are relative to this file; every key but the three
# files is optional and the values below are the defaults. `base: FILE` starts from another
# grasp scenario and changes only the keys given (config/scenarios/grasp_bottle_noise_only.yaml).
name: grasp_bottle
robot: ../robots/builtin.yaml            # the true robot (the mirror's gets link-offset errors)
objects: ../scenes/grasp_bottle.yaml     # the table and the bottle at its nominal pose
service: ../service.yaml                 # generators, fusion, confidence (its objects: this world's)
object:                                  # the object grasped: a moving rigid body
  name: bottle
  mass: 0.5                              # kg (inertia from its shape)
  friction: 0.4                          # Coulomb, against the table (PET on wood)
  grip_friction: 0.8                     # Coulomb, against the hand (rubber pads)
  grasp_height: 0.10                     # m above its base where the hand aims (its middle)
  lateral: 0.02                          # m: true position = nominal + U(±lateral) across the approach
  depth: 0.02                            #    + U(±depth) along it, drawn per trial
  off_centre: [0.03, 0.06]               # m: as in the paper, believed off the hand's path: perception's
                                         # estimate = truth + the noise below + U(0.03, 0.06) across the
                                         # approach, either side ([0, 0]: the noise alone)
approach: [1, 0, 0]                      # horizontal direction of the hand's approach (world)
home: {joint2: 0.5, joint4: 1.5}         # IK seed (rad)
trials: 50                               # per seed
max_seeds: 100                           # seeds one run may have
max_trials: 1000                         # trials per seed one run may have
settle: 0.1                              # s at rest first; the F/T is tared at its end
max_time: 25.0                           # s a trial may last before it is a failure
ik_rate: 100                             # Hz of the arm's inverse kinematics (the robot's own model)
detection_threshold: 1.0                 # N: the F/T generator's contact threshold here (the bottle slides at 2 N, under the validation's 3 N)
noise:                                   # the validation's sensors (predictor/validation/README.md "Sensors")
  force_sigma: 0.2
  torque_sigma: 0.01
  force_bias_drift: 0.05
  encoder_sigma: 0.001
  tactile_rate: 100
  depth_rate: 30
  depth_delay: 0.04
mirror_errors:                           # what the robot believes, per trial
  link_offset: 0.002                     # m, U(±) per axis on every joint origin (per seed)
  object_position_sigma: 0.02            # m per axis: the believed bottle = true + N(0, 2 cm)
  object_rotation_sigma_deg: 2.0         # per axis
controller:                              # the grasp primitive (predictor/grasp/README.md "Rules")
  palm_link: palm
  grasp_point: [-0.007, 0, 0.07]         # in the palm: between the fingers at the palm face
  palm_depth: 0.035                      # m: a contact no deeper than this beyond it is on the palm side
  centred: 0.02                          # m: a smaller correction is not made; the hand closes
  palm_centred: 0.025                    # m: a palm-side contact further off the axis: correct by it
  speed: 0.03                            # m/s guarded approach
  move_speed: 0.04                       # m/s of a correction (back off and shift)
  standoff: 0.14                         # m before the believed front where the approach starts (the open fingers reach 9 cm ahead)
  overshoot: 0.03                        # m past the believed front: nothing felt, close there
  grasp_depth: -0.02                     # m from the believed front where open loop closes
  back_off: 0.02                         # m backed off before a correction
  max_corrections: 3                     # then the next contact closes the hand where it is
  open: -1.0                             # rad of each actuated finger joint while approaching
  closed: 2.0                            # rad: the most a finger is commanded to close
  close_speed: 1.5                       # rad/s
  finger_stiffness: 5.0                  # N·m/rad of the fingers' position control (the simulated hand's)
  close_time: 1.0                        # s of closing before the lift
  lift: 0.05                             # m
  lift_time: 2.0                         # s
  hold_time: 2.0                         # s held up
  lift_gain: 2.0                         # 1/s: the lift's height error integrated (the load sags the arm)
  fingers:                               # actuated joint, coupled joint (× coupling), squeeze (N·m)
    - {joint: finger1_proximal_joint, coupled: finger1_distal_joint, coupling: 0.5, squeeze: 1.0}
    - {joint: finger2_proximal_joint, coupled: finger2_distal_joint, coupling: 0.5, squeeze: 1.0}
    - {joint: finger3_proximal_joint, coupled: finger3_distal_joint, coupling: 0.5, squeeze: 2.0}  # alone against the two
success:
  min_rise: 0.04                         # m above where it stood at the end of the hold
  max_slip: 0.01                         # m it may move in the hand during the hold
# controllers: omitted = the three below. {name, contacts (false: open loop), sources, simulator, refine}
controllers:
  - {name: open_loop, contacts: false}
  - {name: ft_only, sources: [ft]}
  - {name: fused, sources: [ft, tactile, range, finger, motion], simulator: sampled, refine: true}
