# The surprise experiment's moved and normal cases (surprise.yaml) with the mirror's robot
# exact: its joint origins are the world's (link_offset 0), every other error as in the
# contract. What it measures: how much of refinement's shortfall against the depth posterior
# on objects the camera sees well is the robot's kinematic error (../../README.md, "Surprise
# and refinement"). `contactfusion surprise --scenario config/scenarios/surprise_exact_robot.yaml
# --seeds 1-5 --jobs 2`. The estimates drawn per seed are those of surprise.yaml.
name: surprise_exact_robot
base: builtin.yaml
max_seeds: 100
pose_after: [1, 3, 5, 10, 15]
cases:
  - name: moved
    kind: moved
    targets:
      - {object: box, directions: 6}
      - {object: cylinder, directions: 6, azimuth_span_deg: 60, aim_height: 0.7}
      - {object: sprayer, directions: 6}
    mirror_errors: {link_offset: 0, moved: [box, cylinder, sprayer], moved_min: 0.03, moved_max: 0.06}
  - name: normal
    kind: normal
    targets:
      - {object: box, directions: 15}
      - {object: cylinder, directions: 15, azimuth_span_deg: 60, aim_height: 0.7}
      - {object: sprayer, directions: 15}
    mirror_errors: {link_offset: 0}
