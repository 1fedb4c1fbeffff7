//! Conversions at the edges of the mm–mg–ms house system (DESIGN.md §1).
//!
//! Inside spinwing: length mm, mass mg, time ms, angle rad; so force mN, torque µN·m (= mN·mm),
//! energy µJ, power mW, inertia mg·mm², stiffness µN·m/rad, angular speed rad/ms. Electrical
//! quantities are V, Ω and mA (V·mA = mW); the coil's coupling B·l·n is in N/A = mN/mA = V/(mm/ms).

use std::f64::consts::PI;

/// Converts rev/s to rad/ms.
#[must_use]
pub fn rad_per_ms_from_rev_per_s(rev_s: f64) -> f64 {
    rev_s * 2.0 * PI / 1000.0
}

/// Converts rad/ms to rev/s.
#[must_use]
pub fn rev_per_s_from_rad_per_ms(w: f64) -> f64 {
    w * 1000.0 / (2.0 * PI)
}

/// Converts a frequency in Hz to cycles per ms.
#[must_use]
pub fn per_ms_from_hz(hz: f64) -> f64 {
    hz / 1000.0
}

/// Degrees per radian (180/π), the one degree constant: `rad * DEG_PER_RAD` is degrees.
pub const DEG_PER_RAD: f64 = 180.0 / PI;

/// Standard gravity g₀, m/s² (9.80665 by definition, CGPM 1901); numerically also mN per
/// gram-force (1 gf = 1 g · g₀ = 9.80665 mN).
pub const STANDARD_GRAVITY_M_PER_S2: f64 = 9.806_65;

/// Standard gravity in house units, mm/ms² (= [`STANDARD_GRAVITY_M_PER_S2`] / 1000).
pub const STANDARD_GRAVITY_MM_PER_MS2: f64 = STANDARD_GRAVITY_M_PER_S2 / 1000.0;

/// Converts a force in mN to grams-force (1 gf = 9.80665 mN).
#[must_use]
pub fn grams_force_from_mn(force_mn: f64) -> f64 {
    force_mn / STANDARD_GRAVITY_M_PER_S2
}

/// Converts a force in mN to milligrams-force.
#[must_use]
pub fn milligrams_force_from_mn(force_mn: f64) -> f64 {
    grams_force_from_mn(force_mn) * 1000.0
}

/// Lift-to-power ratio in g/W from lift in mN and power in mW.
#[must_use]
pub fn grams_per_watt(lift_mn: f64, power_mw: f64) -> f64 {
    grams_force_from_mn(lift_mn) / (power_mw / 1000.0)
}

/// Drops the sign of every number in `text` that is printed as zero (`-0.000`, `-0`, `-0.0e0`):
/// a tiny negative rounded to the shown decimals reads as noise, not as a sign.
#[must_use]
pub fn tidy_negative_zeros(text: &str) -> String {
    let b = text.as_bytes();
    let mut out = String::with_capacity(text.len());
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'-' && b.get(i + 1).is_some_and(u8::is_ascii_digit) {
            let prev_ok = i == 0 || !(b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'.');
            // The mantissa: digits and at most one point.
            let mut j = i + 1;
            while j < b.len() && (b[j].is_ascii_digit() || b[j] == b'.') {
                j += 1;
            }
            let mantissa = &text[i + 1..j];
            let all_zero = mantissa.bytes().all(|c| c == b'0' || c == b'.');
            if prev_ok && all_zero && mantissa.matches('.').count() <= 1 {
                out.push_str(&text[i + 1..j]);
                i = j;
                continue;
            }
            out.push('-');
            i += 1;
            continue;
        }
        let c = text[i..].chars().next().unwrap_or(' ');
        out.push(c);
        i += c.len_utf8();
    }
    out
}

#[cfg(test)]
mod tidy_tests {
    use super::tidy_negative_zeros as t;

    #[test]
    fn only_zeros_lose_their_sign() {
        assert_eq!(t("f_wing -0.000 rev/s"), "f_wing 0.000 rev/s");
        assert_eq!(t("drift -0.00 %, (-0)"), "drift 0.00 %, (0)");
        assert_eq!(t("-0.001 and -1.000 and 3-0"), "-0.001 and -1.000 and 3-0");
        assert_eq!(t("θ −0.0° -0.0°"), "θ −0.0° 0.0°");
        assert_eq!(t("1e-0"), "1e-0");
    }
}
