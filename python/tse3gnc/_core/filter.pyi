"""
Filters on TSE(3): Ukf, Ekf, Iekf
"""
from __future__ import annotations
import numpy
import numpy.typing
import typing
__all__: list[str] = ['Ekf', 'FilterOptions', 'Iekf', 'Tse3Model', 'Ukf', 'UkfOptions', 'UpdateResult', 'chi2_cdf', 'chi2_interval', 'chi2_quantile', 'measure', 'nees', 'residual']
class Tse3Model:
    """
    The TSE(3) model shared by the three filters (filter/tse3_model.hpp): the body, the gravity field, the small
    body's spin rate, the measurement model ('pose' or 'se3_log', with an optional constant `bias` (12,) modelled
    in h: h(x) = h0(x) (+) bias), and the integrator of the propagation (`method` 'rkmk4' or 'lgvi' over
    `substeps` equal substeps, the control wrench held). The error is ordered [Theta, rho, omega, v] as the
    retraction phi(x, xi) = (g exp(xi_g^), V + xi_V), phi^-1 = [log(g_hat^-1 g); V - V_hat].
    """
    def __init__(self, body: typing.Any, field: typing.Any, spin_rate: typing.SupportsFloat | typing.SupportsIndex, measurement: str = 'pose', method: str = 'rkmk4', substeps: typing.SupportsInt | typing.SupportsIndex = 1, bias: typing.Any = None) -> None:
        ...
    @property
    def bias(self) -> numpy.typing.NDArray[numpy.float64]:
        ...
    @property
    def measurement(self) -> str:
        ...
    @property
    def method(self) -> str:
        ...
    @property
    def spin_rate(self) -> float:
        ...
    @property
    def substeps(self) -> int:
        ...
class FilterOptions:
    """
    Options of Ekf and Iekf: the NIS gate (None: off).
    """
    def __init__(self, gate: typing.Any = None) -> None:
        ...
    @property
    def gate(self) -> typing.Any:
        ...
class UkfOptions:
    """
    Options of Ukf: the sigma spreads `alpha` (one, or state, noise, measurement) and the NIS gate (None: off).
    """
    def __init__(self, alpha: typing.Any = 0.001, gate: typing.Any = None) -> None:
        ...
    @property
    def alpha(self) -> tuple[float, float, float]:
        ...
    @property
    def gate(self) -> typing.Any:
        ...
