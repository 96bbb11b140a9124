import math
import os
import pathlib
import subprocess
import sys
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from mcnn.lwpr import LWPR

HERE = pathlib.Path(__file__).resolve().parent


def cross_2D(x1, x2):
    return max(math.exp(-10.0 * x1 * x1), math.exp(-50.0 * x2 * x2), 1.25 * math.exp(-5.0 * (x1 * x1 + x2 * x2)))


def test_the_reference_test_script_runs_unchanged(tmp_path):
    env = dict(os.environ)
    r = subprocess.run([sys.executable, str(HERE / "lwpr_reference_test_port.py")], cwd=tmp_path, env=env,
                       capture_output=True, text=True, check=True)
    lines = r.stdout.splitlines()
    grid = [tuple(map(float, l.split())) for l in lines[:2500]]
    assert len(grid) == 2500
    err = np.array([y - cross_2D(x1, x2) for x1, x2, y in grid])
    # 10 000 noisy samples (σ = 0.1) of the cross: the learned surface is within a few hundredths
    assert np.sqrt(np.mean(err ** 2)) < 0.08
    assert "LWPR model" in r.stdout and "n_data : 10000" in r.stdout
    assert lines[-1] == "Gaussian"
    root = ET.parse(tmp_path / "cross2d.xml").getroot()
    assert root.tag == "lwpr" and len(root.find("sub").findall("rf")) > 5


def test_attributes_follow_the_reference_module():
    m = LWPR(2, 1)
    assert m.nIn == 2 and m.nOut == 1 and m.n_data == 0 and m.kernel == "Gaussian"
    assert m.init_lambda == 0.999 and m.w_gen == 0.1 and m.update_D and m.diag_only and not m.meta
    m.kernel = "bisquare"
    assert m.kernel == "BiSquare"
    with pytest.raises(TypeError, match="Gaussian' or 'BiSquare"):
        m.kernel = "box"
    with pytest.raises(TypeError, match="must be a boolean"):
        m.meta = 1
    with pytest.raises(TypeError, match="must be a number"):
        m.w_gen = "0.2"
    with pytest.raises(TypeError, match="numpy array"):
        m.init_D = [[1, 0], [0, 1]]
    with pytest.raises(ValueError, match="positive definite"):
        m.init_D = np.array([[1.0, 2.0], [2.0, 1.0]])
    m.init_D = 9 * np.eye(2)
    assert np.array_equal(m.init_M, 3 * np.eye(2))
    m.norm_in = np.array([2.0, 3.0])
    assert np.array_equal(m.norm_in, [2.0, 3.0])


def test_argument_rules_follow_the_reference_module():
    m = LWPR(2, 1)
    y = m.update(np.array([0.1, 0.2]), np.array([1.0]))
    assert y.shape == (1,)
    m.update(np.array([[0.1], [0.2]]), np.array([[1.0]]))  # (n, 1) and (1, n) are accepted
    m.update(np.array([[0.1, 0.2]]), np.array([1.0]))
    with pytest.raises(TypeError, match="double precision"):
        m.update([0.1, 0.2], np.array([1.0]))
    with pytest.raises(TypeError, match="double precision"):
        m.update(np.array([1, 2]), np.array([1.0]))
    with pytest.raises(TypeError, match="number of elements"):
        m.update(np.zeros(3), np.array([1.0]))
    with pytest.raises(ValueError, match="NaN"):
        m.update(np.array([np.nan, 0.0]), np.array([1.0]))
    assert m.n_data == 3
    yc, conf = m.predict_conf(np.array([0.1, 0.2]))
    yj, J = m.predict_J(np.array([0.1, 0.2]))
    assert conf.shape == (1,) and J.shape == (1, 2) and yc == pytest.approx(yj)
    assert m.rf_center(0, 0).shape == (2,) and m.rf_D(0, 0).shape == (2, 2)
    with pytest.raises(TypeError, match="output dimension"):
        m.rf_center(1, 0)


def test_write_binary_and_read_back(tmp_path):
    m = LWPR(2, 1)
    m.init_D = 20 * np.eye(2)
    rng = np.random.default_rng(0)
    for _ in range(500):
        x = rng.uniform(-1, 1, 2)
        m.update(x, np.array([x[0] * x[1]]))
    m.write_binary(str(tmp_path / "m.bin"))
    n = LWPR(str(tmp_path / "m.bin"))
    x = np.array([0.3, -0.5])
    assert np.array_equal(n.predict(x), m.predict(x)) and np.array_equal(n.num_rfs, m.num_rfs)
    with pytest.raises(IOError):
        LWPR(str(tmp_path / "missing.bin"))


def test_write_xml_refuses_what_is_not_a_regular_file(tmp_path):
    m = LWPR(1, 1)
    os.mkfifo(tmp_path / "fifo")
    with pytest.raises(IOError, match="not a regular file"):
        m.write_XML(str(tmp_path / "fifo"))
    (tmp_path / "real.xml").write_text("old")
    os.symlink("real.xml", tmp_path / "link.xml")
    m.write_XML(str(tmp_path / "link.xml"))
    assert os.path.islink(tmp_path / "link.xml") and "<lwpr" in (tmp_path / "real.xml").read_text()
