//! The elementary functions the models use, from one pure-Rust
//! implementation (the `libm` crate, a port of musl's), never the platform's
//! C library: glibc, msvcrt/ucrt and Wine round some results differently in
//! the last bit (mingw's `sincos` even uses the x87 `fsincos`), so routing
//! everything through here is what makes linux64 and win64 give the same bits.
//!
//! Square root is correctly rounded by IEEE 754 on every platform, so it
//! stays the hardware instruction; `powi` is written out (the square-and-
//! multiply of compiler-rt's `__powidf2`) because `f64::powi` is not one
//! function: LLVM may expand a constant exponent in another product order.

/// sin x.
#[inline]
pub fn sin(x: f64) -> f64 {
    libm::sin(x)
}

/// cos x.
#[inline]
pub fn cos(x: f64) -> f64 {
    libm::cos(x)
}

/// (sin x, cos x).
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    libm::sincos(x)
}

/// eˣ.
#[inline]
pub fn exp(x: f64) -> f64 {
    libm::exp(x)
}

/// ln x.
#[inline]
pub fn ln(x: f64) -> f64 {
    libm::log(x)
}

/// ln(1 + x), accurate near x = 0.
#[inline]
pub fn ln_1p(x: f64) -> f64 {
    libm::log1p(x)
}

/// tanh x.
#[inline]
pub fn tanh(x: f64) -> f64 {
    libm::tanh(x)
}

/// atan2(y, x), the angle of (x, y) in (−π, π].
#[inline]
pub fn atan2(y: f64, x: f64) -> f64 {
    libm::atan2(y, x)
}

/// √(x² + y²) without undue overflow.
#[inline]
pub fn hypot(x: f64, y: f64) -> f64 {
    libm::hypot(x, y)
}

/// √x (IEEE 754 correctly rounded everywhere).
#[inline]
pub fn sqrt(x: f64) -> f64 {
    x.sqrt()
}

/// xⁿ by square-and-multiply (x² is exactly x·x).
#[inline]
pub fn powi(x: f64, n: i32) -> f64 {
    let mut base = x;
    let mut bits = n.unsigned_abs();
    let mut r = 1.0;
    loop {
        if bits & 1 != 0 {
            r *= base;
        }
        bits >>= 1;
        if bits == 0 {
            break;
        }
        base *= base;
    }
    if n < 0 { 1.0 / r } else { r }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn powi_is_square_and_multiply() {
        // f64::powi is not one function: with a constant exponent LLVM may
        // expand it into another order of products (x⁴ differs in the last
        // bit), one more reason to write it out here.
        for x in [0.0, 1.5, -2.25, 1e-3, 0.1, 7.0, 1e100] {
            assert_eq!(powi(x, 0), 1.0);
            assert_eq!(powi(x, 1).to_bits(), x.to_bits());
            assert_eq!(powi(x, 2).to_bits(), (x * x).to_bits());
            assert_eq!(powi(x, 3).to_bits(), (x * (x * x)).to_bits());
            assert_eq!(powi(x, 4).to_bits(), ((x * x) * (x * x)).to_bits());
            assert_eq!(powi(x, -2).to_bits(), (1.0 / (x * x)).to_bits());
        }
    }

    #[test]
    fn functions_agree_with_the_platform_to_an_ulp() {
        let close = |a: f64, b: f64| (a - b).abs() <= 2.0 * f64::EPSILON * a.abs().max(b.abs()).max(1e-300);
        for x in [-3.0, -0.5, -1e-9, 0.0, 1e-9, 0.3, 1.0, 2.5, 40.0] {
            assert!(close(sin(x), x.sin()) && close(cos(x), x.cos()));
            assert_eq!(sin_cos(x), (sin(x), cos(x)));
            assert!(close(exp(x), x.exp()) && close(tanh(x), x.tanh()));
            assert!(close(atan2(x, 1.5), x.atan2(1.5)) && close(hypot(x, 1.5), x.hypot(1.5)));
            if x > -1.0 {
                assert!(close(ln_1p(x), x.ln_1p()));
            }
        }
    }
}
