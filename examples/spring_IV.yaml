# The user's spring plant of examples/cpp/spring_plant.hpp (registered by the program that runs this
# file), tracking a 0.25 Hz sinusoid with the weak PID and the tandem scheme; its stiffness doubles at 60 s.
name: spring_IV
duration: 100
dt: 0.02
period: 4
repetitions: 2
seed: 1
plant:
  type: spring
  mass: 0.5
  stiffness: 2.0
  damping: 0.1
  initial_spread: {q: 0.01}
  changes: [{time: 60, parameter: stiffness, value: 4.0}]
reference: {type: sinusoid, amplitude: 0.3, frequency: 0.25}
controller:
  architecture: IV
  pid: {kp: 2.9, ki: 1.94, kd: 0.005, window: 10}
  learn_start: 20
  correct_start: 28
  inverse: {range_io: [[[-0.2, 0.2], [-0.8, 0.8]]], range_signal: [-10, 10], output_gain: 2}
  forward: {range_io: [[[-0.2, 0.2], [-0.8, 0.8]]], range_signal: [-1, 1], output_gain: 1}
