# The grasping experiment's world (config/scenarios/grasp_bottle.yaml): the built-in table and a
# bottle standing on it in front of the built-in robot. The bottle is a cylinder primitive
# (frame at its centre); the scenario makes it a moving body and draws its position per trial.
objects:
  - name: table
    box: [0.8, 1.0, 0.05]
    pose: {xyz: [0.75, 0.0, 0.725], rpy: [0, 0, 0]}
    environment: true
  - name: bottle
    cylinder: [0.03, 0.2]              # r = 3 cm, 20 cm tall
    pose: {xyz: [0.62, 0.0, 0.85], rpy: [0, 0, 0]}   # standing on the table top (z = 0.75)
