# The 2-link-arm experiment, architecture IV, with a user's granular layer instead of LWPR: linear
# recursive least squares (examples/cpp/rls_granular_layer.hpp). The layer must be registered by the
# program that runs the file (examples/cpp/rls_experiment.cpp does), since `mcnn run` only knows lwpr.
extends: arm2_IV.yaml
name: arm2_IV_rls
controller:
  inverse:
    granular: {type: rls, forgetting: 0.999, delta: 100}
  forward:
    granular: {type: rls, forgetting: 0.999, delta: 100}
