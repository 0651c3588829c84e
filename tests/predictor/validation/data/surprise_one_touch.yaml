# The smallest surprise run that still passes every case's code: one touch each. The
# sanitizer build runs it through the command (sanitizer.surprise_one_touch_per_case) in place
# of surprise_experiment_test, whose reduced block takes a quarter of an hour there.
name: surprise_one_touch
base: validation_reduced.yaml
pose_after: [1]
cases:
  - name: unexpected
    kind: unexpected
    targets: [{object: cylinder, approaches: [[1, 0, 0]], aim_height: 0.7}]
    mirror_errors: {unknown_to_mirror: [cylinder]}
  - name: missing
    kind: missing
    targets: [{object: cylinder, approaches: [[1, 0, 0]], aim_height: 0.7}]
    mirror_errors: {absent_from_world: [cylinder]}
  - name: moved
    kind: moved
    targets: [{object: box, approaches: [[1, 0, 0]]}]
    mirror_errors: {moved: [box], moved_min: 0.05, moved_max: 0.05}
  - name: normal
    kind: normal
    targets: [{object: box, approaches: [[1, 0, 0]]}]
