"""
Gravity fields, rigid-body dynamics and integrators
"""
from __future__ import annotations
import numpy
import numpy.typing
import typing
__all__: list[str] = ['AU', 'Degree2', 'ExactEllipsoid', 'Method', 'P_SUN_1AU', 'PointMass', 'Polyhedron', 'RigidBody', 'SphericalHarmonics', 'SrpCannonball', 'SrpPlates', 'State', 'check_body', 'ellipsoid_coefficients', 'ellipsoid_mesh', 'point_acceleration', 'propagate', 'read_mesh', 'rigid_body_wrench', 'twist_rate']
class PointMass:
    """
    Point-mass (or homogeneous sphere) field U = mu/r in the small-body frame B (docs/design.md section 4).
    """
    def __getstate__(self) -> tuple[float]:
        ...
    def __init__(self, mu: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        mu: GM [m^3/s^2], finite > 0.
        """
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    def acceleration(self, x: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
        """
        Acceleration a = +grad U [m/s^2] at x in B: (3,) -> (3,), (N, 3) -> (N, 3).
        """
    def hessian(self, x: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
        """
        Hessian of U [1/s^2] at x in B (the gravity-gradient torque, Eq. 20 generalised): (..., 3) -> (..., 3, 3).
        """
    def inside(self, x: typing.Any) -> typing.Any:
        """
        True where the model is not valid at x in B: (3,) -> bool, (N, 3) -> (N,) bool.
        """
    def potential(self, x: typing.Any) -> typing.Any:
        """
        Potential U > 0 [m^2/s^2] at x in B: (3,) -> float, (N, 3) -> (N,). ValueError inside the domain.
        """
    @property
    def mu(self) -> float:
        """
        GM of the body [m^3/s^2].
        """
class Degree2:
    """
    Degree-2 field (the paper's Eq. 15-16, corrected in docs/design.md section 4): U = mu/r + mu R^2/r^3 [C20 (3 z^2/r^2 - 1)/2 + 3 C22 (x^2 - y^2)/r^2], C20 and C22 dimensionless. Valid outside the reference sphere |x| >= r_ref.
    """
    @staticmethod
    def from_ellipsoid(mu: typing.SupportsFloat | typing.SupportsIndex, a: typing.SupportsFloat | typing.SupportsIndex, b: typing.SupportsFloat | typing.SupportsIndex, c: typing.SupportsFloat | typing.SupportsIndex) -> Degree2:
        """
        The degree-2 field of a homogeneous ellipsoid with semi-axes a >= b >= c [m] along x, y, z of B: C20 R^2 = (2c^2 - a^2 - b^2)/10, C22 R^2 = (a^2 - b^2)/20, R = a (Eq. 16 corrected).
        """
    def __getstate__(self) -> tuple[float, float, float, float]:
        ...
    def __init__(self, mu: typing.SupportsFloat | typing.SupportsIndex, c20: typing.SupportsFloat | typing.SupportsIndex, c22: typing.SupportsFloat | typing.SupportsIndex, r_ref: typing.SupportsFloat | typing.SupportsIndex) -> None:
        """
        mu [m^3/s^2] > 0; c20, c22 dimensionless (not the paper's printed km^-2 values, see docs/design.md section 9); r_ref [m] > 0.
        """
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    def acceleration(self, x: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
        """
        Acceleration a = +grad U [m/s^2] at x in B: (3,) -> (3,), (N, 3) -> (N, 3).
        """
    def hessian(self, x: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
        """
        Hessian of U [1/s^2] at x in B (the gravity-gradient torque, Eq. 20 generalised): (..., 3) -> (..., 3, 3).
        """
    def inside(self, x: typing.Any) -> typing.Any:
        """
        True where the model is not valid at x in B: (3,) -> bool, (N, 3) -> (N,) bool.
        """
    def potential(self, x: typing.Any) -> typing.Any:
        """
        Potential U > 0 [m^2/s^2] at x in B: (3,) -> float, (N, 3) -> (N,). ValueError inside the domain.
        """
    @property
    def c20(self) -> float:
        """
        C20 (dimensionless).
        """
    @property
    def c22(self) -> float:
        """
        C22 (dimensionless).
        """
    @property
    def mu(self) -> float:
        """
        GM of the body [m^3/s^2].
        """
    @property
    def r_ref(self) -> float:
        """
        Reference radius [m].
        """
class ExactEllipsoid:
    """
    Exterior field of a homogeneous triaxial ellipsoid, semi-axes a, b, c [m] along x, y, z of B, in closed form with Carlson's R_F and R_D (beyond the paper; docs/design.md section 4).
    """
    def __getstate__(self) -> tuple[float, float, float, float]:
        ...
    def __init__(self, mu: typing.SupportsFloat | typing.SupportsIndex, a: typing.SupportsFloat | typing.SupportsIndex, b: typing.SupportsFloat | typing.SupportsIndex, c: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    def acceleration(self, x: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
        """
        Acceleration a = +grad U [m/s^2] at x in B: (3,) -> (3,), (N, 3) -> (N, 3).
        """
    def hessian(self, x: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
        """
        Hessian of U [1/s^2] at x in B (the gravity-gradient torque, Eq. 20 generalised): (..., 3) -> (..., 3, 3).
        """
    def inside(self, x: typing.Any) -> typing.Any:
        """
        True where the model is not valid at x in B: (3,) -> bool, (N, 3) -> (N,) bool.
        """
    def potential(self, x: typing.Any) -> typing.Any:
        """
        Potential U > 0 [m^2/s^2] at x in B: (3,) -> float, (N, 3) -> (N,). ValueError inside the domain.
        """
    @property
    def a(self) -> float:
        """
        Semi-axis along x [m].
        """
    @property
    def b(self) -> float:
        """
        Semi-axis along y [m].
        """
    @property
    def c(self) -> float:
        """
        Semi-axis along z [m].
        """
    @property
    def mu(self) -> float:
        """
        GM of the body [m^3/s^2].
        """
class RigidBody:
    """
    Mass and inertia of the spacecraft: I = blockdiag(J, m I3) (Eq. 12), J about the centre of mass in the spacecraft frame S.
    """
    def __getstate__(self) -> tuple[float, list[float]]:
        ...
    def __init__(self, mass: typing.SupportsFloat | typing.SupportsIndex, inertia: typing.Any) -> None:
        """
        mass [kg] finite > 0; inertia [kg m^2]: (3, 3) symmetric positive definite with principal moments obeying the triangle inequality, or (3,) principal moments.
        """
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    @property
    def inertia(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        Inertia J [kg m^2], (3, 3) (a copy).
        """
    @property
    def mass(self) -> float:
        """
        Mass [kg].
        """
class State:
    """
    A state on TSE(3): R (3, 3) S to N, r (3,) in N [m], omega (3,) [rad/s] and v (3,) [m/s] in S.
    """
    def __init__(self) -> None:
        ...
    @property
    def R(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 3]"]:
        ...
    @R.setter
    def R(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 3]"]) -> None:
        ...
    @property
    def omega(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @omega.setter
    def omega(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def r(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @r.setter
    def r(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def v(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @v.setter
    def v(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
class Method:
    """
    Integrator: 'lgvi' (variational) or 'rkmk4' (Runge-Kutta-Munthe-Kaas).
    
    Members:
    
      lgvi
    
      rkmk4
    """
    __members__: typing.ClassVar[dict[str, Method]]
    lgvi: typing.ClassVar[Method]
    rkmk4: typing.ClassVar[Method]
    @typing.overload
    def __eq__(self, other: Method) -> bool:
        ...
    @typing.overload
    def __eq__(self, other: typing.Any) -> bool:
        ...
    def __getstate__(self) -> int:
        ...
    def __hash__(self) -> int:
        ...
    def __index__(self) -> int:
        ...
    def __init__(self, value: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __int__(self) -> int:
        ...
    @typing.overload
    def __ne__(self, other: Method) -> bool:
        ...
    @typing.overload
    def __ne__(self, other: typing.Any) -> bool:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, state: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    def __str__(self) -> str:
        ...
    @property
    def name(self) -> str:
        ...
    @property
    def value(self) -> int:
        ...
class SphericalHarmonics:
    """
    Spherical-harmonic gravity of degree and order N <= 48 (beyond the paper's C20/C22, Eq. 15-16):
    U = mu/R sum_nm (C_nm V_nm + S_nm W_nm) with (R/r)^(n+1) P_nm(sin phi) e^(i m lambda), no
    Condon-Shortley phase; degree 2 equals Degree2. Cunningham recursion (no pole singularity).
    """
    @staticmethod
    def from_file(path: typing.Any, max_degree: typing.SupportsInt | typing.SupportsIndex = -1) -> SphericalHarmonics:
        """
        Read a coefficient file: header lines 'r_ref <m>', 'mu <m^3/s^2>', 'normalized 0|1', then 'n m Cnm Snm'.
        """
    def __init__(self, mu: typing.SupportsFloat | typing.SupportsIndex, r_ref: typing.SupportsFloat | typing.SupportsIndex, C: typing.Any, S: typing.Any, normalized: bool = False) -> None:
        """
        C, S: (N+1, N+1) arrays indexed [n, m] (m <= n used); C[0, 0] = 1. normalized: fully normalized (4 pi).
        """
    def acceleration(self, x: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
        """
        Acceleration a = grad U [m/s^2] at x in B: (..., 3) -> (..., 3).
        """
    def hessian(self, x: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
        """
        Hessian of U [1/s^2] at x in B (the gravity-gradient torque of Eq. 20 generalised): (..., 3) -> (..., 3, 3).
        """
    def inside(self, x: typing.Any) -> typing.Any:
        """
        True where the model is not valid / the point is inside the body: (..., 3) -> (...).
        """
    def potential(self, x: typing.Any) -> typing.Any:
        """
        Potential U > 0 [m^2/s^2] at x in B, shape (3,) -> float or (..., 3) -> (...).
        """
    @property
    def degree(self) -> int:
        """
        Maximum degree N.
        """
    @property
    def mu(self) -> float:
        """
        GM of the body [m^3/s^2].
        """
    @property
    def r_ref(self) -> float:
        """
        Reference radius [m].
        """
class Polyhedron:
    """
    Exact gravity of a homogeneous polyhedron (Werner & Scheeres 1997): edge and face dyads,
    the 1/r_e log terms and the face solid angles; valid inside and outside the body.
    """
    @staticmethod
    def from_file(path: typing.Any, mu: typing.Any = None, density: typing.Any = None, G: typing.SupportsFloat | typing.SupportsIndex = 6.6743e-11) -> Polyhedron:
        """
        Read an OBJ or ASCII PLY mesh (units of the file: metres).
        """
    def __init__(self, vertices: typing.Any, faces: typing.Any, mu: typing.Any = None, density: typing.Any = None, G: typing.SupportsFloat | typing.SupportsIndex = 6.6743e-11) -> None:
        """
        vertices (V, 3) [m] in B, faces (F, 3) 0-based vertex indices, counter-clockwise seen from outside;
        exactly one of mu [m^3/s^2] or density [kg/m^3]. The mesh must be closed, consistently outward
        oriented and non-degenerate (ValueError naming the first problem).
        """
    def acceleration(self, x: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
        """
        Acceleration a = grad U [m/s^2] at x in B: (..., 3) -> (..., 3).
        """
    def hessian(self, x: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
        """
        Hessian of U [1/s^2] at x in B (the gravity-gradient torque of Eq. 20 generalised): (..., 3) -> (..., 3, 3).
        """
    def inside(self, x: typing.Any) -> typing.Any:
        """
        True where the model is not valid / the point is inside the body: (..., 3) -> (...).
        """
    def laplacian(self, x: typing.Any) -> typing.Any:
        """
        Laplacian of U, -G rho sum omega_f: 0 outside, -4 pi G rho inside. (..., 3) -> (...).
        """
    def potential(self, x: typing.Any) -> typing.Any:
        """
        Potential U > 0 [m^2/s^2] at x in B, shape (3,) -> float or (..., 3) -> (...).
        """
    def solid_angle_sum(self, x: typing.Any) -> typing.Any:
        """
        Sum of the faces' signed solid angles: 4 pi inside, 0 outside.
        """
    @property
    def G_rho(self) -> float:
        """
        G times the density [1/s^2].
        """
    @property
    def center_of_mass(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        """
        Centre of mass of the homogeneous body in the mesh frame (should be ~0 in B).
        """
    @property
    def mu(self) -> float:
        """
        GM of the body [m^3/s^2].
        """
    @property
    def num_edges(self) -> int:
        ...
    @property
    def num_faces(self) -> int:
        ...
    @property
    def num_vertices(self) -> int:
        ...
    @property
    def volume(self) -> float:
        """
        Enclosed volume [m^3].
        """
class SrpCannonball:
    """
    Cannonball SRP: F = -P(d) Cr A s, P(d) = 4.56e-6 N/m^2 (1 AU/d)^2, s the unit
    vector to the sun; enters Eq. 11 as part of the wrench u = [M; F] in S.
    """
    def __init__(self, area: typing.SupportsFloat | typing.SupportsIndex, cr: typing.SupportsFloat | typing.SupportsIndex = 1.0, cp_offset: typing.Any = None) -> None:
        """
        area [m^2], cr in [0, 2], cp_offset: centre of pressure from the CoM in S [m] (torque c x F).
        """
    def wrench(self, R: typing.Any, sun_dir: typing.Any, distance: typing.SupportsFloat | typing.SupportsIndex = 149597870700.0) -> numpy.typing.NDArray[numpy.float64]:
        """
        Wrench [M; F] in S (N m, N). R (..., 3, 3) maps S to N; sun_dir (3,) or (..., 3) in N toward the sun (per sample for a time-varying sun); distance to the sun [m].
        """
    @property
    def area(self) -> float:
        ...
    @property
    def cr(self) -> float:
        ...
class SrpPlates:
    """
    Flat-plate (faceted) SRP: a facet with normal n, area A, specular/diffuse/absorbed
    fractions is lit when n.s > 0; F = -P A cos t [(1 - rs) s + 2 (rs cos t + rd/3) n],
    M = c x F about the CoM (Montenbruck & Gill 3.4). No shadowing.
    """
    @staticmethod
    def box(lx: typing.SupportsFloat | typing.SupportsIndex, ly: typing.SupportsFloat | typing.SupportsIndex, lz: typing.SupportsFloat | typing.SupportsIndex, specular: typing.SupportsFloat | typing.SupportsIndex = 0.0, diffuse: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> SrpPlates:
        """
        Six facets of a box of sides lx, ly, lz [m] centred on the CoM.
        """
    def __init__(self, areas: typing.Any, normals: typing.Any, centroids: typing.Any, specular: typing.Any = 0.0, diffuse: typing.Any = 0.0, absorbed: typing.Any = None) -> None:
        """
        areas (F,) [m^2], normals (F, 3) outward in S, centroids (F, 3) from the CoM in S [m], specular/diffuse/
        absorbed fractions (numbers or (F,)); absorbed defaults to 1 - specular - diffuse.
        """
    def wrench(self, R: typing.Any, sun_dir: typing.Any, distance: typing.SupportsFloat | typing.SupportsIndex = 149597870700.0) -> numpy.typing.NDArray[numpy.float64]:
        """
        Wrench [M; F] in S (N m, N) for R (..., 3, 3) (S to N) and sun_dir (3,) or (..., 3) in N.
        """
    @property
    def num_facets(self) -> int:
        ...
def check_body(mass: typing.SupportsFloat | typing.SupportsIndex, inertia: typing.Any) -> typing.Any:
    """
    The mass-property check every caller uses (dynamics::check_body): None if valid, else what is wrong.
    """
def ellipsoid_coefficients(a: typing.SupportsFloat | typing.SupportsIndex, b: typing.SupportsFloat | typing.SupportsIndex, c: typing.SupportsFloat | typing.SupportsIndex) -> tuple[float, float, float]:
    """
    (c20, c22, r_ref) of a homogeneous ellipsoid, semi-axes a >= b >= c [m] (Eq. 16 corrected, docs/design.md section 4).
    """
def ellipsoid_mesh(a: typing.SupportsFloat | typing.SupportsIndex, b: typing.SupportsFloat | typing.SupportsIndex, c: typing.SupportsFloat | typing.SupportsIndex, level: typing.SupportsInt | typing.SupportsIndex) -> tuple:
    """
    Icosphere mesh of the ellipsoid with semi-axes a, b, c (level k: 20 * 4^k faces) as (vertices, faces).
    """
def point_acceleration(field: typing.Any, r: typing.Any, spin_rate: typing.SupportsFloat | typing.SupportsIndex = 0.0, t: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> numpy.typing.NDArray[numpy.float64]:
    """
    Gravitational acceleration [m/s^2] of a point at r (..., 3) in N at time t for a body spinning at
    spin_rate [rad/s] about z (r_B = R_NB(t)^T r, a_N = R_NB(t) a_B); with spin_rate = 0 or t = 0, N = B.
    """
def propagate(body: typing.Any, field: typing.Any, spin_rate: typing.SupportsFloat | typing.SupportsIndex, R0: typing.Any, r0: typing.Any, omega0: typing.Any, v0: typing.Any, dt: typing.SupportsFloat | typing.SupportsIndex, steps: typing.SupportsInt | typing.SupportsIndex, method: str = 'lgvi', wrench: typing.Any = None, substeps: typing.SupportsInt | typing.SupportsIndex = 1, t0: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> dict:
    """
    Integrate Eq. 11 (g_dot = g V^, I V_dot = ad*_V I V + u_g + u_c) in N for a body spinning at spin_rate
    about z. Returns a dict of arrays t (steps+1,), R (steps+1, 3, 3) (S to N), r (steps+1, 3) in N,
    omega and v (steps+1, 3) in S. method 'lgvi' (Lee-Leok-McClamroch variational integrator, second order,
    symplectic) or 'rkmk4' (Runge-Kutta-Munthe-Kaas, fourth order); each output step is `substeps` equal
    steps; wrench None, [M; F] (6,) held, or (steps, 6) one per step (in S, N m and N).
    """
def read_mesh(path: typing.Any) -> tuple:
    """
    Read an OBJ or ASCII PLY mesh as (vertices (V, 3) [file units], faces (F, 3) 0-based int32), without
    the closedness checks of Polyhedron (a display mesh need not be a valid gravity mesh).
    """
def rigid_body_wrench(field: typing.Any, R: typing.Any, r: typing.Any, m: typing.SupportsFloat | typing.SupportsIndex, J: typing.Any) -> tuple:
    """
    Gravity wrench on the extended spacecraft, returned as (M_S, F_S) in the spacecraft frame S [N m, N].
    R (..., 3, 3) maps S components to B components, r (..., 3) is the centre of mass in B [m]; one of
    them may be unbatched. m [kg] > 0, J [kg m^2] (3, 3) or (3,) principal moments, about the centre of
    mass in S. Force: the corrected Eq. 18 (J_B = R J R^T) plus m grad of the non-central potential;
    torque: M_S = sum eps_ijk (J H_S)_kj e_i with H_S = R^T Hess(U) R (Eq. 20 for a point mass, plus the
    C20/C22 torque the paper omits). Both derive from one second-order potential energy.
    """
def twist_rate(body: RigidBody, V: typing.Any, u: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
    """
    V_dot from Eq. 11, I V_dot = ad*_V I V + u, with V = [omega; v] and u = [M; F] in S (ad* of Eq. 13).
    """
AU: float = 149597870700.0
P_SUN_1AU: float = 4.56e-06
