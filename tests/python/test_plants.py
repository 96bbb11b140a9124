import pickle

import numpy as np
import pytest

import mcnn
from mcnn.plants import Pendulum, Plant, TwoLinkArm


def test_a_resting_pendulum_at_the_bottom_stays_there():
    p = Pendulum()
    p.reset(0)
    q0 = p.q.copy()
    for _ in range(50):
        p.step([0.0], 0.02)
    assert p.time == pytest.approx(1.0)
    assert p.q == pytest.approx(q0, abs=1e-9) and p.qdot == pytest.approx([0.0], abs=1e-9)


def test_q_is_a_view_updated_in_place():
    p = TwoLinkArm()
    q = p.q
    before = q.copy()
    p.step([1.0, 0.0], 0.1)
    assert np.shares_memory(q, p.q) and not np.array_equal(q, before)
    assert not q.flags.writeable


def test_save_restore_and_pickle_continue_bit_for_bit():
    p = TwoLinkArm(initial_spread={"q": 0.05})
    p.reset(7)
    p.step([0.3, -0.1], 0.2)
    s = p.save_state()
    twin = pickle.loads(pickle.dumps(p))
    p.step([0.2, 0.1], 0.5)
    twin.step([0.2, 0.1], 0.5)
    assert np.array_equal(p.q, twin.q) and np.array_equal(p.qdot, twin.qdot)
    p.restore_state(s)
    p.step([0.2, 0.1], 0.5)
    assert np.array_equal(p.q, twin.q)
    a, b = TwoLinkArm(initial_spread={"q": 0.05}), TwoLinkArm(initial_spread={"q": 0.05})
    a.reset(3), b.reset(3)
    assert np.array_equal(a.q, b.q)
    b.reset(4)
    assert not np.array_equal(a.q, b.q)


def test_mujoco_plant_from_a_file(source_dir):
    model = source_dir / "models" / "icub_right_arm_tray.xml"
    p = mcnn.plants.MujocoPlant(model, joints=["r_wrist_yaw"], effort_limit=[0.65])
    assert p.joints == 1 and p.type == "mujoco" and np.array_equal(p.effort_limit, [0.65])
    p.step([0.0], 0.01)
    assert p.time == pytest.approx(0.01) and np.all(np.isfinite(p.q))
    twin = pickle.loads(pickle.dumps(p))
    p.step([0.01], 0.05)
    twin.step([0.01], 0.05)
    assert np.array_equal(p.q, twin.q)


def test_bad_input():
    p = TwoLinkArm()
    with pytest.raises(ValueError, match=r"tau must have shape \(2,\)"):
        p.step([1.0], 0.02)
    with pytest.raises(ValueError, match="NaN"):
        p.step([np.nan, 0.0], 0.02)
    with pytest.raises(ValueError, match="dt"):
        p.step([0.0, 0.0], -1.0)
    with pytest.raises(mcnn.ConfigError, match="plant.type|type"):
        Plant({"type": "hovercraft"})
    with pytest.raises(mcnn.ConfigError, match="m1"):
        TwoLinkArm(m1=-1.0)
    with pytest.raises(TypeError, match="dict or the path"):
        Plant(42)


def test_state_files(tmp_path):
    p = TwoLinkArm()
    p.step([0.2, 0.0], 0.3)
    p.save(str(tmp_path / "arm.state"))
    q = TwoLinkArm()
    q.load(str(tmp_path / "arm.state"))
    assert np.array_equal(p.q, q.q) and q.time == p.time
    with pytest.raises(OSError):
        Pendulum().load(str(tmp_path / "arm.state"))  # another plant's state
    (tmp_path / "cut.state").write_bytes((tmp_path / "arm.state").read_bytes()[:-3])
    with pytest.raises(OSError):
        q.load(str(tmp_path / "cut.state"))
    assert np.array_equal(p.q, q.q)  # unchanged by the failed load


def test_a_mujoco_joint_controlled_twice_is_an_error(source_dir):
    model = source_dir / "models" / "icub_right_arm_tray.xml"
    with pytest.raises(mcnn.ConfigError, match="joint 'r_wrist_yaw' is listed twice in joints"):
        mcnn.plants.MujocoPlant(model, joints=["r_wrist_yaw", "r_wrist_yaw"])
