# Robot A of the sharing test: a server that only sees (its depth camera; range only, no
# simulator) and shares what it sees. Paths relative to this file.
robot: ../../../config/robots/builtin.yaml
objects: ../../../config/scenes/builtin_objects.yaml
generators: ../../../config/generators.yaml
fusion: ../../../config/service_fusion.yaml
confidence: ../../../config/confidence.yaml
sources: [range]
simulator: "off"
refine: false
