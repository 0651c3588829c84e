objects:
  - name: b
    box: [0.1, 0.1, 0.1]
    pose: {xyz: [0.7, 0, 0.8], rpy: [0, 0, 0]}
  - name: s
    sphere: 0.05
    pose: {xyz: [0.7, 0.2, 0.8], rpy: [0, 0, 0]}
    position_sigma: 0.02
