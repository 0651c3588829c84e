# The grasping experiment with the contract's noise alone: perception's estimate of the bottle
# is its true pose + N(0, 2 cm) / N(0, 2°), nothing off-centre on purpose. Everything else is
# grasp_bottle.yaml's.
base: grasp_bottle.yaml
name: grasp_bottle_noise_only
object: {off_centre: [0, 0]}
