import pickle

import numpy as np
import pytest

from mcnn.cerebellum import Circuit, CircuitParameters, Network


def external(joints=1, channels=2, inputs=2):
    p = CircuitParameters(joints, channels, inputs)
    p.granular = "external"
    return p


def test_one_tick_matches_the_rules_by_hand():
    # docs/model.md §3.2: with all weights 0 before the tick, io = e / 1 (range [-1, 1]);
    # w_pfpc = ΔPF–PC(io), x_pc = w_pfpc x_pf, p = x_pc; w_iodcn = ΔIO–DCN(io), x_iodcn = w_iodcn io.
    p = external()
    c = Circuit(p)
    e = np.array([[0.5, -0.25]])
    out = c.tick([0.0, 0.0], [0.0], e, x_pf=[2.0])
    io = e[0]
    w_pfpc = 1e-3 / (1 + abs(io)) ** 170 - 1e-3 * abs(io)  # Appendix-B PF–PC: LTP/(1+|io|)^α − LTD|io|
    w_iodcn = 1e-4 * abs(io) - 1e-5 / (1 + abs(io)) ** 100
    assert c.io[0] == pytest.approx(io)
    assert c.w_pfpc[0] == pytest.approx(w_pfpc, rel=1e-12)
    assert c.w_iodcn[0] == pytest.approx(w_iodcn, rel=1e-12)
    assert c.x_iodcn[0] == pytest.approx(w_iodcn * io, rel=1e-12)
    assert c.x_pc[0] == pytest.approx(w_pfpc * 2.0, rel=1e-12)
    # x_dcn = tanh(−tanh(Σ x_pcdcn) + tanh(Σ x_mfdcn) + tanh(Σ x_iodcn)); teach = 0 so x_mfdcn = 0
    x_dcn = np.tanh(-np.tanh(c.x_pcdcn.sum()) + np.tanh(0.0) + np.tanh((w_iodcn * io).sum()))
    assert out[0] == pytest.approx(x_dcn, rel=1e-12)
    assert c.ticks == 1


def test_signals_and_weights_are_read_only_views_of_the_state():
    c = Circuit(external(2, 2, 4))
    w = c.w_iodcn
    x = c.x_dcn
    assert np.shares_memory(w, c.w_iodcn) and np.shares_memory(x, c.x_dcn)
    assert not w.flags.writeable
    with pytest.raises(ValueError):
        w[0, 0] = 1.0
    c.tick(np.ones(4), np.ones(2), np.full((2, 2), 0.3), x_pf=np.ones(2))
    assert w[0, 0] != 0.0 and np.array_equal(w, c.w_iodcn)  # the old view sees the new weights
    assert set(c._signals) >= {"io", "x_pc", "x_dcn", "units", "w_pfpc", "w_pcdcn", "w_mfdcn", "w_iodcn"}


def test_parameters_by_attribute_and_from_dict():
    p = CircuitParameters({"joints": 2, "channels": 2, "inputs": 4, "output_gain": [5, 3],
                           "range_io": [-0.2, 0.2], "plasticity": {"io_dcn": {"mtp": 2e-4}}})
    assert np.array_equal(p.output_gain, [5, 3])
    assert np.array_equal(p.range_io[1, 1], [-0.2, 0.2])
    assert np.array_equal(p.plasticity.io_dcn.mtp, np.full((2, 2), 2e-4))
    p.plasticity.pf_pc.alpha = [[1, 2], [3, 4]]
    assert p.get_plasticity("pf_pc", "alpha")[1, 0] == 3 and p.plasticity.pf_pc.alpha[0, 1] == 2
    p.plasticity.mf_dcn.ltp = 3e-4
    assert np.array_equal(p.plasticity.mf_dcn.ltp, np.full((2, 2), 3e-4))
    assert not p.io_dcn_nonnegative.any()  # a per-joint bool: one value sets every joint, or one per joint
    p.io_dcn_nonnegative = True
    assert p.io_dcn_nonnegative.all()
    p.io_dcn_nonnegative = np.array([True, False])
    assert list(p.io_dcn_nonnegative) == [True, False]
    with pytest.raises(ValueError, match="io_dcn_nonnegative must be a bool or 2 bools"):
        p.io_dcn_nonnegative = [1, 0, 1]
    with pytest.raises(ValueError, match="entries must be finite and >= 0"):
        p.plasticity.io_dcn.mtd = [[1, -1], [1, 1]]
    with pytest.raises(AttributeError, match="no parameter 'mtp'"):
        p.plasticity.pf_pc.mtp
    p.lwpr.w_gen = 0.3  # nested tables are attributes too (a reference, not a copy)
    assert p.lwpr.w_gen == 0.3
    with pytest.raises(ValueError, match="output_gain"):
        p.output_gain = [1.0, -1.0]
    with pytest.raises(ValueError, match="no plasticity rule 'pf'"):
        p.get_plasticity("pf", "ltp")
    with pytest.raises(AttributeError, match="no plasticity rule 'pf'"):
        p.plasticity.pf
    with pytest.raises(ValueError, match="controller|key"):
        CircuitParameters({"joints": 2, "channels": 2, "inputs": 4, "output_gian": 5})
    q = pickle.loads(pickle.dumps(p))
    assert q.to_json() == p.to_json() and q.plasticity.pf_pc.alpha[1, 0] == 3


def test_bad_tick_input_raises_and_changes_nothing():
    c = Circuit(external(1, 2, 2))
    with pytest.raises(ValueError, match=r"errors must have shape \(1, 2\)"):
        c.tick([0, 0], [0], [0.1, 0.2], x_pf=[1])
    with pytest.raises(ValueError, match="NaN or Inf"):
        c.tick([np.nan, 0], [0], [[0.1, 0.2]], x_pf=[1])
    with pytest.raises(ValueError, match="needs the parallel-fibre signal"):
        c.tick([0, 0], [0], [[0.1, 0.2]])  # an external granular layer needs x_pf
    assert c.ticks == 0


def test_state_round_trips_exactly(tmp_path):
    c = Circuit(CircuitParameters(2, 2, 4))
    rng = np.random.default_rng(2)
    for _ in range(50):
        c.tick(rng.uniform(-1, 1, 4), rng.uniform(-1, 1, 2), rng.uniform(-0.5, 0.5, (2, 2)))
    d = pickle.loads(pickle.dumps(c))
    c.save(str(tmp_path / "c.state"))
    e = Circuit(c.parameters)
    e.load_state(str(tmp_path / "c.state"))
    args = (np.full(4, 0.1), np.full(2, 0.2), np.full((2, 2), 0.05))
    y = c.tick(*args)
    assert np.array_equal(d.tick(*args), y) and np.array_equal(e.tick(*args), y)
    other = Circuit(CircuitParameters(2, 2, 5))
    with pytest.raises(OSError, match="configuration differs"):
        other.load_state(str(tmp_path / "c.state"))


def test_network_holds_and_saves_its_circuits():
    n = Network([CircuitParameters(1, 2, 2), external(1, 2, 2)])
    assert len(n) == 2 and n[1].granular_type == "external"
    n[0].tick([0.1, 0.2], [0.3], [[0.1, 0.1]])
    m = pickle.loads(pickle.dumps(n))
    assert m.state_bytes() == n.state_bytes()
