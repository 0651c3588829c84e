# The prediction service on the Panda (robots/panda.yaml) beside the built-in table and
# objects. Keys as in service.yaml; paths relative to this file. Needs the package path to
# the Panda's URDF (see robots/panda.yaml).
robot: robots/panda.yaml
objects: scenes/builtin_objects.yaml
generators: generators.yaml
fusion: service_fusion.yaml
simulator: sampled
sources: [ft, range, motion]      # the Panda has no taxels and no compliant fingers
