# The contacts' confidence model (predictor/prediction/README.md "Confidence"): p = 1 / (1 + exp(-(bias +
# sum of weight * feature))). Written by `contactfusion validate --fit-confidence`; refit it for
# another robot, sensor set or fusion configuration.
bias: -3.1205982991083792
weights:
  log_total: 0.42494658722667994
  peak: 2.9128542557219106
  relative: 1.5211992202388851
  first: 0.38070742408996849
  felt: 0.35703944005644267
  ft: 0.14939284797036592
  tactile: 2.0391539001801777
  finger: 0.68561776167653488
  range: -1.1563974169468525
  motion: -1.6873433175579367
  simulator: 0.38372634097385938
  sigma_cm: -0.38478959429629978
fitted_on: "builtin.yaml, seeds 100 101, every row's measuring cycles: 5065 contacts"
