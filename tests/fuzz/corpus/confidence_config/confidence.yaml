# The contacts' confidence model (predictor/prediction/README.md "Confidence"): p = 1 / (1 + exp(-(bias +
# sum of weight * feature))). Written by `contactfusion validate --fit-confidence`; refit it for
# another robot, sensor set or fusion configuration.
bias: -2.501369880331032
weights:
  log_total: 0.53566778811216187
  peak: 4.7544048133316696
  relative: 0.53902382100683432
  first: 0.076739458957855861
  felt: 0.69644223305043429
  ft: 0.039439382442985345
  tactile: 7.5548410171107747
  finger: 1.0977856220647109
  range: -0.027341345286827582
  motion: -0.79278540845949708
  simulator: 0.53159920618934708
  sigma_cm: -0.015478039598787021
  with_range: -1.8135506524037288
  with_simulator: -1.083545860874126
fitted_on: "builtin.yaml, seeds 100 101, every row's measuring cycles: 2268 contacts"
