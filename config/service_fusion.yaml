# Fusion settings of the prediction service (config/service.yaml). The service plugs its own
# sources (ft gating at 1 kHz; tactile, range, finger, motion and simulator non-gating), so none
# are declared here. The low threshold is below integrator.yaml's: a single-contact source such
# as the F/T spreads its unit probability over tens of voxels (≈ 0.02–0.08 each), and a touch
# seen by the F/T alone must still condense.
integrator:
  space:
    voxel_size: 0.005
  limits: {max_sources: 1024, max_hypotheses_per_batch: 1000000, max_voxels: 4000000}   # as in integrator.yaml
condenser:
  method: cluster
  t_low: 0.02
  t_high: 0.6
  connect_distance: 1.5
  peak_fraction: 0.5   # centroid from the voxels above half the cluster's peak (README "Validation")
  split: true          # and a cluster whose voxels above half its peak fall apart is that many contacts
