# contactfusion integrator and condenser configuration (used by `contactfusion fuse`).
# Every key is optional; the values below are the defaults unless marked "example".
# Durations are in seconds (`.inf` = never); lengths in metres; likelihoods in [0, 1].
# Unknown keys, wrong types and out-of-range values are errors naming file, line and key.
# Any key can be overridden on the command line: --set condenser.method=threshold

integrator:
  space:
    voxel_size: 0.005        # voxel edge (m), in [0.0001, 1]; the paper uses 5 mm

  # What input may cost at most; beyond, input is refused and counted under its reason,
  # never fatal (a runaway generator or a hostile peer cannot exhaust memory or time).
  limits:
    max_sources: 1024                 # plugged at once; a plug beyond: too_many_sources
    max_hypotheses_per_batch: 1000000 # a 640 x 480 range image is 307,200; beyond: batch_too_large
    max_voxels: 4000000               # voxels in the space (~0.5 GB); new ones beyond: space_full

  # Settings of a source plugged by a `plug` event that carries no settings of its own.
  default_source:
    # type: regular          # regular | support | null; unset: fixed by the first batch
    ttl: 0.1                 # entry lifetime: expires when now - stamp >= ttl (> 0 or .inf)
    silence_timeout: 0.05    # inactive (no longer gating) when now - last stamp >= this
    # gating: true           # cycles wait for it; unset: Regular gates, Support/Null do not
    retention: replace       # replace: a new batch removes the previous one's entries;
                             # accumulate: entries stay until their ttl (the paper's variant)
    single_contact: false    # true: in-batch hypotheses in one voxel add up (Eq. 2), else max

  # Sources plugged from the start (example: the shipped config/examples/two_contacts.jsonl).
  # Their silence timers start at the first input record.
  sources:
    ft:                      # example: wrist force-torque generator, 1 kHz, gates the cycle
      type: regular
      ttl: 0.01
      silence_timeout: 0.005
      single_contact: true
    tactile:                 # example: fingertip pads, 100 Hz, non-gating
      type: regular
      ttl: 0.02
      silence_timeout: 0.05
      gating: false
    motion:                  # example: motion-support generator (Support, binary 0.3)
      type: support
      ttl: 0.01
      silence_timeout: 0.05
    base:                    # example: permanent benign contact of the base on the table
      type: "null"
      ttl: .inf
      silence_timeout: .inf

condenser:
  method: cluster            # cluster (threshold, cluster, centroid) | threshold
  t_low: 0.1                 # cluster: voxels with H >= t_low take part
  t_high: 0.6                # threshold: voxels with H >= t_high are contacts
  connect_distance: 1.5      # cluster: neighbours within this many voxel sizes (1.5: faces
                             # and edges, not corners), in [1, 3]
  peak_fraction: 0.0         # cluster: centroid and σ from the voxels with H >= this × the
                             # cluster's peak, in [0, 1); 0 = every voxel (the paper's centroid)
  split: false               # cluster: split a cluster where H dips below peak_fraction × its
                             # peak, one contact per part above (two fingers, one object)
