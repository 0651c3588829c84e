# A reduced grasping experiment for CTest: the shipped scenario, three trials, the open loop
# and the fused controller only (seed 1's trials 1 and 2 are off-centre enough that open loop
# knocks the bottle over).
base: ../../../../config/scenarios/grasp_bottle.yaml
name: grasp_reduced
trials: 3
controllers:
  - {name: open_loop, contacts: false}
  - {name: fused, sources: [ft, tactile, range, finger, motion], simulator: sampled, refine: true}
