"""
Sensor models: camera, laser altimeter, star tracker, gyro
"""
from __future__ import annotations
import collections.abc
import numpy
import numpy.typing
import typing
__all__: list[str] = ['Altimeter', 'Camera', 'Gyro', 'LandmarkMap', 'Shape', 'StarTracker']
class Shape:
    """
    Triangle mesh of the body (frame B) with a bounding-volume hierarchy for ray casts.
    """
    @staticmethod
    def ellipsoid(a: typing.SupportsFloat | typing.SupportsIndex, b: typing.SupportsFloat | typing.SupportsIndex, c: typing.SupportsFloat | typing.SupportsIndex, level: typing.SupportsInt | typing.SupportsIndex = 4) -> Shape:
        """
        Icosphere tessellation (20 * 4**level faces) of the ellipsoid with semi-axes a, b, c [m].
        """
    @staticmethod
    def from_file(path: typing.Any) -> Shape:
        """
        From an OBJ or ASCII PLY file (the polyhedron gravity's reader).
        """
    def __init__(self, vertices: typing.Any, faces: typing.Any) -> None:
        """
        From arrays (V, 3) and (F, 3); the mesh must be closed and outward (check_mesh).
        """
    def any_hit(self, origin: typing.Any, direction: typing.Any, t_min: typing.SupportsFloat | typing.SupportsIndex, t_max: typing.SupportsFloat | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.bool]:
        """
        Whether the segment t in [t_min, t_max] meets the surface: (..., 3) -> bool (...).
        """
    def first_hit(self, origin: typing.Any, direction: typing.Any, t_min: typing.SupportsFloat | typing.SupportsIndex = 0.0, t_max: typing.SupportsFloat | typing.SupportsIndex = ...) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.int32]]:
        """
        Nearest hit of origin + t direction, (..., 3) each -> (t (...), NaN if none; face (...), -1 if none).
        """
    @property
    def depth(self) -> int:
        """
        BVH depth.
        """
    @property
    def face_count(self) -> int:
        ...
    @property
    def normals(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
class LandmarkMap:
    """
    Surface landmarks (id, position and outward unit normal in B).
    """
    @staticmethod
    def generate(shape: Shape, count: typing.SupportsInt | typing.SupportsIndex, seed: typing.SupportsInt | typing.SupportsIndex = 0) -> LandmarkMap:
        """
        count landmarks spread evenly over the shape (farthest-point selection), from a seed.
        """
    @staticmethod
    def read(path: typing.Any) -> LandmarkMap:
        """
        Read 'id x y z nx ny nz' lines ('#' comments).
        """
    def __init__(self, ids: collections.abc.Sequence[typing.SupportsInt | typing.SupportsIndex], positions: typing.Any, normals: typing.Any) -> None:
        ...
    def __len__(self) -> int:
        ...
    def perturbed(self, sigma: typing.SupportsFloat | typing.SupportsIndex, seed: typing.SupportsInt | typing.SupportsIndex = 0) -> LandmarkMap:
        """
        A copy with positions + N(0, sigma^2 I) [m] (the map error).
        """
    def write(self, path: typing.Any) -> None:
        ...
    @property
    def ids(self) -> numpy.typing.NDArray[numpy.int64]:
        ...
    @property
    def normals(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
    @property
    def positions(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
class Camera:
    """
    Pinhole camera (C: x right, y down, z boresight), mounted by R_SC at t_S.
    """
    def __init__(self, fx: typing.SupportsFloat | typing.SupportsIndex, fy: typing.SupportsFloat | typing.SupportsIndex, cx: typing.SupportsFloat | typing.SupportsIndex, cy: typing.SupportsFloat | typing.SupportsIndex, width: typing.SupportsInt | typing.SupportsIndex, height: typing.SupportsInt | typing.SupportsIndex, R_SC: typing.Any = ..., t_S: typing.Any = ..., sigma_px: typing.SupportsFloat | typing.SupportsIndex = 0.5, max_emission: typing.SupportsFloat | typing.SupportsIndex = 1.2217304763960306, max_incidence: typing.SupportsFloat | typing.SupportsIndex = 1.3962634015954636, occlusion_tol: typing.SupportsFloat | typing.SupportsIndex = 0.5) -> None:
        ...
    def image(self, shape: Shape, landmarks: LandmarkMap, R: typing.Any, r: typing.Any, R_NB: typing.Any, sun_N: typing.Any, noise: typing.Any = None) -> dict:
        """
        Simulated image(s): dict of count (...), index (..., L) of the landmarks seen (-1 padded), pixel
        (..., L, 2) (NaN padded; + sigma_px * noise, standard-normal draws (..., L, 2), if given) and
        visibility (..., L): 0 visible, 1 emission, 2 incidence, 3 behind, 4 outside_image, 5 occluded.
        """
    def jacobian(self, R: typing.Any, r: typing.Any, p_N: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
        """
        d pixel / d xi (..., 2, 12), xi = [Theta, rho, d_omega, d_v] of the TSE(3) retraction.
        """
    def predict(self, R: typing.Any, r: typing.Any, p_N: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
        """
        Noise-free pixel (..., 2) of the landmark p_N (in N) from the pose (R (S to N), r in N).
        """
    @property
    def fx(self) -> float:
        ...
    @property
    def fy(self) -> float:
        ...
    @property
    def sigma_px(self) -> float:
        ...
class Altimeter:
    """
    Laser altimeter: range along boresight_S from t_S to the first surface hit.
    """
    def __init__(self, boresight_S: typing.Any = ..., t_S: typing.Any = ..., max_range: typing.SupportsFloat | typing.SupportsIndex = 7000.0, sigma: typing.SupportsFloat | typing.SupportsIndex = 0.1) -> None:
        ...
    def measure(self, shape: Shape, R: typing.Any, r: typing.Any, R_NB: typing.Any, noise: typing.Any = None) -> dict:
        """
        Returns dict of range (...) [m] (NaN: no return; + sigma * noise if given), face (...) and the
        Jacobian d range / d xi (..., 12) of the noise-free range (zero without a return).
        """
class StarTracker:
    """
    Star tracker: attitude of the tracker frame T (boresight T z) in N.
    """
    @staticmethod
    def residual(z_meas: typing.Any, z_pred: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
        """
        log(z_pred^T z_meas) (..., 3), in T.
        """
    def __init__(self, R_ST: typing.Any = ..., misalignment: typing.Any = ..., sigma_cross: typing.SupportsFloat | typing.SupportsIndex = 2.42406840554768e-05, sigma_boresight: typing.SupportsFloat | typing.SupportsIndex = 0.0001939254724438144) -> None:
        ...
    def measure(self, R: typing.Any, noise: typing.Any = None) -> numpy.typing.NDArray[numpy.float64]:
        """
        R_NT (..., 3, 3): R R_ST without noise (the filter's prediction), or with the misalignment and
        the noise diag(sigma_cross, sigma_cross, sigma_boresight) * noise (standard-normal draws (..., 3)).
        """
    @property
    def covariance(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        ...
    @property
    def jacobian(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 12]"]:
        ...
class Gyro:
    """
    Rate gyro in S: white noise (ARW) and a random-walk bias (RRW).
    """
    def __init__(self, arw: typing.SupportsFloat | typing.SupportsIndex, rrw: typing.SupportsFloat | typing.SupportsIndex, initial_bias_sigma: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
        ...
    def bias_process_covariance(self, dt: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        ...
    def bias_step(self, bias: typing.Any, noise: typing.Any, dt: typing.SupportsFloat | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
        """
        bias + rrw * sqrt(dt) * noise (..., 3).
        """
    def covariance(self, dt: typing.SupportsFloat | typing.SupportsIndex) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        ...
    def measure(self, omega: typing.Any, bias: typing.Any, noise: typing.Any, dt: typing.SupportsFloat | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
        """
        omega + bias + arw / sqrt(dt) * noise (..., 3).
        """
    @property
    def arw(self) -> float:
        ...
    @property
    def rrw(self) -> float:
        ...
