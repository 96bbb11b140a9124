# The iCub wrist task of the thesis (docs/model.md §6) in MuJoCo: the right arm holds a tray on which a ball
# rolls; the three wrist joints (prosup, yaw, pitch) are torque-controlled at 50 Hz by the scheme.
# This file is the common base of examples/icub/appendix_b/*.yaml and appendix_c/*.yaml; it has no
# cerebellar circuit settings (they come from presets/*.yaml), so on its own it is architecture I.
# Run: build/apps/mcnn run examples/icub/appendix_c/archIV_caseA.yaml --out out/archIV_caseA
name: icub_task
duration: 80             # s: 20 trials of the 4 s reference
dt: 0.02                 # control period: 50 Hz, command held (zero-order hold) for the period
period: 4                # MAE period [s] = one trial
repetitions: 20
seed: 1
plant:
  type: mujoco
  model: ../models/icub_right_arm_tray.xml
  joints: [r_wrist_prosup, r_wrist_yaw, r_wrist_pitch]   # the controller's joints 1, 2, 3
  effort_limit: [0.45, 0.65, 0.65]                       # N·m (published iCub efforts)
  timestep: 0.001                                        # physics step [s]
  integrator: euler                                      # MuJoCo's semi-implicit Euler
  torque_start: 3                                        # wrist torque control from t = 3 s (docs/model.md §6.2)
  initial_spread: 0.02                                   # wrist start U(±0.02) rad, seeded per repetition
  held_spread: 0.02                                      # each held joint's targets + U(±0.02) rad (≈ 1°) per repetition
  held:                                                  # shoulder and elbow: stiff PD at 0 until 2 s, then the hold pose
    - {joint: r_shoulder_pitch, position: -0.9, initial: 0, start: 2, kp: 300, kd: 10, effort: 84}
    - {joint: r_shoulder_roll, position: 0.1, initial: 0, start: 2, kp: 300, kd: 10, effort: 84}
    - {joint: r_shoulder_yaw, position: -0.1, initial: 0, start: 2, kp: 300, kd: 10, effort: 34}
    - {joint: r_elbow, position: 1.14, initial: 0.0959931, start: 2, kp: 300, kd: 10, effort: 20}
    # the wrist: held at 0 in position mode until its torque control starts (released at 3 s)
    - {joint: r_wrist_prosup, position: 0, kp: 30, kd: 3, effort: 0.45, release: 3}
    - {joint: r_wrist_yaw, position: 0, kp: 30, kd: 3, effort: 0.65, release: 3}
    - {joint: r_wrist_pitch, position: 0, kp: 30, kd: 3, effort: 0.65, release: 3}
  dropped_body:          # the ball: onto the tray at t = 5 s, again whenever it falls off (seeded place and push)
    body: ball
    site: tray_surface
    first_drop: 5
    height: 0.04         # centre 4 cm above the tray surface (1.5 cm clearance)
    spread: 0.08         # m, uniform in world x and y around the tray centre
    speed: 0.1           # m/s, uniform horizontal push
    fall_below: 0.1      # m below the tray surface = fell off
reference:               # docs/model.md §6.1
  type: sinusoid
  amplitude: [0.1727, 0.1363, 0.0345]
  frequency: 0.25
  phase: [1.5707963267948966, 1.5707963267948966, 0]
controller:
  architecture: I
  pid: {kp: [2.9, 2.3, 2.35], ki: [1.94, 1.9, 1.9], kd: [0.005, 0.0001, 0.0004], window: 10}   # docs/model.md §4
  learn_start: 20        # after trial 5 (Appendix C)
  correct_start: 28      # from trial 8
sensors: {noise: none}
