"""Morphology and the vectorised aerodynamic load of one wing."""

import pickle

import numpy as np
import pytest

import danaus
from conftest import run_cli


@pytest.fixture(scope="module")
def aero():
    return danaus.aero.QuasiSteady()


def random_states(n, seed=1):
    rng = np.random.default_rng(seed)
    # Random rotations from normalised quaternions.
    q = rng.normal(size=(n, 4))
    q /= np.linalg.norm(q, axis=1)[:, None]
    w, x, y, z = q.T
    Q = np.stack(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
            [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
            [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
        ]
    ).transpose(2, 0, 1)
    omega = rng.normal(scale=20.0, size=(n, 3))
    v = rng.normal(scale=1.0, size=(n, 3))
    return Q, omega, v


def test_vectorised_equals_one_state_at_a_time(aero):
    Q, omega, v = random_states(50)
    many = aero.wing_load("right", Q, omega, thorax_velocity=v)
    assert set(many) >= {"force", "moment", "lift", "drag", "rotational"}
    for k in range(50):
        one = aero.wing_load("right", Q[k], omega[k], thorax_velocity=v[k])
        for part, values in many.items():
            np.testing.assert_array_equal(values[k], one[part][0], err_msg=part)


def test_shapes_dtypes_and_parts(aero):
    Q, omega, v = random_states(200)
    load = aero.wing_load("left", Q, omega, thorax_velocity=v, wind=[0.5, 0.0, 0.0])
    for part, values in load.items():
        assert values.shape == (200, 3) and values.dtype == np.float64, part
    # The resultant is the sum of its parts (section III: force and moment breakdown).
    f = load["lift"] + load["drag"] + load["rotational"] + load["added_mass"] + load["rotational_drag"]
    np.testing.assert_allclose(load["force"], f, rtol=0, atol=1e-13 * np.abs(load["force"]).max())
    # Non-contiguous and broadcast inputs are accepted.
    Qt = np.ascontiguousarray(Q.transpose(0, 2, 1)).transpose(0, 2, 1)
    np.testing.assert_array_equal(aero.wing_load("left", Qt, omega, thorax_velocity=v, wind=[0.5, 0, 0])["force"], load["force"])


def test_translational_load_is_quadratic_in_speed(aero):
    # A wing that does not rotate in a uniform stream sees no rotational force (alpha_dot
    # = 0), and lift and drag go as |U|^2 (eqs. (23)-(26)): doubling the speed multiplies
    # the load by 4, up to rounding.
    n = 100
    rng = np.random.default_rng(7)
    Q, _, _ = random_states(n, seed=3)
    v = rng.normal(size=(n, 3))
    zero = np.zeros((n, 3))
    a = aero.wing_load("right", Q, zero, thorax_velocity=v)
    b = aero.wing_load("right", Q, zero, thorax_velocity=2 * v)
    scale = np.abs(a["force"]).max()
    np.testing.assert_allclose(b["force"], 4 * a["force"], atol=1e-12 * scale)
    np.testing.assert_allclose(b["moment"], 4 * a["moment"], atol=1e-12 * np.abs(a["moment"]).max())
    assert np.abs(a["rotational"]).max() <= 1e-15 * scale


def test_bad_inputs(aero):
    Q, omega, _ = random_states(4)
    with pytest.raises(ValueError, match="attitude"):
        aero.wing_load("right", Q[:, :2], omega)
    with pytest.raises(ValueError, match="states"):
        aero.wing_load("right", Q, omega[:3])
    with pytest.raises(ValueError, match="side"):
        aero.wing_load("up", Q, omega)
    bad = omega.copy()
    bad[2, 1] = np.nan
    with pytest.raises(ValueError, match="not finite"):
        aero.wing_load("right", Q, bad)
    with pytest.raises(ValueError, match="wind"):
        aero.wing_load("right", Q, omega, wind=np.zeros((4, 3)))


def test_morphology_is_consistent(cli):
    m = danaus.Morphology.monarch()
    # Eq. (50): the total mass is the sum of the parts (two wings).
    assert m.total_mass == pytest.approx(m.thorax_mass + 2 * m.wing_mass + m.abdomen_mass, rel=1e-15)
    mm = m.mass_model()
    assert mm["thorax_inertia"].shape == (3, 3) and mm["right_wing"]["joint"].shape == (3,)
    np.testing.assert_array_equal(mm["right_wing"]["joint"], m.right_wing_root)
    # Eq. (10): the area is the integral of the chord (Simpson on 20 001 points: the
    # chord is smooth, so the quadrature error is far below 1e-6 relative).
    r = np.linspace(0.0, m.span, 20001)
    c = m.chord(r)
    h = r[1] - r[0]
    simpson = h / 3 * (c[0] + c[-1] + 4 * c[1:-1:2].sum() + 2 * c[2:-1:2].sum())
    assert simpson == pytest.approx(m.area, rel=1e-6)
    assert m.chord(np.array([-0.01, 2 * m.span])).tolist() == [0.0, 0.0]
    p = m.wing_parameters()
    assert p["aspect_ratio"] == pytest.approx(m.span**2 / m.area, rel=1e-12)
    # The table is the command line's.
    out = run_cli(cli, "morphology", quiet=False)
    assert out.returncode == 0 and m.table().strip() == out.stdout.strip()
    back = pickle.loads(pickle.dumps(m))
    assert back.to_toml() == m.to_toml() and back.total_mass == m.total_mass


def test_morphology_errors(tmp_path):
    with pytest.raises(danaus.MorphologyError):
        danaus.Morphology.from_toml("[thorax]\nmass = -1.0\n")
    bad = tmp_path / "bad_insect.toml"
    bad.write_text("not toml at all [[[")
    with pytest.raises(danaus.MorphologyError, match="bad_insect.toml"):
        danaus.Morphology.load(bad)
    # A morphology drives mocap's measured force and the aerodynamic model.
    assert danaus.aero.QuasiSteady(danaus.Morphology.monarch()).nodes > 0
