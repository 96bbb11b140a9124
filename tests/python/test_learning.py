import math
import pickle

import numpy as np
import pytest

import mcnn
from mcnn.learning import Lwpr, LwprParameters


def test_parameters_have_every_field_of_the_table_with_its_doc():
    p = LwprParameters(3, 2)
    assert "w_gen" in p._fields and "init_D" in p._fields and "capacity" in p._fields
    for name in p._fields:
        getattr(p, name)
        assert type(p).__dict__[name].__doc__, name
    assert "new field" in LwprParameters.w_gen.__doc__ and "(0, 1)" in LwprParameters.w_gen.__doc__
    assert p.w_gen == 0.1 and p.init_lambda == 0.999 and p.kernel == "gaussian"  # the reference's defaults
    assert p.init_D.shape == (3, 3) and p.norm_out.shape == (2,)


def test_assignment_checks_the_table_bounds():
    p = LwprParameters(2, 1)
    with pytest.raises(ValueError, match=r"w_gen must be in \(0, 1\) \(got 2"):
        p.w_gen = 2
    with pytest.raises(TypeError, match="meta must be True or False"):
        p.meta = 1
    with pytest.raises(ValueError, match="kernel must be gaussian or bisquare"):
        p.kernel = "box"
    with pytest.raises(ValueError, match=r"norm_in\[1\] must be finite and > 0"):
        p.norm_in = [1.0, -1.0]
    with pytest.raises(AttributeError):
        p.n_in = 3
    p.init_D = 4.0  # a number means 4·I
    assert np.array_equal(p.init_D, 4 * np.eye(2))
    p.init_D = [1.0, 2.0]  # a list the diagonal
    assert np.array_equal(p.init_D, np.diag([1.0, 2.0]))


def test_settings_from_dict_and_yaml_file_agree(tmp_path):
    f = tmp_path / "lwpr.yaml"
    f.write_text("init_D: 50\ninit_alpha: 250\nw_gen: 0.2\n")
    a = LwprParameters(2, 1, {"init_D": 50, "init_alpha": 250, "w_gen": 0.2})
    b = LwprParameters(2, 1, str(f))
    for name in a._fields:
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    with pytest.raises(mcnn.ConfigError) as e:
        LwprParameters(2, 1, {"w_gen": "fast"})
    assert e.value.key == "w_gen" and "expected a number" in str(e.value)
    (tmp_path / "bad.yaml").write_text("w_gen: 0.2\nw_prune: [1\n")
    with pytest.raises(ValueError, match=r"bad.yaml:\d+: YAML syntax error"):
        LwprParameters(2, 1, str(tmp_path / "bad.yaml"))
    with pytest.raises(OSError, match="cannot open"):
        LwprParameters(2, 1, str(tmp_path / "missing.yaml"))


def test_learns_a_linear_map_exactly():
    # one wide receptive field whose local model is linear recovers y = 2 x − 0.5 up to rounding
    m = Lwpr(1, 1, {"init_D": 0.001, "update_D": False})
    rng = np.random.default_rng(1)
    for _ in range(500):
        x = rng.uniform(-1, 1, 1)
        m.update(x, 2 * x - 0.5)
    assert m.num_rfs() == [1]
    y, J = m.predict_J(np.array([0.3]))
    assert y[0] == pytest.approx(2 * 0.3 - 0.5, abs=1e-9)
    assert J == pytest.approx(np.array([[2.0]]), abs=1e-6)


def test_bad_input_raises_and_leaves_the_model_unchanged():
    m = Lwpr(2, 1)
    m.update([0.1, 0.2], [1.0])
    before = m.to_bytes()
    with pytest.raises(ValueError, match=r"x must have shape \(2,\), got \(3,\)"):
        m.update([1, 2, 3], [1])
    with pytest.raises(ValueError, match=r"x must have shape \(2,\), got \(2, 1\)"):
        m.update(np.zeros((2, 1)), [1])
    with pytest.raises(ValueError, match="NaN or Inf"):
        m.update([math.nan, 0.0], [1.0])
    with pytest.raises(ValueError, match="NaN or Inf"):
        m.update([0.0, 0.0], [math.inf])
    with pytest.raises(TypeError, match="array of numbers"):
        m.predict("ab")
    with pytest.raises(TypeError):
        m.predict(None)
    assert m.to_bytes() == before and m.n_data == 1


def test_save_load_and_pickle_are_exact(tmp_path):
    m = Lwpr(2, 2, {"init_D": 20})
    rng = np.random.default_rng(0)
    X = rng.uniform(-1, 1, (300, 2))
    m.update_many(X, np.c_[np.sin(3 * X[:, 0]), X[:, 0] * X[:, 1]])
    for path in (tmp_path / "m.bin", tmp_path / "m.json"):
        m.save(str(path))
        assert Lwpr.load(str(path)).to_bytes() == m.to_bytes()
    clone = pickle.loads(pickle.dumps(m))
    x = np.array([0.1, -0.4])
    clone.update(x, np.array([0.2, 0.3]))
    m.update(x, np.array([0.2, 0.3]))
    assert np.array_equal(clone.predict(x), m.predict(x))
    (tmp_path / "broken.bin").write_bytes(m.to_bytes()[:-5])
    with pytest.raises(OSError, match="broken.bin"):
        Lwpr.load(str(tmp_path / "broken.bin"))


def test_changing_settings_keeps_the_learned_fields():
    m = Lwpr(1, 1, {"init_D": 10})
    for x in np.linspace(-1, 1, 200):
        m.update([x], [x * x])
    rfs = m.num_rfs()
    p = m.parameters
    p.w_gen = 0.5
    m.parameters = p
    assert m.parameters.w_gen == 0.5 and m.num_rfs() == rfs
    p.diag_only = False
    with pytest.raises(ValueError, match="diag_only cannot change"):
        m.parameters = p


def test_help_shows_the_docs():
    text = Lwpr.__doc__ + Lwpr.update.__doc__
    assert "receptive fields" in text and "online learning step" in text


def test_wrong_types_in_dicts_and_files_are_clear_errors(tmp_path):
    with pytest.raises(mcnn.ConfigError, match="w_gen"):
        LwprParameters(2, 1, {"w_gen": None})
    with pytest.raises(mcnn.ConfigError, match="init_D"):
        LwprParameters(2, 1, {"init_D": {"a": 1}})
    with pytest.raises(TypeError, match="key 'w_gen': a value of type object has no form"):
        LwprParameters(2, 1, {"w_gen": object()})
    with pytest.raises(TypeError, match="keys must be strings"):
        LwprParameters(2, 1, {1: 0.2})
    with pytest.raises(mcnn.ConfigError, match="unknown key"):
        LwprParameters(2, 1, {"w_gem": 0.2})
    f = open(tmp_path / "s.yaml", "w")
    f.close()
    with pytest.raises(TypeError, match="dict or the path"):
        LwprParameters(2, 1, f)  # a (closed) file object is not a path
    with pytest.raises(TypeError):
        Lwpr.load(f)
    settings = {"init_D": np.float32(3.0), "norm_in": np.array([1.0, 2.0])}  # numpy values convert exactly
    p = LwprParameters(2, 1, settings)
    assert np.array_equal(p.init_D, 3 * np.eye(2)) and np.array_equal(p.norm_in, [1.0, 2.0])
