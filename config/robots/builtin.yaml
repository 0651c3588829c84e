# The built-in robot: a PA10-like 7-DOF arm on a torso with a wrist F/T sensor and a head
# depth camera (arm.urdf), and a Barrett-like three-finger hand (hand.urdf) composed on the
# F/T sensor's hand side. Generated geometry: meshes/generate_builtin.py.
# Keys (all lengths m, angles rad; a pose is {xyz: [x, y, z], rpy: [roll, pitch, yaw]}):
robot:
  urdfs:                          # the first is the root; later ones attach to a link
    - file: builtin/arm.urdf
    - file: builtin/hand.urdf
      attach_to: ft_sensor        # parent link in the robot built so far
      offset: {xyz: [0, 0, 0], rpy: [0, 0, 0]}   # hand root (palm) in the parent link
      joint_name: hand_mount      # the fixed joint created
  base_pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]}     # root link (torso) in the world
  package_paths: []               # extra folders for package:// mesh URIs
  allowed_paths: []               # further folders meshes may come from (besides the URDFs' own and the package paths)
  max_mesh_triangles: 2000000     # per mesh file; a larger one is refused (a file > 200 B per triangle unread)
  force_torque:                   # sensor frame S on a link; wrench = environment on hand, in S
    link: ft_sensor
    pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]}
  tactile_pads:                   # pad frame: centred, x along columns, y along rows, z outward
    - {name: pad1, link: finger1_distal, pose: {xyz: [-0.009, 0, 0.03], rpy: [0, -1.5707963267948966, 0]},
       rows: 6, cols: 14, pitch: 0.0034, full_scale: 1.0}
    - {name: pad2, link: finger2_distal, pose: {xyz: [-0.009, 0, 0.03], rpy: [0, -1.5707963267948966, 0]},
       rows: 6, cols: 14, pitch: 0.0034, full_scale: 1.0}
    - {name: pad3, link: finger3_distal, pose: {xyz: [-0.009, 0, 0.03], rpy: [0, -1.5707963267948966, 0]},
       rows: 6, cols: 14, pitch: 0.0034, full_scale: 1.0}
  depth_camera:                   # optical frame: z forward, x right, y down; pinhole (px)
    link: head_camera
    pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]}
    width: 320
    height: 240
    fx: 262.5
    fy: 262.5
    cx: 159.5
    cy: 119.5
    # m per axis: one offset common to every touch between where the kinematics puts the hand
    # and where this camera sees things. 0 here: the joint origins' model below carries the
    # hand's error touch by touch instead (one common offset of 4 mm, σ = 2 mm · √(11/3) for the
    # 11 perturbed joints between palm and camera, measured worse; README, "Surprise and
    # refinement"). A robot without a model of its joint origins sets this instead.
    hand_eye_sigma: 0
  # m per axis (1σ): how far each joint origin may be from the real robot's; the refinement then
  # weighs each touch by those errors carried through its own configuration. The validation's
  # mirror has every joint origin off by U(±2 mm) per axis: σ = 2 mm / √3.
  joint_origin_sigma: 0.00115
  compliant_joints:               # passive joints and their stiffness (N·m/rad)
    - {joint: finger1_distal_joint, stiffness: 0.5}
    - {joint: finger2_distal_joint, stiffness: 0.5}
    - {joint: finger3_distal_joint, stiffness: 0.5}
