# A reduced grasping experiment for CTest: the shipped scenario, two trials, the open loop
# and the fused controller only (seed 1's trial 1 is off-centre enough that open loop
# knocks the bottle over).
base: ../../../../config/scenarios/grasp_bottle.yaml
name: grasp_reduced
trials: 2
controllers:
  - {name: open_loop, contacts: false}
  - {name: fused, sources: [ft, tactile, range, finger, motion], simulator: sampled, refine: true}
