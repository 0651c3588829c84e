# The surprise and refinement experiment (`contactfusion surprise`; ../../README.md "Surprise
# and refinement"): the validation's world, sensors and protocol (`base`), with the mirror
# wrong on purpose, one case per way a robot's model of its scene is typically wrong. Paths
# are relative to this file. Each case is a block of touches: `targets` as in the validation
# scenario (objects and approach directions, touched in this order) and `mirror_errors`: the
# contract's noise (link_offset, object_position_sigma, object_rotation_sigma_deg: defaults
# 2 mm, 2 cm, 2°) plus what the case gets wrong:
#   unknown_to_mirror: [names]  objects of the world the mirror does not have (a touch of one
#                               aims where it really is: the hand's path crosses it)
#   absent_from_world: [names]  objects the mirror has that were taken away
#   moved: [names]              estimates off by U(moved_min, moved_max) m horizontally
#                               (defaults 0.03, 0.06) instead of the position noise
# `kind` says which surprise is expected and how the case is scored:
#   unexpected  an unexpected-contact surprise while touching, none before; delay from the
#               first true contact
#   missing     a missing-contact surprise on the object after the mirror puts the hand inside
#               it, no contact reported; delay from that moment (passing the predicted contact)
#   moved       any surprise on the first touch of each object; the pose error of the mirror
#               before and after pose_after touches, refined and by the depth posterior alone
#   normal      no surprise at all (false surprises per touch and per second of free motion)
# Every case is replayed by the fused row with the simulator (sampled), without and with
# refinement; surprises are the refining service's (the service's default).
name: surprise
base: builtin.yaml          # world, robot, service, sensor noise and protocol
max_seeds: 100              # seeds one `surprise --seeds A-B` run may have
pose_after: [1, 3, 5, 10, 15]   # touches of an object after which its pose error is taken (moved: 6 per object)
cases:
  - name: unexpected
    kind: unexpected
    targets: [{object: cylinder, directions: 15, azimuth_span_deg: 60, aim_height: 0.7}]
    mirror_errors: {unknown_to_mirror: [cylinder]}
  - name: missing
    kind: missing
    targets: [{object: cylinder, directions: 15, azimuth_span_deg: 60, aim_height: 0.7}]
    mirror_errors: {absent_from_world: [cylinder]}
  - name: moved
    kind: moved
    targets:
      - {object: box, directions: 6}
      - {object: cylinder, directions: 6, azimuth_span_deg: 60, aim_height: 0.7}
      - {object: sprayer, directions: 6}
    mirror_errors: {moved: [box, cylinder, sprayer], moved_min: 0.03, moved_max: 0.06}
  - name: normal
    kind: normal
    targets:
      - {object: box, directions: 15}
      - {object: cylinder, directions: 15, azimuth_span_deg: 60, aim_height: 0.7}
      - {object: sprayer, directions: 15}
