"""The ``[optical]`` table of a scenario (issue 15): navigation from the camera, laser altimeter, star tracker
and gyro instead of ``[sensors]``' full-state measurement (tse3gnc.optical builds the C++ configuration).

Only what TOML can get wrong is checked here (types, shapes, units); the ranges are checked once, in C++
(the sensors' ``validate()`` and ``sim::first_invalid``), and the error names the key (tse3gnc.optical.
KEYS maps each C++ field to its key). A key left out keeps the C++ default. Periods are in seconds, whole
multiples of ``filter_dt_s``, 0 = off. Angles in rad (``_deg``, ``_arcsec`` accepted), gyro densities in
rad/s^0.5 (``_deg_rth``: deg/sqrt(h)) and rad/s^1.5 (``_dph_rth``: deg/h/sqrt(h)), biases in rad/s
(``_dph``: deg/h).
"""

from __future__ import annotations

from .keys import Key

__all__ = ["OPTICAL"]


def _opt(name: str, kind: str, expect: str = "", shape: tuple[int, ...] = ()) -> Key:
    return Key(name, kind, shape, required=False, expect=expect)


OPTICAL: list[Key] = [
    # the shape for visibility and altimetry, and the landmark map on it
    _opt("shape_file", "str", "OBJ/PLY mesh in B; default: [gravity] file, else the [body] ellipsoid"),
    Key("shape_level", "int", required=False, default=4, expect="icosphere level of the ellipsoid"),
    _opt("landmark_count", "int", "landmarks generated on the shape (or landmark_file)"),
    Key("landmark_seed", "int", required=False, default=0, check=lambda x: x >= 0, expect=">= 0"),
    _opt("landmark_file", "str", "lines 'id x y z nx ny nz' (m, in B)"),
    Key("map_sigma_m", "float", required=False, default=0.0, expect="the truth's map error per axis"),
    # the navigation filter's own gravity (degree 2), the truth keeping [gravity]
    _opt("filter_c20", "float"),
    _opt("filter_c22", "float"),
    _opt("filter_r_ref_m", "float", "> 0 (m)"),
    # camera (pinhole; frame C: x right, y down, z boresight)
    Key("camera_fx_px", "float"),
    Key("camera_fy_px", "float"),
    _opt("camera_cx_px", "float", "default (width - 1) / 2"),
    _opt("camera_cy_px", "float", "default (height - 1) / 2"),
    Key("camera_width_px", "int"),
    Key("camera_height_px", "int"),
    _opt("camera_euler_xyz_rad", "vec", "mounting C to S, extrinsic x-y-z, R = Rz Ry Rx", (3,)),
    _opt("camera_t_m", "vec", "from the centre of mass, in S (m)", (3,)),
    Key("camera_sigma_px", "float"),
    _opt("camera_max_emission_rad", "float"),
    _opt("camera_max_incidence_rad", "float"),
    _opt("camera_occlusion_tol_m", "float"),
    Key("camera_period_s", "float"),
    # laser altimeter
    _opt("altimeter_boresight", "vec", "unit vector in S", (3,)),
    _opt("altimeter_t_m", "vec", "from the centre of mass, in S (m)", (3,)),
    _opt("altimeter_max_range_m", "float"),
    Key("altimeter_sigma_m", "float"),
    Key("altimeter_period_s", "float"),
    # star tracker (frame T, boresight T z)
    Key("tracker_sigma_cross_rad", "float"),
    Key("tracker_sigma_boresight_rad", "float"),
    _opt("tracker_euler_xyz_rad", "vec", "mounting T to S, extrinsic x-y-z, R = Rz Ry Rx", (3,)),
    _opt("tracker_misalignment_rad", "vec", "rotation vector in T, truth only", (3,)),
    Key("tracker_period_s", "float"),
    # gyro
    Key("gyro_arw_rad_rts", "float"),
    Key("gyro_rrw_rps_rts", "float"),
    Key("gyro_bias_sigma_rps", "float", expect="turn-on bias, 1 sigma per axis"),
    Key("gyro_period_s", "float"),
    # the per-landmark gate and the Sun-set window [start, end)
    _opt("landmark_gate", "float", "per-landmark NIS gate (2 dof); <= 0: off"),
    _opt("sunset_start_s", "float"),
    _opt("sunset_end_s", "float"),
]
