"""tse3gnc.sensors through the bindings: batched numpy in and out, checked against independent numpy
computations (a vectorised ray-triangle test over every face, the pinhole formula, central differences of
the TSE(3) retraction), and argument errors that name the field."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from tse3gnc import sensors
from tse3gnc.lie import so3_exp

DATA = Path(__file__).resolve().parents[2] / "scenarios" / "data"
MESH = DATA / "bennu_v20_spc_5000f.obj"


def read_obj(path: Path) -> tuple[np.ndarray, np.ndarray]:
    v, f = [], []
    for line in path.read_text().splitlines():
        p = line.split()
        if p and p[0] == "v":
            v.append([float(x) for x in p[1:4]])
        elif p and p[0] == "f":
            f.append([int(x.split("/")[0]) - 1 for x in p[1:4]])
    return np.array(v), np.array(f)


@pytest.fixture(scope="module")
def bennu():
    v, f = read_obj(MESH)
    return sensors.Shape.from_file(MESH), v, f


def brute_range(v: np.ndarray, f: np.ndarray, o: np.ndarray, d: np.ndarray) -> float:
    """Nearest t > 0 of o + t d over all faces (Moller-Trumbore, vectorised); NaN if none."""
    a, b, c = v[f[:, 0]], v[f[:, 1]], v[f[:, 2]]
    e1, e2 = b - a, c - a
    p = np.cross(d, e2)
    det = np.einsum("ij,ij->i", e1, p)
    ok = np.abs(det) > 1e-14 * np.linalg.norm(e1, axis=1) * np.linalg.norm(e2, axis=1)
    inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
    s = o - a
    u = np.einsum("ij,ij->i", s, p) * inv
    q = np.cross(s, e1)
    w = (q @ d) * inv
    t = np.einsum("ij,ij->i", e2, q) * inv
    hit = ok & (u >= 0) & (u <= 1) & (w >= 0) & (u + w <= 1) & (t >= 0)
    return float(t[hit].min()) if hit.any() else float("nan")


def look_at(eye: np.ndarray, target: np.ndarray) -> np.ndarray:
    """R (S to N) with S z toward the target."""
    z = (target - eye) / np.linalg.norm(target - eye)
    up = np.array([0.0, 0.0, 1.0]) if abs(z[2]) < 0.9 else np.array([1.0, 0.0, 0.0])
    x = np.cross(up, z)
    x /= np.linalg.norm(x)
    return np.column_stack([x, np.cross(z, x), z])


def retract(R: np.ndarray, r: np.ndarray, xi: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """phi((R, r), xi) to the order the central differences need: R exp(Theta^), r + R J(Theta) rho."""
    th, rho = xi[:3], xi[3:6]
    n = np.linalg.norm(th)
    K = np.array([[0, -th[2], th[1]], [th[2], 0, -th[0]], [-th[1], th[0], 0]])
    J = np.eye(3) + (1 - np.cos(n)) / n**2 * K + (n - np.sin(n)) / n**3 * K @ K if n > 0 else np.eye(3)
    return R @ so3_exp(th), r + R @ J @ rho


def test_first_hit_batched_equals_brute_force(bennu):
    shape, v, f = bennu
    rng = np.random.default_rng(0)
    o = rng.normal(size=(4, 6, 3))
    o *= rng.uniform(400, 1500, size=(4, 6, 1)) / np.linalg.norm(o, axis=-1, keepdims=True)
    d = rng.normal(size=(4, 6, 3)) * 150 - o
    d /= np.linalg.norm(d, axis=-1, keepdims=True)
    t, face = shape.first_hit(o, d)
    assert t.shape == (4, 6) and face.shape == (4, 6)
    ref = np.array(
        [brute_range(v, f, oo, dd) for oo, dd in zip(o.reshape(-1, 3), d.reshape(-1, 3), strict=True)]
    )
    np.testing.assert_allclose(t.ravel(), ref, rtol=1e-10, equal_nan=True)
    assert np.array_equal(face.ravel() < 0, np.isnan(ref))
    assert 0 < np.isnan(ref).sum() < ref.size
    hit = ~np.isnan(ref)
    assert shape.any_hit(o, d, 0.0, 1e5).ravel().tolist() == hit.tolist()


def test_camera_predict_hand_case_and_jacobian_by_central_differences():
    cam = sensors.Camera(fx=1000, fy=1200, cx=500, cy=400, width=1000, height=800)
    uv = cam.predict(np.eye(3), [0, 0, -1000.0], np.array([[10.0, -20, 0], [0, 0, 0]]))
    np.testing.assert_allclose(uv, [[510.0, 376.0], [500.0, 400.0]], atol=1e-12)
    R_SC = so3_exp([0.02, -0.03, 0.4])
    cam = sensors.Camera(2900, 2950, 511.5, 500, 1024, 1000, R_SC=R_SC, t_S=[0.3, -0.2, 0.5])
    rng = np.random.default_rng(1)
    for _ in range(5):
        p = rng.normal(size=3) * 100
        r = rng.normal(size=3)
        r *= 1000 / np.linalg.norm(r)
        # Boresight R R_SC e_z toward p, with a random roll about it.
        R = look_at(r, p) @ so3_exp([0, 0, rng.uniform(-3, 3)]) @ R_SC.T
        H = cam.jacobian(R, r, p)
        fd = np.empty((2, 12))
        for i in range(12):
            e = np.zeros(12)
            e[i] = 1e-6 if i < 3 else 1e-3
            Rp, rp = retract(R, r, e)
            Rm, rm = retract(R, r, -e)
            fd[:, i] = (cam.predict(Rp, rp, p) - cam.predict(Rm, rm, p)) / (2 * e[i])
        np.testing.assert_allclose(H, fd, atol=1e-6 * np.abs(H).max())
        assert not H[:, 6:].any()


def test_camera_image_batched(bennu):
    shape, _, _ = bennu
    lm = sensors.LandmarkMap.generate(shape, 150, seed=3)
    cam = sensors.Camera(2900, 2900, 511.5, 511.5, 1024, 1024, sigma_px=0.5)
    eyes = np.array([[1100.0, 300, 200], [-200, 1200, -300], [100, -300, 1150]])
    R = np.stack([look_at(e, np.zeros(3)) for e in eyes])
    R_NB = sensors.rotation_NB(4.06e-4, np.array([0.0, 100.0, 2000.0]))
    sun = eyes / np.linalg.norm(eyes, axis=1, keepdims=True)
    noise = np.random.default_rng(2).normal(size=(3, 150, 2))
    img = cam.image(shape, lm, R, eyes, R_NB, sun, noise=noise)
    assert img["count"].shape == (3,) and img["pixel"].shape == (3, 150, 2)
    assert (img["count"] == (img["visibility"] == 0).sum(axis=1)).all()
    assert (img["count"] > 5).all()
    for k in range(3):
        n = img["count"][k]
        idx = img["index"][k, :n]
        assert (img["index"][k, n:] == -1).all() and np.isnan(img["pixel"][k, n:]).all()
        p_N = lm.positions[idx] @ R_NB[k].T
        ideal = cam.predict(R[k], eyes[k], p_N)
        np.testing.assert_allclose(img["pixel"][k, :n] - ideal, 0.5 * noise[k, :n], atol=1e-9)
        # Seen landmarks face the camera and the Sun within the limits.
        n_N = lm.normals[idx] @ R_NB[k].T
        to_cam = eyes[k] - p_N
        cos_e = np.einsum("ij,ij->i", n_N, to_cam) / np.linalg.norm(to_cam, axis=1)
        assert (cos_e >= np.cos(np.radians(70)) - 1e-12).all()
    assert sensors.VISIBILITY[int(img["visibility"].max())] in sensors.VISIBILITY


def test_altimeter_against_brute_force(bennu):
    shape, v, f = bennu
    alt = sensors.Altimeter(max_range=1500.0, sigma=0.1)
    eyes = np.array([[900.0, 100, 0], [0, 0, 1300], [100, -2000, 0], [800, 0, 0]])
    R = np.stack([look_at(e, np.zeros(3)) for e in eyes])
    R[3] = look_at(eyes[3], np.array([800.0, 1000, 0]))  # looking away: no return
    out = alt.measure(shape, R, eyes, np.eye(3))
    ref = np.array([brute_range(v, f, e, Ri[:, 2]) for e, Ri in zip(eyes, R, strict=True)])
    ref[ref > 1500] = np.nan
    np.testing.assert_allclose(out["range"], ref, rtol=1e-10, equal_nan=True)
    assert np.isnan(out["range"][2:]).all() and (out["face"][2:] == -1).all()
    assert not out["jacobian"][2:].any() and out["jacobian"][:2, 3:6].any()
    noisy = alt.measure(shape, R, eyes, np.eye(3), noise=np.full(4, 2.0))
    np.testing.assert_allclose(noisy["range"][:2] - out["range"][:2], 0.2, atol=1e-9)
    assert np.isnan(noisy["range"][2:]).all()


def test_star_tracker_and_gyro_batched():
    st = sensors.StarTracker(sigma_cross=3 * sensors.ARCSEC, sigma_boresight=30 * sensors.ARCSEC)
    R = so3_exp(np.random.default_rng(3).normal(size=(5, 3)))
    n = np.random.default_rng(4).normal(size=(5, 3))
    z = st.measure(R, noise=n)
    y = sensors.StarTracker.residual(z, st.measure(R))
    np.testing.assert_allclose(y, n * np.array([3, 3, 30]) * sensors.ARCSEC, rtol=1e-9)
    np.testing.assert_allclose(st.covariance, np.diag([3.0, 3, 30]) ** 2 * sensors.ARCSEC**2)
    g = sensors.Gyro(arw=1e-5, rrw=1e-7)
    w = g.measure(np.zeros((5, 3)), np.ones(3) * 1e-4, n, dt=0.25)
    np.testing.assert_allclose(w, 1e-4 + 1e-5 / 0.5 * n)
    np.testing.assert_allclose(g.bias_step(np.zeros(3), n, 0.25), 1e-7 * 0.5 * n)
    np.testing.assert_allclose(g.covariance(0.25), np.eye(3) * 4e-10)


def test_landmark_file_and_bad_input(tmp_path, bennu):
    shape, v, f = bennu
    lm = sensors.LandmarkMap.generate(shape, 20, seed=1)
    lm.write(tmp_path / "lm.txt")
    back = sensors.LandmarkMap.read(tmp_path / "lm.txt")
    np.testing.assert_array_equal(back.positions, lm.positions)
    assert len(back) == 20 and list(back.ids) == list(range(20))
    (tmp_path / "bad.txt").write_text("1 0 0 300 0 0 1\n2 nan 0 300 0 0 1\n")
    with pytest.raises(ValueError, match=r"line 2: field 'x' must be a finite number"):
        sensors.LandmarkMap.read(tmp_path / "bad.txt")
    (tmp_path / "dup.txt").write_text("1 0 0 300 0 0 1\n1 1 0 300 0 0 1\n")
    with pytest.raises(ValueError, match=r"duplicate id 1"):
        sensors.LandmarkMap.read(tmp_path / "dup.txt")
    with pytest.raises(ValueError, match=r"camera.fx \(focal length, px\) must be a finite number > 0"):
        sensors.Camera(0, 1000, 500, 500, 1000, 1000)
    with pytest.raises(ValueError, match=r"no faces \(empty mesh\)"):
        sensors.Shape(np.zeros((0, 3)), np.zeros((0, 3)))
    with pytest.raises(ValueError, match=r"landmarks\[1\].id: duplicate id 7"):
        sensors.LandmarkMap([7, 7], np.ones((2, 3)), np.tile([0, 0, 1.0], (2, 1)))
    with pytest.raises(ValueError, match=r"argument 'r' has leading shape"):
        sensors.Camera(1000, 1000, 500, 500, 1000, 1000).predict(
            np.tile(np.eye(3), (2, 1, 1)), np.ones((3, 3)), [0, 0, 1]
        )
    with pytest.raises(ValueError, match=r"argument 'R' must hold rotation matrices"):
        sensors.Camera(1000, 1000, 500, 500, 1000, 1000).predict(2 * np.eye(3), np.zeros(3), [0, 0, 1])
    with pytest.raises(ValueError, match=r"altimeter.sigma"):
        sensors.Altimeter(sigma=0.0)
    # The scenario's shape: its gravity mesh, or the ellipsoid.
    s = sensors.shape_from_config(
        {"model": "polyhedron", "file": "data/bennu_v20_spc_5000f.obj"}, [1, 1, 1], DATA.parent
    )
    assert s.face_count == 5000
    assert sensors.shape_from_config({"model": "degree2"}, [282.5, 267.5, 254.0], level=2).face_count == 320
