# The iCub Appendix-C task (case A, architecture IV) with the random-feature RLS granular layer in
# both circuits instead of LWPR (docs/model.md §2.3): every other setting is the shipped one. The
# layer's settings come from its calibration rule (the first 500 learning ticks).
#   mcnn run examples/granular/icub_IV_caseA_rff_rls.yaml --out out/icub_rff
extends: ../icub/appendix_c/archIV_caseA.yaml
name: icub_IV_caseA_rff_rls
controller:
  inverse:
    granular: {type: rff_rls, features: 200}
  forward:
    granular: {type: rff_rls, features: 200}
