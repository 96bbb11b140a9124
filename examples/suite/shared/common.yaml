# What every plant of the suite shares (docs/model.md §9): the control period, the MAE period, the run
# length, the repetitions and the weak velocity PID of the thesis with the same gains on every joint
# (docs/model.md §4, joint 1). The circuits' settings are not here: with no circuit keys the controller
# derives them (automatic settings, docs/model.md §9.2); `mcnn reproduce suite --mode thesis` puts the
# shipped 2-link-arm setting (docs/model.md §7) on every joint instead.
duration: 1200           # s: the creep target of the suite is the MAE at 1200 s against the MAE at 100 s
dt: 0.02                 # control period: 50 Hz
period: 4                # MAE period [s] (the reference's period)
repetitions: 10
seed: 1
controller:
  architecture: I
  pid: {kp: 2.9, ki: 1.94, kd: 0.005, window: 10}
  learn_start: 20
  correct_start: 28
sensors: {noise: uniform, position: 0.001, velocity: 0.005, delay: 0}
