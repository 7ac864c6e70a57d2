"""
Geometric tracking control and guidance
"""
from __future__ import annotations
import numpy
import numpy.typing
import typing
__all__: list[str] = ['Hover', 'Orbit', 'Saturation', 'TrackingController', 'TrackingGains', 'TrackingOptions', 'TranslationFrame', 'morse', 'rotation_from_euler', 'rotation_from_rotvec']
class TranslationFrame:
    """
    Frame of the translational tracking law.
    
    Members:
    
      inertial
    
      literal
    
      body
    """
    __members__: typing.ClassVar[dict[str, TranslationFrame]]
    body: typing.ClassVar[TranslationFrame]
    inertial: typing.ClassVar[TranslationFrame]
    literal: typing.ClassVar[TranslationFrame]
    @typing.overload
    def __eq__(self, other: TranslationFrame) -> bool:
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
    def __ne__(self, other: TranslationFrame) -> bool:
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
class Saturation:
    """
    Force and torque limits: by norm or per axis.
    
    Members:
    
      norm
    
      per_axis
    """
    __members__: typing.ClassVar[dict[str, Saturation]]
    norm: typing.ClassVar[Saturation]
    per_axis: typing.ClassVar[Saturation]
    @typing.overload
    def __eq__(self, other: Saturation) -> bool:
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
    def __ne__(self, other: Saturation) -> bool:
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
class TrackingGains:
    """
    Gains k11, k12, k21, k22, kappa > 0 and Morse weights a1 > a2 > a3 >= 1.
    """
    def __init__(self) -> None:
        ...
    def valid(self) -> bool:
        ...
    @property
    def a1(self) -> float:
        ...
    @a1.setter
    def a1(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def a2(self) -> float:
        ...
    @a2.setter
    def a2(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def a3(self) -> float:
        ...
    @a3.setter
    def a3(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def k11(self) -> float:
        ...
    @k11.setter
    def k11(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def k12(self) -> float:
        ...
    @k12.setter
    def k12(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def k21(self) -> float:
        ...
    @k21.setter
    def k21(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def k22(self) -> float:
        ...
    @k22.setter
    def k22(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def kappa(self) -> float:
        ...
    @kappa.setter
    def kappa(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class TrackingOptions:
    """
    Options of the tracking law (frame, compensation, limits).
    """
    feedforward: bool
    frame: TranslationFrame
    gravity_compensation: bool
    saturation: Saturation
    def __init__(self) -> None:
        ...
    @property
    def max_force(self) -> float:
        ...
    @max_force.setter
    def max_force(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def max_torque(self) -> float:
        ...
    @max_torque.setter
    def max_torque(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class TrackingController:
    """
    Geometric tracking controller on TSE(3) (paper Eq. 51-56, docs/design.md section 7).
    """
    def __init__(self, mass: typing.SupportsFloat | typing.SupportsIndex, inertia: typing.Any, k1: tuple[typing.SupportsFloat | typing.SupportsIndex, typing.SupportsFloat | typing.SupportsIndex], k2: tuple[typing.SupportsFloat | typing.SupportsIndex, typing.SupportsFloat | typing.SupportsIndex], kappa: typing.SupportsFloat | typing.SupportsIndex, a: tuple[typing.SupportsFloat | typing.SupportsIndex, typing.SupportsFloat | typing.SupportsIndex, typing.SupportsFloat | typing.SupportsIndex], frame: str = 'inertial', gravity_compensation: bool = False, feedforward: bool = False, max_force: typing.Any = None, max_torque: typing.Any = None, saturation: str = 'norm') -> None:
        ...
    def errors(self, R: typing.Any, r: typing.Any, omega: typing.Any, v: typing.Any, ref_R: typing.Any, ref_r: typing.Any, ref_v: typing.Any, ref_a: typing.Any, ref_omega: typing.Any, ref_omega_dot: typing.Any) -> dict:
        ...
    def lyapunov(self, R: typing.Any, r: typing.Any, omega: typing.Any, v: typing.Any, ref_R: typing.Any, ref_r: typing.Any, ref_v: typing.Any, ref_a: typing.Any, ref_omega: typing.Any, ref_omega_dot: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
        ...
    def wrench(self, R: typing.Any, r: typing.Any, omega: typing.Any, v: typing.Any, ref_R: typing.Any, ref_r: typing.Any, ref_v: typing.Any, ref_a: typing.Any, ref_omega: typing.Any, ref_omega_dot: typing.Any, gravity_wrench: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
        """
        u_c = [M; F] in S (Eq. 56), batched over leading axes.
        """
    @property
    def inertia(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
    @property
    def mass(self) -> float:
        ...
class Hover:
    """
    Hover guidance: a point fixed in B (spinning about z) or in N.
    """
    def __init__(self, point: typing.Any, frame: str = 'body', spin_rate: typing.SupportsFloat | typing.SupportsIndex = 0.0, attitude: typing.Any = None) -> None:
        ...
    def reference(self, t: typing.Any) -> dict:
        """
        Reference at time(s) t: dict of R, r, v, a, omega, omega_dot (batched over t).
        """
class Orbit:
    """
    Orbit guidance: the closest point of a Keplerian reference orbit.
    """
    def __init__(self, mu: typing.SupportsFloat | typing.SupportsIndex, a: typing.SupportsFloat | typing.SupportsIndex, e: typing.SupportsFloat | typing.SupportsIndex, i: typing.SupportsFloat | typing.SupportsIndex, raan: typing.SupportsFloat | typing.SupportsIndex, argp: typing.SupportsFloat | typing.SupportsIndex, m0: typing.SupportsFloat | typing.SupportsIndex, samples: typing.SupportsInt | typing.SupportsIndex = 3600, mode: str = 'sampled', attitude: typing.Any = None) -> None:
        ...
    def distance(self, r: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
        """
        Distance from r (..., 3) to the orbit (its closest point), m.
        """
    def reference(self, t: typing.SupportsFloat | typing.SupportsIndex, r: typing.Any) -> dict:
        """
        Reference for position(s) r (..., 3) in N: dict of arrays.
        """
    def state_at_time(self, t: typing.SupportsFloat | typing.SupportsIndex) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
        """
        (r, v) in N reached at time t from the mean anomaly m0 (Kepler's equation).
        """
    @property
    def mu(self) -> float:
        ...
    @property
    def period(self) -> float:
        ...
    @property
    def samples(self) -> int:
        ...
def morse(eps_R: typing.Any, a: typing.Any) -> tuple[float, numpy.typing.NDArray[numpy.float64]]:
    """
    (Phi, s): Morse potential tr(A(I - eps_R)) and its gradient s (Eq. 55).
    """
def rotation_from_euler(angles: typing.Any, sequence: str) -> numpy.typing.NDArray[numpy.float64]:
    ...
def rotation_from_rotvec(rotvec: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
    ...
