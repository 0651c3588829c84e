# The prediction service on the iiwa with the Allegro hand (robots/iiwa_allegro.yaml) beside
# the built-in table and objects. Keys as in service.yaml; paths relative to this file. Needs
# the package path to both URDFs (see robots/iiwa_allegro.yaml).
robot: robots/iiwa_allegro.yaml
objects: scenes/builtin_objects.yaml
generators: generators.yaml
fusion: service_fusion.yaml
simulator: sampled
sources: [ft, motion]
