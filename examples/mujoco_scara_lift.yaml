# A user's robot that no shipped setting was made for (models/scara_lift.xml): a lift carrying its arm
# against gravity and two horizontal joints, 100 Hz, 1-tick sensor delay, Gaussian noise, architecture IV
# in automatic mode. No effort_limit: the model's actuators give it (docs/model.md §9.2). Results:
# docs/benchmarks.md § "Setpoints, and a model with its own actuators".
name: mujoco_scara_lift
duration: 300
dt: 0.01
period: 5
repetitions: 4
seed: 3
plant: {type: mujoco, model: ../models/scara_lift.xml, joints: [lift, shoulder, elbow]}
reference: {type: sinusoid, amplitude: [0.1, 0.5, 0.4], frequency: 0.2, phase: [0, 1, 2], offset: [0, 0, 0.3]}
sensors: {noise: gaussian, position: 0.0005, velocity: 0.003, delay: 1}
controller:
  architecture: IV
  pid: {kp: 2.9, ki: 1.94, kd: 0.005, window: 10}
  learn_start: 20
  correct_start: 28
