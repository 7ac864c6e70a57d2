"""
Unscented Kalman filter on TSE(3)
"""
from __future__ import annotations
import numpy
import numpy.typing
import typing
__all__: list[str] = ['BaselineUpdateResult', 'Ekf', 'Iekf', 'Ukf', 'UpdateResult', 'chi2_cdf', 'chi2_interval', 'chi2_quantile', 'measure', 'nees', 'residual']
class UpdateResult:
    """
    Result of Ukf.update: status, NIS and the innovation (Eq. 48-50).
    """
    def __getitem__(self, arg0: str) -> typing.Any:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def gated(self) -> bool:
        ...
    @property
    def nis(self) -> float:
        """
        normalized innovation squared r^T P_zz^-1 r (also when gated; NaN if rejected before it)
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
    Unscented Kalman filter on TSE(3) (UKF-M; the paper's Eq. 34-50 with DESIGN.md 6's corrections).
    
    State x = (R, r, omega, v); its 12-dimensional error is ordered [Theta, rho, omega, v] as the retraction
    phi(x, xi) = (g exp(xi_g^), V + xi_V) (Eq. 35) with phi^-1 = [log(g_hat^-1 g); V - V_hat] (Eq. 36 corrected).
    Propagation: the dynamics' integrator (`method`, `substeps` equal substeps) with the control wrench u = [M; F]
    held, then process noise (g exp(eta_g^), V + eta_V), eta ~ N(0, Q) per filter step (Eq. 21, 32); the noise
    sigma points leave the state unperturbed (Eq. 40 counts P twice). Weights Eq. 34; the mean predicted
    measurement uses W_m (Eq. 47 corrected), P_zz's centre term W_c (Eq. 48).
    Measurements (12-vectors): 'pose' [rotation vector of R_m; r (N); omega; v] with the attitude residual
    log(R_pred^T R_m) formed on the group; 'se3_log' [log_SE3(g_m); V_m] (Eq. 25-27) with the residual
    log(exp(xi_pred)^-1 exp(xi_m)). Neither wraps at pi. `bias` (12,) is a constant measurement bias modelled in
    h (Eq. 29): h(x) = h0(x) (+) bias. `gate`: NIS threshold (e.g. chi2_quantile(0.9999, 12)); None disables.
    `alpha`: one spread or (state, noise, measurement). Q, R, P0: (12, 12) SPD or (12,) variances.
    """
    def __init__(self, body: typing.Any, field: typing.Any, spin_rate: typing.SupportsFloat | typing.SupportsIndex, Q: typing.Any, R: typing.Any, x0: typing.Any, P0: typing.Any, measurement: str = 'pose', alpha: typing.Any = 0.001, method: str = 'rkmk4', substeps: typing.SupportsInt | typing.SupportsIndex = 1, gate: typing.Any = None, bias: typing.Any = None, t0: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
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
        Propagate by dt with the control wrench u = [M; F] (in S) held (Eq. 37-45). Returns the status: 'ok', 'repaired', or 'rejected' (the dynamics failed; state, P and t unchanged).
        """
    def update(self, z: typing.Any) -> UpdateResult:
        """
        Measurement update with z of shape (12,) (Eq. 46-50). Returns an UpdateResult.
        """
    @property
    def P(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        covariance (12, 12) of the error [Theta, rho, omega, v]
        """
    @property
    def gate(self) -> typing.Any:
        ...
    @property
    def measurement(self) -> str:
        ...
    @property
    def method(self) -> str:
        ...
    @property
    def state(self) -> tuple:
        """
        estimate (R, r, omega, v)
        """
    @property
    def substeps(self) -> int:
        ...
    @property
    def t(self) -> float:
        """
        filter time (s), from t0 = 0 by default
        """
class BaselineUpdateResult:
    """
    Result of Ekf.update and Iekf.update: status, NIS and the innovation (the fields of UpdateResult).
    """
    def __getitem__(self, arg0: str) -> typing.Any:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def gated(self) -> bool:
        ...
    @property
    def nis(self) -> float:
        """
        normalized innovation squared r^T (H P H^T + R)^-1 r (also when gated; NaN if rejected before it)
        """
    @property
    def residual(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        innovation r = z (-) h(x_hat), shape (12,)
        """
    @property
    def status(self) -> str:
        """
        'ok', 'repaired' (P was repaired to stay SPD), 'gated' (NIS above the gate; not used), 'rejected' or 'non_finite_input' (state and P unchanged)
        """
class Ekf:
    """
    Lie-group extended Kalman filter on TSE(3), on the same model as Ukf (the paper's Eq. 11, 21, 25-36).
    
    Same state, error coordinates [Theta, rho, omega, v] of the retraction phi(x, xi) = (g exp(xi_g^), V + xi_V)
    (Eq. 35-36 corrected), propagation (`method`, `substeps`), process noise on the right per filter step (Eq. 21)
    and measurement models ('pose', 'se3_log', with `bias`) as Ukf. Propagation P+ = F P F^T + Q with the analytic
    transition F (RK4 on the error dynamics along the RKMK4 stages: -ad_V, Euler's J^-1((J w)^ - w^ J), v x w, and
    the gravity wrench's dependence on attitude and position including the gravity gradient); update with the
    analytic H (blockdiag(I, R, I, I) for 'pose', I for 'se3_log', corrected for a bias) and Joseph-form P.
    `alpha` is accepted for interchangeability with Ukf and ignored. `gate`: NIS threshold; None disables.
    """
    def __init__(self, body: typing.Any, field: typing.Any, spin_rate: typing.SupportsFloat | typing.SupportsIndex, Q: typing.Any, R: typing.Any, x0: typing.Any, P0: typing.Any, measurement: str = 'pose', alpha: typing.Any = 0.001, method: str = 'rkmk4', substeps: typing.SupportsInt | typing.SupportsIndex = 1, gate: typing.Any = None, bias: typing.Any = None, t0: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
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
        Propagate by dt with the control wrench u = [M; F] (in S) held: x+ = f(x, u, 0), P+ = F P F^T + Q. Returns 'ok', 'repaired', or 'rejected' (the dynamics failed; state, P and t unchanged).
        """
    def update(self, z: typing.Any) -> BaselineUpdateResult:
        """
        Measurement update with z of shape (12,): r = z (-) h(x), K = P H^T (H P H^T + R)^-1, x = phi(x, K r), Joseph-form P. Returns an UpdateResult.
        """
    @property
    def P(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        covariance (12, 12) of the error in this filter's coordinates: [Theta, rho, omega, v] (Ekf), [Theta, rho, d_omega, nu] (Iekf)
        """
    @property
    def gate(self) -> typing.Any:
        ...
    @property
    def measurement(self) -> str:
        ...
    @property
    def method(self) -> str:
        ...
    @property
    def state(self) -> tuple:
        """
        estimate (R, r, omega, v)
        """
    @property
    def substeps(self) -> int:
        ...
    @property
    def t(self) -> float:
        """
        filter time (s), from t0 = 0 by default
        """
class Iekf:
    """
    Invariant extended Kalman filter on the TSE(3) model (filter/iekf.hpp), with the constructor and methods of
    Ekf and Ukf (`alpha` accepted and ignored).
    
    The error is the left-invariant error of the extended pose X = (R, r, u), u = R v, with the angular velocity
    Euclidean: xi = [Theta, rho, d_omega, nu] of phi(x, xi) = X exp_SE2(3)([Theta, rho, nu]), omega + d_omega.
    P (and `nees`) are in these coordinates. The pose measurement's position residual is rotated into the
    predicted body frame (a left-invariant observation: H = [I 0] on the pose rows without a bias), its noise
    rotated with it. Same dynamics, process noise (in the TSE(3) sense of Ukf and Ekf) and measurement models.
    The kinematics are invariant; gravity and Euler's equation make the transition depend on the estimate.
    """
    def __init__(self, body: typing.Any, field: typing.Any, spin_rate: typing.SupportsFloat | typing.SupportsIndex, Q: typing.Any, R: typing.Any, x0: typing.Any, P0: typing.Any, measurement: str = 'pose', alpha: typing.Any = 0.001, method: str = 'rkmk4', substeps: typing.SupportsInt | typing.SupportsIndex = 1, gate: typing.Any = None, bias: typing.Any = None, t0: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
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
        Propagate by dt with the control wrench u = [M; F] (in S) held: x+ = f(x, u, 0), P+ = F P F^T + Q. Returns 'ok', 'repaired', or 'rejected' (the dynamics failed; state, P and t unchanged).
        """
    def update(self, z: typing.Any) -> BaselineUpdateResult:
        """
        Measurement update with z of shape (12,): r = z (-) h(x), K = P H^T (H P H^T + R)^-1, x = phi(x, K r), Joseph-form P. Returns an UpdateResult.
        """
    @property
    def P(self) -> numpy.typing.NDArray[numpy.float64]:
        """
        covariance (12, 12) of the error in this filter's coordinates: [Theta, rho, omega, v] (Ekf), [Theta, rho, d_omega, nu] (Iekf)
        """
    @property
    def gate(self) -> typing.Any:
        ...
    @property
    def measurement(self) -> str:
        ...
    @property
    def method(self) -> str:
        ...
    @property
    def state(self) -> tuple:
        """
        estimate (R, r, omega, v)
        """
    @property
    def substeps(self) -> int:
        ...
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
