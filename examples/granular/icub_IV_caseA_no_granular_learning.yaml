# The iCub Appendix-C task (case A, architecture IV) with the granular layers not learning (x̂_pf = 0 in
# both circuits): what the learned internal model contributes, against the LWPR and rff_rls files.
extends: ../icub/appendix_c/archIV_caseA.yaml
name: icub_IV_caseA_no_granular_learning
controller:
  inverse:
    learn_granular: false
  forward:
    learn_granular: false
