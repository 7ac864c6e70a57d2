// One navigation epoch from what the spacecraft sees (docs/design.md, "Optical navigation"): the sensors
// due at this epoch are simulated from the true state (the truth's gyro bias, landmark map with its error,
// star-tracker misalignment and the Sun direction) and fed to the filter one after the other, each as its
// own update(meas, z) of the filter core, in the order gyro, star tracker, camera, altimeter.
//
// In sequence, not in one stacked update: the sensors' noises are independent, so for a linear model the
// sequential updates equal the joint one; each sensor gets its own NIS with its own degrees of freedom (the
// per-sensor consistency check) and its own gate; only group-sized matrices are factored (a 40-landmark
// image is 40 2x2 Cholesky solves, not one 87x87); and a sensor that has no data this epoch (no altimeter
// return, no landmark lit) simply has no update. The attitude sensors go first, so the landmarks are
// predicted at the better attitude; the camera goes before the altimeter, so that the altimeter's ray (on a
// rough surface its range is linear only within one facet) is cast from a position the landmarks have
// already fixed.
// Each sensor has its own rate: `every` epochs (the filter's step dt is the epoch), 0 = off.
// Step function: fixed-size, noexcept, no heap allocation (the shape, maps and sensors are set up before).
#pragma once

#include <Eigen/Core>
#include <limits>

#include "tse3gnc/conventions.hpp"
#include "tse3gnc/dynamics/wrench.hpp"
#include "tse3gnc/filter/altimeter_measurement.hpp"
#include "tse3gnc/filter/camera_measurement.hpp"
#include "tse3gnc/filter/gyro_bias_model.hpp"
#include "tse3gnc/filter/gyro_measurement.hpp"
#include "tse3gnc/filter/star_tracker_measurement.hpp"
#include "tse3gnc/geometry/shape.hpp"
#include "tse3gnc/sensors/altimeter.hpp"
#include "tse3gnc/sensors/camera.hpp"
#include "tse3gnc/sensors/gyro.hpp"
#include "tse3gnc/sensors/landmark_map.hpp"
#include "tse3gnc/sensors/star_tracker.hpp"
#include "tse3gnc/sim/random.hpp"
#include "tse3gnc/status.hpp"