class UpdateResult:
    """
    Result of a filter update: status, NIS (with its degrees of freedom) and the innovation.
    """
    def __getitem__(self, arg0: str) -> typing.Any:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def dof(self) -> int:
        """
        degrees of freedom of nis (12 for the full-state measurement)
        """
    @property
    def gated(self) -> bool:
        ...
    @property
    def gated_groups(self) -> int:
        """
        groups rejected by their own gate
        """
    @property
    def nis(self) -> float:
        """
        normalized innovation squared r^T P_zz^-1 r (also when gated; NaN if it could not be evaluated)
        """
    @property
    def residual(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        innovation r = z (-) z_hat, shape (12,)
        """
    @property
    def status(self) -> str:
        """
        'ok', 'repaired' (P was repaired to stay SPD), 'gated' (NIS above the gate; not used), 'rejected' or 'non_finite_input' (state and P unchanged)
        """
class Ukf:
    """
    Unscented Kalman filter on TSE(3) (UKF-M; the paper's Eq. 34-50 with docs/design.md section 6's corrections):
    Ukf(model, x0, P0, Q, R, options=UkfOptions(), t0=0.0). The noise sigma points leave the state unperturbed
    (Eq. 40 counts P twice); weights Eq. 34; the mean predicted measurement uses W_m (Eq. 47 corrected), P_zz's
    centre term W_c (Eq. 48). Q, R, P0: (12, 12) SPD or (12,) variances.
    """
    def __init__(self, model: Tse3Model, x0: typing.Any, P0: typing.Any, Q: typing.Any, R: typing.Any, options: typing.Any = None, t0: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
        ...
    def measure(self, state: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
        """
        h(x) of this filter's measurement model (with its bias) for a state (R, r, omega, v)
        """
    def nees(self, true_state: typing.Any) -> float:
        """
        NEES of the current estimate against a true state (R, r, omega, v)
        """
    def predict(self, u: typing.Any, dt: typing.SupportsFloat | typing.SupportsIndex) -> str:
        """
        Propagate by dt with the control wrench u = [M; F] (in S) held. Returns the status: 'ok', 'repaired', or 'rejected' (the dynamics failed; state, P and t unchanged).
        """
    def update(self, z: typing.Any) -> UpdateResult:
        """
        Measurement update with z of shape (12,) (the model's measurement). Returns an UpdateResult.
        """
    @property
    def P(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        covariance (12, 12) of the error in this filter's coordinates: [Theta, rho, omega, v] (Ukf, Ekf), [Theta, rho, d_omega, nu] (Iekf)
        """
    @property
    def gate(self) -> typing.Any:
        ...
    @property
    def model(self) -> Tse3Model:
        """
        the filter's Tse3Model (a copy)
        """
    @property
    def options(self) -> UkfOptions:
        ...
    @property
    def state(self) -> tuple:
        """
        estimate (R, r, omega, v)
        """
    @property
    def t(self) -> float:
        """
        filter time (s), from t0 = 0 by default
        """
class Ekf:
    """
    Lie-group extended Kalman filter on TSE(3): Ekf(model, x0, P0, Q, R, options=FilterOptions(), t0=0.0). Same
    error coordinates as Ukf; P+ = F P F^T + Q with the analytic transition F (RK4 on the error dynamics along the
    RKMK4 stages, gravity gradient included); update with the analytic H and the Joseph-form covariance.
    """
    def __init__(self, model: Tse3Model, x0: typing.Any, P0: typing.Any, Q: typing.Any, R: typing.Any, options: typing.Any = None, t0: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
        ...
    def jacobians(self, u: typing.Any, dt: typing.SupportsFloat | typing.SupportsIndex) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
        """
        (F, H) at the current estimate and time: the transition over dt with u held and the measurement Jacobian, both (12, 12) in this filter's error coordinates.
        """
    def measure(self, state: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
        """
        h(x) of this filter's measurement model (with its bias) for a state (R, r, omega, v)
        """
    def nees(self, true_state: typing.Any) -> float:
        """
        NEES of the current estimate against a true state (R, r, omega, v)
        """
    def predict(self, u: typing.Any, dt: typing.SupportsFloat | typing.SupportsIndex) -> str:
        """
        Propagate by dt with the control wrench u = [M; F] (in S) held. Returns the status: 'ok', 'repaired', or 'rejected' (the dynamics failed; state, P and t unchanged).
        """
    def update(self, z: typing.Any) -> UpdateResult:
        """
        Measurement update with z of shape (12,) (the model's measurement). Returns an UpdateResult.
        """
    @property
    def P(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        covariance (12, 12) of the error in this filter's coordinates: [Theta, rho, omega, v] (Ukf, Ekf), [Theta, rho, d_omega, nu] (Iekf)
        """
    @property
    def gate(self) -> typing.Any:
        ...
    @property
    def model(self) -> Tse3Model:
        """
        the filter's Tse3Model (a copy)
        """
    @property
    def options(self) -> FilterOptions:
        ...
    @property
    def state(self) -> tuple:
        """
        estimate (R, r, omega, v)
        """
    @property
    def t(self) -> float:
        """
        filter time (s), from t0 = 0 by default
        """
class Iekf:
    """
    Invariant extended Kalman filter (filter/iekf.hpp): Iekf(model, x0, P0, Q, R, options=FilterOptions(),
    t0=0.0). The error is the left-invariant error of the extended pose X = (R, r, u), u = R v, with the angular
    velocity Euclidean: xi = [Theta, rho, d_omega, nu]; P and nees are in these coordinates. The pose
    measurement's position residual is rotated into the predicted body frame (a left-invariant observation).
    """
    def __init__(self, model: Tse3Model, x0: typing.Any, P0: typing.Any, Q: typing.Any, R: typing.Any, options: typing.Any = None, t0: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
        ...
    def jacobians(self, u: typing.Any, dt: typing.SupportsFloat | typing.SupportsIndex) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
        """
        (F, H) at the current estimate and time: the transition over dt with u held and the measurement Jacobian, both (12, 12) in this filter's error coordinates.
        """
    def measure(self, state: typing.Any) -> numpy.typing.NDArray[numpy.float64]:
        """
        h(x) of this filter's measurement model (with its bias) for a state (R, r, omega, v)
        """
    def nees(self, true_state: typing.Any) -> float:
        """
        NEES of the current estimate against a true state (R, r, omega, v)
        """
    def predict(self, u: typing.Any, dt: typing.SupportsFloat | typing.SupportsIndex) -> str:
        """
        Propagate by dt with the control wrench u = [M; F] (in S) held. Returns the status: 'ok', 'repaired', or 'rejected' (the dynamics failed; state, P and t unchanged).
        """
    def update(self, z: typing.Any) -> UpdateResult:
        """
        Measurement update with z of shape (12,) (the model's measurement). Returns an UpdateResult.
        """
    @property
    def P(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        covariance (12, 12) of the error in this filter's coordinates: [Theta, rho, omega, v] (Ukf, Ekf), [Theta, rho, d_omega, nu] (Iekf)
        """
    @property
    def gate(self) -> typing.Any:
        ...
    @property
    def model(self) -> Tse3Model:
        """
        the filter's Tse3Model (a copy)
        """
    @property
    def options(self) -> FilterOptions:
        ...
    @property
    def state(self) -> tuple:
        """
        estimate (R, r, omega, v)
        """
    @property
    def t(self) -> float:
        """
        filter time (s), from t0 = 0 by default
        """
def chi2_cdf(x: typing.Any, dof: typing.SupportsFloat | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
    """
    Chi-square distribution function, elementwise over x.
    """
def chi2_interval(dof: typing.SupportsFloat | typing.SupportsIndex, runs: typing.SupportsInt | typing.SupportsIndex, level: typing.SupportsFloat | typing.SupportsIndex = 0.95) -> tuple[float, float]:
    """
    Two-sided interval (lo, hi) of probability `level` for the average of `runs` independent chi-square(dof) values (e.g. the NEES averaged over Monte Carlo runs: runs * average ~ chi-square(runs dof)).
    """
def chi2_quantile(p: typing.Any, dof: typing.SupportsFloat | typing.SupportsIndex) -> numpy.typing.NDArray[numpy.float64]:
    """
    Chi-square quantile (inverse distribution function), elementwise over p; computed in C++ (Wilson-Hilferty start, Newton steps on the regularized incomplete gamma function).
    """
def measure(state: typing.Any, measurement: str = 'pose', noise: typing.Any = None, bias: typing.Any = None) -> numpy.typing.NDArray[numpy.float64]:
    """
    A measurement z (12,) of a state (R, r, omega, v): h(x) (+) bias (+) noise, the perturbations on the right (R exp(zeta_Theta^) for 'pose', g exp(zeta_g^) for 'se3_log'; additive elsewhere).
    """
def nees(true_state: typing.Any, est_state: typing.Any, P: typing.Any) -> float:
    """
    Normalized estimation error squared e^T P^-1 e with e = phi^-1(x_hat, x_true) = [log(g_hat^-1 g); V - V_hat] (Eq. 36 corrected). States are tuples (R, r, omega, v); P is (12, 12).
    """
def residual(z_meas: typing.Any, z_pred: typing.Any, measurement: str = 'pose') -> numpy.typing.NDArray[numpy.float64]:
    """
    z_meas (-) z_pred formed through the group (no wrap at pi).
    """
