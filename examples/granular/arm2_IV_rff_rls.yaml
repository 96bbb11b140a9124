# The 2-link-arm experiment, architecture IV, with the random-feature RLS granular layer in both
# circuits instead of LWPR (docs/model.md §2.3).
#   mcnn run examples/granular/arm2_IV_rff_rls.yaml --out out/arm2_rff
extends: ../arm2_IV.yaml
name: arm2_IV_rff_rls
controller:
  inverse:
    granular: {type: rff_rls, features: 200}
  forward:
    granular: {type: rff_rls, features: 200}