namespace tse3gnc::sim {

/// The optical sensor suite (setup-time objects referenced by pointer; they outlive the run).
template <class S>
struct OpticalSuite {
  const geometry::Shape<S>* shape = nullptr;           ///< visibility and altimetry (the truth's shape)
  const sensors::LandmarkMap<S>* map = nullptr;        ///< the filter's (nominal) map
  const sensors::LandmarkMap<S>* truth_map = nullptr;  ///< the map with its error (the truth's)
  sensors::Camera<S> camera{};
  sensors::Altimeter<S> altimeter{};
  sensors::StarTracker<S> tracker{};
  sensors::Gyro<S> gyro{};
  S spin_rate = S(0);  ///< the body's spin about N z [rad/s] (R_NB(t), dynamics/wrench.hpp)
  int gyro_every = 1, tracker_every = 1, altimeter_every = 10, camera_every = 10;  ///< epochs; 0 = off
  S landmark_gate = S(13.815510557964274);  ///< per-landmark NIS gate (2 dof, 1 - 1e-3); <= 0: off
};

/// What one sensor's update did (nis is the filter core's, over `dof` rows; NaN if no update).
template <class S>
struct SensorUpdate {
  bool due = false;      ///< the sensor sampled this epoch
  bool updated = false;  ///< an update was made (status ok or repaired)
  Status status = Status::ok;
  S nis = std::numeric_limits<S>::quiet_NaN();
  int dof = 0;
};

/// The record of one epoch.
template <class S>
struct OpticalEpoch {
  SensorUpdate<S> gyro, tracker, altimeter, camera;
  int landmarks_seen = 0;   ///< landmarks visible in the image (before the Max truncation)
  int landmarks_used = 0;   ///< landmarks in the update (not gated)
  int landmarks_gated = 0;  ///< landmarks rejected by their gate
  bool altimeter_return = false;
  S altimeter_range = std::numeric_limits<S>::quiet_NaN();  ///< measured range [m] (NaN: no return)
};

namespace detail {
template <class S, class R>
inline void record(SensorUpdate<S>& u, const R& res) noexcept {
  u.status = res.status;
  u.updated = res.status == Status::ok || res.status == Status::repaired;
  u.nis = res.nis;
  u.dof = res.dof;
}
}  // namespace detail

/// Simulate the sensors due at epoch k (time t, after the filter's predict to t) from the truth
/// (x_true, b_true) and update the filter with them in sequence (module header). The draws come from rng
/// in a fixed order whatever is due, so runs that differ only in a sensor's setting see the same noise on
/// the others. Returns the first status other than ok, repaired or gated (ok otherwise).
template <int Max, class Filter, class S>
inline Status optical_epoch(Filter& f, const OpticalSuite<S>& suite, const State<S>& x_true,
                            const Vec3<S>& b_true, long k, S t, S dt, const Vec3<S>& sun_N, Rng& rng,
                            OpticalEpoch<S>& out) noexcept {
  out = OpticalEpoch<S>{};
  const Vec3<S> n_gyro = rng.normal_vector<3>().template cast<S>();
  const Vec3<S> n_tracker = rng.normal_vector<3>().template cast<S>();
  const S n_alt = S(rng.normal());
  Eigen::Matrix<S, 2, Max> n_px;
  for (int j = 0; j < Max; ++j) n_px.col(j) = rng.normal_vector<2>().template cast<S>();
  auto due = [k](int every) { return every > 0 && k % every == 0; };
  Status worst = Status::ok;
  auto keep = [&worst](Status s) {
    if (worst == Status::ok && s != Status::ok && s != Status::repaired && s != Status::gated) worst = s;
  };
  const Mat3<S> R_NB = dynamics::rotation_NB<S>(suite.spin_rate, t);

  if ((out.gyro.due = due(suite.gyro_every))) {
    const S dtg = dt * S(suite.gyro_every);
    const filter::GyroMeasurement<S> meas{&suite.gyro, dtg};
    const auto r = f.update(meas, sensors::gyro_measure<S>(suite.gyro, x_true, b_true, n_gyro, dtg));
    detail::record(out.gyro, r);
    keep(r.status);
  }
  if ((out.tracker.due = due(suite.tracker_every))) {
    const filter::StarTrackerMeasurement<S> meas{&suite.tracker};
    const auto r =
        f.update(meas, meas.rows(sensors::star_tracker_measure<S>(suite.tracker, x_true, n_tracker)));
    detail::record(out.tracker, r);
    keep(r.status);
  }
  if ((out.camera.due = due(suite.camera_every))) {
    sensors::CameraImage<S, Max> img;
    const Status cs = sensors::camera_image<S, Max>(suite.camera, *suite.shape, *suite.truth_map, x_true,
                                                    R_NB, sun_N, n_px, img);
    keep(cs);
    out.landmarks_seen = img.candidates;
    if (img.count > 0) {
      filter::CameraMeasurement<S, Max> meas{&suite.camera, suite.map, &img, R_NB, suite.landmark_gate};
      const auto r = f.update(meas, meas.rows(img));
      detail::record(out.camera, r);
      out.landmarks_gated = r.gated_groups;
      out.landmarks_used = r.status == Status::gated ? 0 : img.count - r.gated_groups;
      keep(r.status);
    }
  }
  if ((out.altimeter.due = due(suite.altimeter_every))) {
    const sensors::AltimeterReturn<S> z =
        sensors::altimeter_measure<S>(suite.altimeter, *suite.shape, x_true, R_NB, n_alt);
    out.altimeter_return = z.valid;
    out.altimeter_range = z.range;
    const auto meas =
        filter::AltimeterMeasurement<S>::make(suite.altimeter, *suite.shape, R_NB, f.state(), z);
    if (meas.valid) {
      const auto r = f.update(meas, Eigen::Matrix<S, 1, 1>(z.range));
      detail::record(out.altimeter, r);
      keep(r.status);
    }
  }
  return worst;
}

}  // namespace tse3gnc::sim
