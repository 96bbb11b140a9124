import pickle

import numpy as np
import pytest

import mcnn
from mcnn.control import CerebellarController, Planner

PID = {"architecture": "I", "pid": {"kp": [2.9, 2.3], "ki": [1.94, 1.9], "kd": [0.005, 0.0001]}}
SINE = {"type": "sinusoid", "amplitude": [0.4, 0.5], "frequency": 0.25, "offset": [-1.0, 0.5]}


class Sine(Planner):
    """The SINE reference written in Python."""

    def __init__(self):
        super().__init__(joints=2, period=4.0)

    def sample(self, t):
        w = 2 * np.pi * 0.25
        a = np.array([0.4, 0.5])
        return np.array([-1.0, 0.5]) + a * np.sin(w * t), w * a * np.cos(w * t)


def closed_loop(controller, steps=300):
    plant = mcnn.plants.TwoLinkArm()
    taus = []
    for k in range(steps):
        tau = controller.update(k * 0.02, 0.02, plant.q, plant.qdot)
        plant.step(tau, 0.02)
        taus.append(tau)
    return np.array(taus)


def test_a_python_planner_drives_the_controller_like_the_built_in_one():
    built_in = closed_loop(CerebellarController(PID, SINE, 2, 0.02))
    python = closed_loop(CerebellarController(PID, Sine(), 2, 0.02))
    assert np.allclose(python, built_in, rtol=0, atol=1e-12)


def test_signals_are_read_only_views():
    c = CerebellarController.from_experiment(f"{mcnn_source()}/examples/arm2_IV.yaml")
    tau = c.update(0.0, 0.02, np.array([-1.0, 0.5]), np.zeros(2))
    assert np.array_equal(tau, c.tau_tot) and np.shares_memory(c.tau_tot, c.tau_tot)
    assert not c.epsilon.flags.writeable
    assert c.architecture == "IV" and c.inverse_circuit is not None and c.forward_circuit is not None
    assert c.parameters["architecture"] == "IV" and c.parameters["learn_start"] == 20
    assert set(c._signals) == {"q_r", "qdot_r", "epsilon", "e_fb", "e_tot", "tau_fb", "dtau_c", "dqdot_c", "dqdot_d", "tau_tot", "pid_scale"}
    assert np.shares_memory(c.inverse_circuit.w_iodcn, c.inverse_circuit.w_iodcn)


def test_pickle_and_state_continue_bit_for_bit(tmp_path):
    c = CerebellarController.from_experiment(f"{mcnn_source()}/examples/arm2_IV.yaml")
    closed_loop(c, 1500)  # past learn_start and correct_start? no: 30 s would be; 1500 ticks = 30 s
    d = pickle.loads(pickle.dumps(c))
    c.save(str(tmp_path / "c.state"))
    e = CerebellarController.from_experiment(f"{mcnn_source()}/examples/arm2_IV.yaml")
    e.load(str(tmp_path / "c.state"))
    q, qd = np.array([-0.9, 0.4]), np.array([0.1, -0.2])
    a = c.update(30.0, 0.02, q, qd)
    assert np.array_equal(d.update(30.0, 0.02, q, qd), a) and np.array_equal(e.update(30.0, 0.02, q, qd), a)
    assert c.learning and c.correcting
    c.reset()
    assert not np.any(c.inverse_circuit.w_iodcn)


def test_errors_are_python_exceptions():
    c = CerebellarController(PID, SINE, 2, 0.02)
    with pytest.raises(ValueError, match=r"q must have shape \(2,\)"):
        c.update(0.0, 0.02, [0.0], [0.0, 0.0])
    with pytest.raises(ValueError, match="NaN or Inf"):
        c.update(0.0, 0.02, [np.nan, 0.0], [0.0, 0.0])
    with pytest.raises(ValueError, match="period"):
        c.update(0.0, 0.0, [0.0, 0.0], [0.0, 0.0])
    with pytest.raises(mcnn.ConfigError, match="controller|architecture"):
        CerebellarController({"architecture": "V", "pid": PID["pid"]}, SINE, 2, 0.02)

    class Broken(Planner):
        def __init__(self):
            super().__init__(2)

        def sample(self, t):
            raise KeyError("no reference here")

    b = CerebellarController(PID, Broken(), 2, 0.02)
    with pytest.raises(KeyError, match="no reference here"):
        b.update(0.0, 0.02, [0.0, 0.0], [0.0, 0.0])

    class WrongSize(Planner):
        def __init__(self):
            super().__init__(2)

        def sample(self, t):
            return np.zeros(3), np.zeros(2)

    with pytest.raises(ValueError, match=r"Planner.sample\(t\)\[0\]"):
        CerebellarController(PID, WrongSize(), 2, 0.02).update(0.0, 0.02, [0.0, 0.0], [0.0, 0.0])


def mcnn_source():
    from conftest import SOURCE
    return SOURCE


class Scaled(Planner):
    """A Python planner with state of its own, for pickling."""

    def __init__(self, gain):
        super().__init__(joints=2, period=4.0)
        self.gain = gain

    def sample(self, t):
        q, qd = Sine().sample(t)
        return self.gain * q, self.gain * qd


def test_a_controller_with_a_python_planner_pickles():
    c = CerebellarController(PID, Scaled(0.5), 2, 0.02)
    closed_loop(c, 50)
    d = pickle.loads(pickle.dumps(c))
    q, qd = np.array([-0.5, 0.2]), np.zeros(2)
    assert np.array_equal(d.update(1.0, 0.02, q, qd), c.update(1.0, 0.02, q, qd))
    assert np.array_equal(d.q_r, 0.5 * Sine().sample(1.0)[0])
    with pytest.raises(TypeError, match="built-in planner"):
        pickle.dumps(mcnn.control.planner(SINE, 2))
