"""mcnn.learning.RffRls: the Python face of the random-feature RLS regressor (docs/model.md §2.3)."""
import pickle

import numpy as np
import pytest

from mcnn.learning import RffRls, RffRlsParameters


def stream(rows, seed=3):
    rng = np.random.default_rng(seed)
    X = rng.uniform(-1, 1, size=(rows, 2))
    Y = np.c_[np.sin(2 * X[:, 0]) + 0.5 * X[:, 1], 3 + np.cos(X[:, 0] * X[:, 1])]
    return X, Y


def test_parameters_come_from_a_dict_and_are_checked():
    p = RffRlsParameters(2, 2, {"features": 100, "length_scale": [0.5, 0.7]})
    assert p.features == 100 and list(p.length_scale) == [0.5, 0.7] and p.solver == "covariance"
    with pytest.raises(ValueError, match="features must be even"):
        RffRls(RffRlsParameters(2, 2, {"features": 101}))
    with pytest.raises(ValueError, match=r"features must be in \[2, 20000\] \(got 0"):
        p.features = 0


def test_it_learns_and_the_weights_are_the_ridge_solution():
    m = RffRls(2, 2, {"features": 60, "calibration": 0, "length_scale": 0.8, "noise": 0.3})
    X, Y = stream(400)
    for x, y in zip(X, Y):
        m.update(x, y)
    Phi = np.array([m.features(x) for x in X])
    W = np.linalg.solve(Phi.T @ Phi + 0.09 * np.eye(60), Phi.T @ Y)  # independently, from the normal equations
    assert np.allclose(m.weights, W, rtol=0, atol=1e-8 * np.abs(W).max())
    assert np.allclose(m.predict(X[0]), Phi[0] @ W, atol=1e-9)


def test_bad_input_is_a_value_error_and_changes_nothing():
    m = RffRls(2, 1, {"features": 20, "calibration": 0, "length_scale": 1.0})
    before = m.to_bytes()
    with pytest.raises(ValueError, match="RffRls.update: .*NaN"):
        m.update([np.nan, 0.0], [1.0])
    with pytest.raises(ValueError):
        m.update([0.0, 0.0, 0.0], [1.0])
    assert m.to_bytes() == before


def test_pickle_and_bytes_continue_bit_for_bit():
    m = RffRls(2, 2, {"features": 24, "calibration": 30})
    X, Y = stream(80)
    for x, y in zip(X[:50], Y[:50]):
        m.update(x, y)
    copy = pickle.loads(pickle.dumps(m))
    again = RffRls.from_bytes(m.to_bytes())
    for x, y in zip(X[50:], Y[50:]):
        for model in (m, copy, again):
            model.update(x, y)
    assert np.array_equal(m.predict(X[0]), copy.predict(X[0]))
    assert np.array_equal(m.predict(X[0]), again.predict(X[0]))
    assert m.calibrated and m.samples_learned == 80


def test_the_marginal_likelihood_rule_finds_an_input_the_output_ignores():
    # y depends on x_1 only: the ARD fit (docs/model.md §2.3) gives x_2 a far longer length scale,
    # where the median rule gives both the same multiple of their spreads.
    rng = np.random.default_rng(4)
    X = rng.uniform(-1, 1, size=(300, 2))
    Y = np.sin(2 * X[:, :1]) + 0.02 * rng.standard_normal((300, 1))
    fitted = RffRls(2, 1, {"features": 60, "calibration": 120, "length_scale_rule": "marginal_likelihood",
                           "likelihood_iterations": 60})
    median = RffRls(2, 1, {"features": 60, "calibration": 120})
    for x, y in zip(X, Y):
        fitted.update(x, y)
        median.update(x, y)
    assert fitted.length_scale[1] > 5 * fitted.length_scale[0]
    assert median.length_scale[1] < 1.5 * median.length_scale[0]
    assert fitted.length_scale_rule_applied == "marginal_likelihood"
    assert median.length_scale_rule_applied == "median"
    with pytest.raises(ValueError, match="marginal_likelihood fits the calibration samples"):
        RffRlsParameters(2, 1, {"calibration": 0, "length_scale": 1.0, "length_scale_rule": "marginal_likelihood"})


def test_the_linear_calibration_predictor_is_the_centred_ridge_fit():
    X, Y = stream(30)
    X = X * [20.0, 1.0] + [50.0, 0.0]  # far from the origin: the intercept must not be shrunk
    m = RffRls(2, 2, {"features": 20, "calibration": 50, "calibration_predictor": "linear"})
    assert m.parameters.calibration_predictor == "linear"
    for x, y in zip(X, Y):
        m.update(x, y)
    assert not m.calibrated
    Xc, Yc = X - X.mean(0), Y - Y.mean(0)
    V = np.linalg.solve(Xc.T @ Xc + np.eye(2), Xc.T @ Yc)  # independently, from the normal equations
    probe = np.array([55.0, 0.2])
    assert np.allclose(m.predict(probe), Y.mean(0) + (probe - X.mean(0)) @ V, rtol=0, atol=1e-10)
    with pytest.raises(ValueError, match="calibration_predictor"):
        RffRlsParameters(2, 2, {"calibration_predictor": "cubic"})
