# LWPR settings for online inverse-dynamics learning on the iCub arm data (data/icubdyn):
#   mcnn learn --train data/icubdyn/icubdyn_train.dat --test data/icubdyn/icubdyn_test.dat \
#              --inputs 1-12 --outputs 13-15 --config examples/lwpr/icubdyn.yaml
# Chosen by a grid search on the online nMSE of the training stream; the scales below are the
# standard deviations of the columns in icubdyn_hyper.dat (the file meant for tuning), not of the
# training or test file. Results: docs/benchmarks.md.

# input scaling: positions (deg), velocities, accelerations of 4 joints
norm_in: [19.06, 15.24, 23.16, 17.55, 11.89, 11.96, 18.88, 12.61, 21.68, 22.55, 37.74, 22.94]
# output scaling: the three force components
norm_out: [4.154, 5.714, 3.449]
# narrow in the (normalised) positions, wide in velocities and accelerations
init_D: [1.3, 1.3, 1.3, 1.3, 0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 0.05, 0.05]
w_gen: 0.6
update_D: false
# fast forgetting while a field is young (few samples, early projections), annealed to 0.99999
init_lambda: 0.3
tau_lambda: 0.998
final_lambda: 0.99999
add_threshold: 0.9
# predict the local output mean while no field is trustworthy yet (mcnn extension)
untrusted_offsets: true
capacity: 128
