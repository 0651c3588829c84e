# A Franka Emika Panda with a wrist force-torque sensor at the flange and a depth camera fixed
# in the world, beside the table of config/scenes/builtin_objects.yaml.
# The URDF is named by package: set the package path to the folder holding `franka_panda/`
# (whose panda.urdf names its meshes package://meshes/...): --package-path DIR for inspect,
# or CONTACTFUSION_PACKAGE_PATH / ROS_PACKAGE_PATH (colon-separated) for every command.
# Keys as in robots/builtin.yaml (lengths m, angles rad).
robot:
  urdfs:
    - file: package://franka_panda/panda.urdf
  base_pose: {xyz: [0.2, 0, 0.75], rpy: [0, 0, 0]}   # on a pedestal at the table's edge
  force_torque:                   # a sensor between flange and hand: S on the flange frame
    link: panda_link8             # the hand = the links beyond it (panda_hand, both fingers)
    pose: {xyz: [0, 0, 0], rpy: [0, 0, 0]}
    wrench: applied_to_hand       # or measured_by_sensor: the driver reports the opposite sign
    # hand_mass: 0.73             # kg; overrides the URDF inertials beyond the sensor (many
    # hand_com: [0, 0, 0.06]      # URDFs carry placeholders: `contactfusion calibrate-ft`)
  depth_camera:                   # fixed in the world (no link): 1.5 m in front, looking at the table
    pose: {xyz: [1.5, 0, 1.45], rpy: [-2.196281, 0, 1.570796]}
    width: 320
    height: 240
    fx: 262.5
    fy: 262.5
    cx: 159.5
    cy: 119.5
