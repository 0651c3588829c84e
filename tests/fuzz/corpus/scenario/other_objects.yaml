# The validation experiment on three objects that the built-in scenario does not contain
# (config/scenes/other_objects.yaml): the check that nothing is tuned to the built-in objects.
# Every key but these is the built-in scenario's default (config/scenarios/builtin.yaml
# documents them all); the service's mirror knows the same objects as the world, at the
# noisy poses the protocol gives it.
name: other_objects
robot: ../robots/builtin.yaml
objects: ../scenes/other_objects.yaml
service: ../service.yaml
targets:
  - {object: carton, directions: 15}
  - {object: bottle, directions: 15, azimuth_span_deg: 60, aim_height: 0.6}   # between the others
  - {object: prism, directions: 15}
protocol:
  posture: {finger1_proximal_joint: 0.5, finger2_proximal_joint: 0.5, finger3_proximal_joint: 0.5,
            finger1_distal_joint: 0.3, finger2_distal_joint: 0.3, finger3_distal_joint: 0.3}
  home: {joint2: 0.5, joint4: 1.5}
