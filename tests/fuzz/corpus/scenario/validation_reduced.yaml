# The reduced validation scenario of the CTest case: the built-in world, one object, three
# approach directions (horizontal, 30° and 55° from above, straight ahead) and two rows — the
# F/T alone and the contract's All + Simulator (sampled) — so that it runs in seconds.
name: reduced
robot: ../../../../config/robots/builtin.yaml
objects: ../../../../config/scenes/builtin_objects.yaml
service: ../../../../config/service.yaml
targets:
  - {object: box, approaches: [[1, 0, 0], [0.866, 0, -0.5], [0.574, 0, -0.819]]}
noise:
  depth_rate: 30                       # the camera is on: the fused row is the contract's
protocol:
  posture: {finger1_proximal_joint: 0.5, finger2_proximal_joint: 0.5, finger3_proximal_joint: 0.5,
            finger1_distal_joint: 0.3, finger2_distal_joint: 0.3, finger3_distal_joint: 0.3}
  home: {joint2: 0.5, joint4: 1.5}
rows:
  - {name: "Force (line_of_action)", sources: [ft]}
  - {name: "Fused + Simulator", sources: [ft, tactile, range, finger, motion], simulator: sampled}
