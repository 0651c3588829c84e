# Normal touches (surprise.yaml's case 4) of the three objects of other_objects.yaml: the
# refined pose against the depth posterior alone, and the contacts with and without refinement,
# on objects the built-in scenario does not contain. `contactfusion surprise --scenario
# config/scenarios/surprise_other_objects.yaml --seeds 1-5 --jobs 2`.
name: surprise_other_objects
base: other_objects.yaml
max_seeds: 100
pose_after: [1, 3, 5, 10, 15]
cases:
  - name: normal
    kind: normal
    targets:
      - {object: carton, directions: 15}
      - {object: bottle, directions: 15, azimuth_span_deg: 60, aim_height: 0.6}
      - {object: prism, directions: 15}
