# A KUKA LBR iiwa with an Allegro hand (right) composed on its flange, a force-torque sensor
# between the two. Both URDFs are named by package: set the package path to the folder holding
# `kuka_iiwa/` and `allegro_hand/` (--package-path, CONTACTFUSION_PACKAGE_PATH or
# ROS_PACKAGE_PATH). Keys as in robots/builtin.yaml (lengths m, angles rad).
robot:
  urdfs:
    - file: package://kuka_iiwa/model.urdf
    - file: package://allegro_hand/allegro_hand_description_right.urdf
      attach_to: lbr_iiwa_link_7
      offset: {xyz: [0, 0, 0.05], rpy: [0, 0, 0]}     # hand base 5 cm beyond the flange
      joint_name: allegro_mount
  base_pose: {xyz: [0.15, 0, 0.75], rpy: [0, 0, 0]}  # at the table's edge
  force_torque:
    link: lbr_iiwa_link_7
    pose: {xyz: [0, 0, 0.045], rpy: [0, 0, 0]}
    wrench: applied_to_hand
