//! Angle conversions, defined once for the whole project.
//!
//! Everything inside the models is SI with angles in radians (SPEC); degrees
//! appear only where a person reads or types a value (reports, plots, scenario
//! tables). Use these instead of a local `DEG`, whose meaning (π/180 or 180/π)
//! a reader cannot tell from its name.

/// Radians per degree, π/180: `x * DEG_TO_RAD` is `x` degrees in radians
/// (the same bits as `f64::to_radians`).
pub const DEG_TO_RAD: f64 = std::f64::consts::PI / 180.0;

/// Degrees per radian, 180/π: `x * RAD_TO_DEG` is `x` radians in degrees
/// (the same bits as `f64::to_degrees`).
///
/// Dividing by [`DEG_TO_RAD`] instead may differ in the last bit; the
/// experiment and identification reports divide, as they always have, so
/// that their stored figures stay bit-identical.
pub const RAD_TO_DEG: f64 = 180.0 / std::f64::consts::PI;

/// `degrees` in radians.
pub const fn deg(degrees: f64) -> f64 {
    degrees * DEG_TO_RAD
}

/// `radians` in degrees.
pub const fn to_deg(radians: f64) -> f64 {
    radians * RAD_TO_DEG
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn conversions_are_the_std_ones_bit_for_bit() {
        for x in [0.0, 1.0, -2.3, 10.0, 35.0, 180.0, 1e-7, 12345.678] {
            assert_eq!(deg(x).to_bits(), x.to_radians().to_bits());
            assert_eq!(to_deg(x).to_bits(), x.to_degrees().to_bits());
        }
        assert_eq!(deg(180.0), std::f64::consts::PI);
    }
}
