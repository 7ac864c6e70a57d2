"""
Closed-loop simulation
"""
from __future__ import annotations
import numpy
import numpy.typing
import tse3gnc._core.control
import tse3gnc._core.dynamics
import tse3gnc._core.sensors
import typing
__all__: list[str] = ['ClosedLoop', 'ClosedLoopConfig', 'FilterType', 'Measurement', 'Nav', 'OpticalClosedLoop', 'OpticalConfig', 'SensorFaults', 'Status', 'Termination', 'truth_steps_per_filter_step']
class Status:
    """
    Outcome of a filter or integrator step (tse3gnc::Status, conventions.hpp).
    
    Members:
    
      ok
    
      repaired
    
      rejected
    
      non_finite_input
    
      gated
    
      inside_body
    
      not_converged
    
      invalid_argument
    """
    __members__: typing.ClassVar[dict[str, Status]]
    gated: typing.ClassVar[Status]
    inside_body: typing.ClassVar[Status]
    invalid_argument: typing.ClassVar[Status]
    non_finite_input: typing.ClassVar[Status]
    not_converged: typing.ClassVar[Status]
    ok: typing.ClassVar[Status]
    rejected: typing.ClassVar[Status]
    repaired: typing.ClassVar[Status]
    @typing.overload
    def __eq__(self, other: Status) -> bool:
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
    def __ne__(self, other: Status) -> bool:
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
class Nav:
    """
    What guidance and control see: the filter's estimate or the truth.
    
    Members:
    
      estimate
    
      truth
    """
    __members__: typing.ClassVar[dict[str, Nav]]
    estimate: typing.ClassVar[Nav]
    truth: typing.ClassVar[Nav]
    @typing.overload
    def __eq__(self, other: Nav) -> bool:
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
    def __ne__(self, other: Nav) -> bool:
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
class FilterType:
    """
    The navigation filter of the loop.
    
    Members:
    
      ukf
    
      ekf
    
      iekf
    """
    __members__: typing.ClassVar[dict[str, FilterType]]
    ekf: typing.ClassVar[FilterType]
    iekf: typing.ClassVar[FilterType]
    ukf: typing.ClassVar[FilterType]
    @typing.overload
    def __eq__(self, other: FilterType) -> bool:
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
    def __ne__(self, other: FilterType) -> bool:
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
class Measurement:
    """
    The sensor model (filter/measurement.hpp).
    
    Members:
    
      pose
    
      se3_log
    """
    __members__: typing.ClassVar[dict[str, Measurement]]
    pose: typing.ClassVar[Measurement]
    se3_log: typing.ClassVar[Measurement]
    @typing.overload
    def __eq__(self, other: Measurement) -> bool:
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
    def __ne__(self, other: Measurement) -> bool:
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
class Termination:
    """
    Why a run ended.
    
    Members:
    
      running
    
      completed
    
      truth_failed
    
      collision
    
      bad_config
    """
    __members__: typing.ClassVar[dict[str, Termination]]
    bad_config: typing.ClassVar[Termination]
    collision: typing.ClassVar[Termination]
    completed: typing.ClassVar[Termination]
    running: typing.ClassVar[Termination]
    truth_failed: typing.ClassVar[Termination]
    @typing.overload
    def __eq__(self, other: Termination) -> bool:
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
    def __ne__(self, other: Termination) -> bool:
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
class SensorFaults:
    """
    Sensor faults at the filter rate; start times < 0 disable a window.
    """
    def __init__(self) -> None:
        ...
    @property
    def burst_duration(self) -> float:
        ...
    @burst_duration.setter
    def burst_duration(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def burst_factor(self) -> float:
        ...
    @burst_factor.setter
    def burst_factor(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def burst_start(self) -> float:
        ...
    @burst_start.setter
    def burst_start(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def dropout_probability(self) -> float:
        ...
    @dropout_probability.setter
    def dropout_probability(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def outlier_probability(self) -> float:
        ...
    @outlier_probability.setter
    def outlier_probability(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def outlier_sigma(self) -> float:
        ...
    @outlier_sigma.setter
    def outlier_sigma(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def stuck_duration(self) -> float:
        ...
    @stuck_duration.setter
    def stuck_duration(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def stuck_start(self) -> float:
        ...
    @stuck_start.setter
    def stuck_start(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class ClosedLoopConfig:
    """
    The closed-loop configuration (sim/config.hpp), in SI units.
    """
    body: tse3gnc._core.dynamics.RigidBody
    control: tse3gnc._core.control.TrackingOptions
    faults: SensorFaults
    field: typing.Any
    filter: FilterType
    gains: tse3gnc._core.control.TrackingGains
    guidance: typing.Any
    measurement: Measurement
    method: tse3gnc._core.dynamics.Method
    nav: Nav
    reject_stale: bool
    srp: typing.Any
    stop_on_collision: bool
    truth_body: tse3gnc._core.dynamics.RigidBody
    truth_field: typing.Any
    truth_process_noise: bool
    x0: tse3gnc._core.dynamics.State
    def __copy__(self) -> ClosedLoopConfig:
        ...
    def __deepcopy__(self, memo: dict) -> ClosedLoopConfig:
        ...
    def __init__(self) -> None:
        ...
    def first_invalid(self) -> typing.Any:
        """
        The first out-of-range field as (field, index, expected), index -1 for a scalar; None if valid.
        """
    def set_body(self, mass: typing.SupportsFloat | typing.SupportsIndex, inertia: typing.Any, truth_only: bool = False) -> None:
        """
        Set body and truth_body (truth_only: truth_body) from a mass and a (3, 3) inertia or (3,) principal moments, unchecked: first_invalid() and ClosedLoop check them (dynamics::check_body).
        """
    @property
    def P0_sigma(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
        ...
    @P0_sigma.setter
    def P0_sigma(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[12, 1]"]) -> None:
        ...
    @property
    def Q_sigma(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
        ...
    @Q_sigma.setter
    def Q_sigma(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[12, 1]"]) -> None:
        ...
    @property
    def R_sigma(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
        ...
    @R_sigma.setter
    def R_sigma(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[12, 1]"]) -> None:
        ...
    @property
    def alpha(self) -> float:
        """
        The UKF's sigma-point spread (state, noise and measurement alike; config.ukf.alpha in errors).
        """
    @alpha.setter
    def alpha(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def bias(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[12, 1]"]:
        ...
    @bias.setter
    def bias(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[12, 1]"]) -> None:
        ...
    @property
    def duration(self) -> float:
        ...
    @duration.setter
    def duration(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def filter_dt(self) -> float:
        ...
    @filter_dt.setter
    def filter_dt(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def gate_probability(self) -> float:
        ...
    @gate_probability.setter
    def gate_probability(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def gate_recovery_after(self) -> int:
        ...
    @gate_recovery_after.setter
    def gate_recovery_after(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def seed(self) -> int:
        ...
    @seed.setter
    def seed(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def spin_rate(self) -> float:
        ...
    @spin_rate.setter
    def spin_rate(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def substeps(self) -> int:
        ...
    @substeps.setter
    def substeps(self, arg0: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def sun_direction_N(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @sun_direction_N.setter
    def sun_direction_N(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def sun_distance(self) -> float:
        ...
    @sun_distance.setter
    def sun_distance(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def surface_semi_axes(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[3, 1]"]:
        ...
    @surface_semi_axes.setter
    def surface_semi_axes(self, arg0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[3, 1]"]) -> None:
        ...
    @property
    def truth_dt(self) -> float:
        ...
    @truth_dt.setter
    def truth_dt(self, arg0: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
class ClosedLoop:
    """
    The closed loop of docs/design.md section 8, run in C++: truth (LGVI, extended-body gravity wrench, spinning body),
    sensors, the navigation filter config.filter (UKF, EKF or invariant EKF on the same model), guidance and the
    tracking controller at the filter rate.
    
    ClosedLoop(config: ClosedLoopConfig) raises ValueError naming the first out-of-range field. advance(n) runs
    up to n filter steps without the GIL and returns how many ran; results() returns the recorded arrays: err is
    every filter's error in the common TSE(3) frame [log(g_hat^-1 g); V - V_hat]; err_filter, sigma and nees are
    in the filter's own error coordinates (the same as err for the UKF and the EKF).
    """
    def __init__(self, config: ClosedLoopConfig) -> None:
        ...
    def advance(self, n: typing.SupportsInt | typing.SupportsIndex) -> int:
        ...
    def reference_orbit(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
    def results(self) -> dict:
        ...
    @property
    def collided(self) -> bool:
        ...
    @property
    def config(self) -> ClosedLoopConfig:
        ...
    @property
    def done(self) -> bool:
        ...
    @property
    def steps_done(self) -> int:
        ...
    @property
    def steps_total(self) -> int:
        ...
    @property
    def termination(self) -> Termination:
        ...
    @property
    def wall_s(self) -> float:
        ...
class OpticalConfig:
    """
    The optical part of a closed loop (sim/optical_closed_loop.hpp): the shape for visibility and altimetry,
    the filter's landmark map and the truth's (with its map error; None: the same map), the camera, laser
    altimeter, star tracker and gyro (tse3gnc._core.sensors), each sensor's rate in filter steps (0 = off),
    the per-landmark NIS gate and the Sun-set window [sunset_start, sunset_end) in seconds. The body's spin
    rate is the closed loop's (ClosedLoopConfig.spin_rate). first_invalid(spin_rate) runs the C++ checks.
    """
    max_landmarks_per_image: typing.ClassVar[int] = 40
    altimeter: tse3gnc._core.sensors.Altimeter
    camera: tse3gnc._core.sensors.Camera
    gyro: tse3gnc._core.sensors.Gyro
    landmarks: typing.Any
    shape: typing.Any
    star_tracker: tse3gnc._core.sensors.StarTracker
    truth_landmarks: typing.Any
    def __copy__(self) -> OpticalConfig:
        ...
    def __deepcopy__(self, memo: dict) -> OpticalConfig:
        ...
    def __init__(self) -> None:
        ...
    def first_invalid(self, spin_rate: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> typing.Any:
        """
        The first invalid part as (field, message) (field e.g. 'optical.shape', 'camera.fx',
        'landmarks[3].id'), None if valid.
        """
    @property
    def altimeter_every(self) -> int:
        ...
    @altimeter_every.setter
    def altimeter_every(self, arg1: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def camera_every(self) -> int:
        ...
    @camera_every.setter
    def camera_every(self, arg1: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def gyro_every(self) -> int:
        ...
    @gyro_every.setter
    def gyro_every(self, arg1: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
    @property
    def landmark_gate(self) -> float:
        """
        Per-landmark NIS gate (2 dof; default the 1 - 1e-3 quantile); <= 0: off.
        """
    @landmark_gate.setter
    def landmark_gate(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def sunset_end(self) -> float:
        ...
    @sunset_end.setter
    def sunset_end(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def sunset_start(self) -> float:
        ...
    @sunset_start.setter
    def sunset_start(self, arg1: typing.SupportsFloat | typing.SupportsIndex) -> None:
        ...
    @property
    def tracker_every(self) -> int:
        ...
    @tracker_every.setter
    def tracker_every(self, arg1: typing.SupportsInt | typing.SupportsIndex) -> None:
        ...
class OpticalClosedLoop:
    """
    The closed loop on optical navigation, run in C++: the truth of ClosedLoop (LGVI, the true field, SRP on the
    truth), the camera, laser altimeter, star tracker and gyro simulated from it at their own rates, the filter
    config.filter on the gyro-bias model (15 states) updated by them in sequence, guidance and the tracking
    controller on the estimate (or the truth with nav = truth).
    
    OpticalClosedLoop(config: ClosedLoopConfig, optical: OpticalConfig) raises ValueError naming the first
    invalid field. advance(n) runs up to n filter steps without the GIL; results() returns the record: the
    states (true_*, est_*, with the gyro bias), the reference, err (common TSE(3) frame), err_filter, sigma and
    bias_err, bias_sigma (the filter's coordinates), nees (15 dof), per sensor nis_* and dof_* (NaN: no
    update), landmarks_seen (visible in the image; NaN: no image), landmarks_used (in the update, at most
    max_landmarks_per_image), altimeter_range (NaN: no return or not due), u, track_dist.
    """
    def __init__(self, config: ClosedLoopConfig, optical: OpticalConfig) -> None:
        ...
    def advance(self, n: typing.SupportsInt | typing.SupportsIndex) -> int:
        ...
    def results(self) -> dict:
        ...
    @property
    def config(self) -> ClosedLoopConfig:
        ...
    @property
    def done(self) -> bool:
        ...
    @property
    def steps_total(self) -> int:
        ...
def truth_steps_per_filter_step(filter_dt: typing.SupportsFloat | typing.SupportsIndex, truth_dt: typing.SupportsFloat | typing.SupportsIndex) -> int:
    """
    round(filter_dt / truth_dt) if that is a whole number >= 1 within 1e-9 (relative), else 0.
    """
