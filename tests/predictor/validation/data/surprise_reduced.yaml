# A reduced block of each case of config/scenarios/surprise.yaml, for CTest: a few touches
# each on the reduced validation scenario's world, sensors and protocol.
name: surprise_reduced
base: validation_reduced.yaml
pose_after: [1, 3]
cases:
  - name: unexpected
    kind: unexpected
    targets: [{object: cylinder, approaches: [[1, 0, 0], [0.866, 0, -0.5]], aim_height: 0.7}]
    mirror_errors: {unknown_to_mirror: [cylinder]}
  - name: missing
    kind: missing
    targets: [{object: cylinder, approaches: [[1, 0, 0], [0.866, 0, -0.5]], aim_height: 0.7}]
    mirror_errors: {absent_from_world: [cylinder]}
  - name: moved
    kind: moved
    targets: [{object: box, approaches: [[1, 0, 0], [0.866, 0, -0.5], [0.574, 0, -0.819]]}]
    mirror_errors: {moved: [box], moved_min: 0.05, moved_max: 0.05}
  - name: normal
    kind: normal
    targets: [{object: box, approaches: [[1, 0, 0], [0.866, 0, -0.5], [0.574, 0, -0.819]]}]
