# Robot B of the sharing test: a server that feels (F/T, tactile, finger, motion) but has no
# range of its own; with --share-from it fuses robot A's. Paths relative to this file.
robot: ../../../config/robots/builtin.yaml
objects: ../../../config/scenes/builtin_objects.yaml
generators: ../../../config/generators.yaml
fusion: ../../../config/service_fusion.yaml
confidence: ../../../config/confidence.yaml
sources: [ft, tactile, finger, motion]
simulator: "off"
refine: false
