# The 2-link-arm experiment, architecture IV, with the granular layers not learning (x̂_pf = 0 in
# both circuits): what the learned internal model contributes, against the LWPR and rff_rls files.
extends: ../arm2_IV.yaml
name: arm2_IV_no_granular_learning
controller:
  inverse:
    learn_granular: false
  forward:
    learn_granular: false
