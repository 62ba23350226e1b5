//! Angle conversions, defined once: the models compute in radians and the
//! paper states its values in degrees.

/// Radians per degree: `10.0 * DEG_TO_RAD` is 10° in rad.
pub const DEG_TO_RAD: f64 = std::f64::consts::PI / 180.0;
/// Degrees per radian: `x * RAD_TO_DEG` shows an angle in degrees.
pub const RAD_TO_DEG: f64 = 180.0 / std::f64::consts::PI;
