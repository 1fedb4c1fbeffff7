//! The shortest round-trip text of an `f32`, laid out exactly as `format!("{}", x)` lays it out,
//! written into a fixed buffer without allocating: the cells of `trace.csv`.
//!
//! The digits come from `zmij` (Schubfach: the shortest digits that read back to the same `f32`,
//! the nearest such when several are shortest), which is what std's Grisu/Dragon gives; zmij
//! writes them in exponent form past 1e15 or below 1e-5, std never does, so the digits and the
//! decimal exponent are read back out of zmij's text and placed as std places them: `0.000123`,
//! `1234.5`, `120000000`, `-0`, `NaN`, `inf`. A test compares against std on a sample of every
//! binade; an ignored one on all 2³² bit patterns.

/// The longest text [`write_f32`] writes: `-0.` and 44 zeros before the 1 of the smallest
/// subnormal.
pub const MAX_LEN: usize = 48;

/// Writes the text `format!("{}", v)` gives for `v` at the start of `dst`; returns its length.
#[inline]
pub fn write_f32(dst: &mut [u8; MAX_LEN], v: f32) -> usize {
    let a = v.abs();
    // 1e-6 ≤ |v| < 1e12: zmij writes fixed notation, which is std's text but for an integer's
    // ".0", unless |v| could be a tie (`may_be_tie`).
    if (1e-6..1e12).contains(&a) && !may_be_tie(v) {
        let mut buffer = zmij::Buffer::new();
        let text = buffer.format_finite(v).as_bytes();
        copy_short(dst, text.strip_suffix(b".0").unwrap_or(text))
    } else if a == 0.0 {
        copy_short(dst, if v.is_sign_negative() { b"-0" } else { b"0" })
    } else {
        let mut out = Cursor { dst, len: 0 };
        write_general(&mut out, v);
        out.len
    }
}

/// Copies `src` (a few bytes) to the start of `dst` as two overlapping fixed-size moves rather
/// than a call to `memcpy`, which costs more than the copy; returns its length.
#[inline]
fn copy_short(dst: &mut [u8; MAX_LEN], src: &[u8]) -> usize {
    let n = src.len();
    if (8..=16).contains(&n) {
        let head: [u8; 8] = src[..8].try_into().expect("8 bytes");
        let tail: [u8; 8] = src[n - 8..].try_into().expect("8 bytes");
        dst[..8].copy_from_slice(&head);
        dst[n - 8..n].copy_from_slice(&tail);
    } else if (4..8).contains(&n) {
        let head: [u8; 4] = src[..4].try_into().expect("4 bytes");
        let tail: [u8; 4] = src[n - 4..].try_into().expect("4 bytes");
        dst[..4].copy_from_slice(&head);
        dst[n - 4..n].copy_from_slice(&tail);
    } else {
        dst[..n].copy_from_slice(src);
    }
    n
}

/// Text written into a fixed buffer.
struct Cursor<'a> {
    dst: &'a mut [u8; MAX_LEN],
    len: usize,
}

impl Cursor<'_> {
    fn push(&mut self, c: u8) {
        self.dst[self.len] = c;
        self.len += 1;
    }

    fn extend(&mut self, s: &[u8]) {
        self.dst[self.len..self.len + s.len()].copy_from_slice(s);
        self.len += s.len();
    }

    fn zeros(&mut self, n: usize) {
        self.dst[self.len..self.len + n].fill(b'0');
        self.len += n;
    }
}

/// Whether |v| could lie exactly halfway between two shortest decimals D·10^k and (D + 1)·10^k:
/// a necessary condition, cheap and false for nearly every value ([`is_tie_above`] decides).
///
/// With |v| = odd·2^p, a tie is 2|v| = T·10^k with T = 2D + 1 odd, so p + 1 = k. The half step
/// 10^k/2 must fit within half an ulp (D reads back as v), so T ≥ 2^23 > 10⁷ for normal v; and
/// T < 2·10⁹ + 2 (nine digits at most). For k ≥ 0, odd = T·5^k < 2²⁴ leaves only k = 0 and
/// T = odd ≥ 10⁷; for k < 0, T = odd·5^−k.
#[inline]
fn may_be_tie(v: f32) -> bool {
    const POW5: [u64; 14] = [
        1,
        5,
        25,
        125,
        625,
        3125,
        15625,
        78125,
        390_625,
        1_953_125,
        9_765_625,
        48_828_125,
        244_140_625,
        1_220_703_125,
    ];
    let (m, e) = mantissa_exponent(v);
    let twos = m.trailing_zeros();
    let odd = u64::from(m >> twos);
    let k = twos as i32 + e + 1;
    match k {
        0 => odd >= 10_000_000,
        -13..=-1 => (10_000_000..2_000_000_002).contains(&(odd * POW5[(-k) as usize])),
        _ => false,
    }
}

/// |v| = m·2^e with m an integer below 2²⁴.
#[inline]
fn mantissa_exponent(v: f32) -> (u32, i32) {
    let bits = v.to_bits() & 0x7fff_ffff;
    match bits >> 23 {
        0 => (bits, -149),
        b => (bits & 0x7f_ffff | 1 << 23, b as i32 - 150),
    }
}

/// [`write_f32`] for every value: reads zmij's digits and decimal exponent back out of its text
/// and lays them out as std does, taking the upper of two equally near shortest texts.
fn write_general(out: &mut Cursor<'_>, v: f32) {
    if !v.is_finite() {
        out.extend(if v.is_nan() {
            b"NaN"
        } else if v > 0.0 {
            b"inf"
        } else {
            b"-inf"
        });
        return;
    }
    if v.is_sign_negative() {
        out.push(b'-');
    }
    if v == 0.0 {
        out.push(b'0');
        return;
    }
    let mut buffer = zmij::Buffer::new();
    let text = buffer.format_finite(v.abs()).as_bytes();
    // text = int[.frac][e[-]exp]: gather the significant digits and where the point falls
    // (value = 0.d₁d₂… × 10^point).
    let mut digits = [0u8; 24];
    let mut n = 0usize;
    let mut point: i32 = 0;
    let mut seen_point = false;
    let mut i = 0;
    while i < text.len() {
        let c = text[i];
        match c {
            b'0'..=b'9' => {
                if n == 0 && c == b'0' {
                    // A leading zero (0.000123): moves the point, not a digit.
                    if seen_point {
                        point -= 1;
                    }
                } else {
                    digits[n] = c;
                    n += 1;
                    if !seen_point {
                        point += 1;
                    }
                }
            }
            b'.' => seen_point = true,
            b'e' => break,
            _ => unreachable!("zmij writes digits, '.', 'e'"),
        }
        i += 1;
    }
    if i < text.len() {
        let (negative, start) = match text.get(i + 1) {
            Some(b'-') => (true, i + 2),
            Some(b'+') => (false, i + 2),
            _ => (false, i + 1),
        };
        let e = text[start..]
            .iter()
            .fold(0i32, |acc, &d| acc * 10 + i32::from(d - b'0'));
        point += if negative { -e } else { e };
    }
    while n > 1 && digits[n - 1] == b'0' {
        n -= 1;
    }
    if is_tie_above(v, &digits[..n], point) {
        // std rounds an exact tie between two shortest candidates up, zmij to even: take the
        // upper one.
        let mut j = n;
        loop {
            if j == 0 {
                // 9…9 + 1: a 1 and the point one place further.
                digits[0] = b'1';
                n = 1;
                point += 1;
                break;
            }
            j -= 1;
            if digits[j] == b'9' {
                digits[j] = b'0';
            } else {
                digits[j] += 1;
                break;
            }
        }
        while n > 1 && digits[n - 1] == b'0' {
            n -= 1;
        }
    }
    let digits = &digits[..n];
    // std's flt2dec::digits_to_dec_str with no fractional digits asked for.
    if point <= 0 {
        out.extend(b"0.");
        out.zeros((-point) as usize);
        out.extend(digits);
    } else if (point as usize) < n {
        let (int, frac) = digits.split_at(point as usize);
        out.extend(int);
        out.push(b'.');
        out.extend(frac);
    } else {
        out.extend(digits);
        out.zeros(point as usize - n);
    }
}

/// Whether |v| lies exactly halfway between `digits` × 10^(point − n) and the next decimal one up
/// (|v| = (2D + 1)/2 · 10^k with D the digits' integer and k = point − n): the one case where
/// two shortest texts are equally near and std and zmij choose differently.
fn is_tie_above(v: f32, digits: &[u8], point: i32) -> bool {
    let (m, e) = mantissa_exponent(v);
    let k = point - digits.len() as i32;
    // |v| = m·2^e and 2|v| = T·10^k, T odd: the powers of 2 must agree first.
    let twos = m.trailing_zeros() as i32;
    if twos + e + 1 != k {
        return false;
    }
    let odd = u64::from(m >> twos);
    let t = digits
        .iter()
        .fold(0u64, |acc, &d| acc * 10 + u64::from(d - b'0'))
        * 2
        + 1;
    let pow5 = |n: u32| 5u64.checked_pow(n);
    if k >= 0 {
        pow5(k as u32).and_then(|p| t.checked_mul(p)) == Some(odd)
    } else {
        pow5((-k) as u32).and_then(|p| odd.checked_mul(p)) == Some(t)
    }
}

#[cfg(test)]
mod tests {
    use super::{write_f32, MAX_LEN};

    fn check(v: f32) {
        let mut out = [0u8; MAX_LEN];
        let n = write_f32(&mut out, v);
        let std = format!("{v}");
        assert_eq!(
            std::str::from_utf8(&out[..n]).unwrap(),
            std,
            "bits {:#010x}",
            v.to_bits()
        );
    }

    #[test]
    fn matches_std_on_special_values() {
        for v in [
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.1,
            10.0,
            100.0,
            1e7,
            1e15,
            1e16,
            1.5e16,
            123456790.0,
            1e-5,
            1e-4,
            9.9999e-6,
            f32::MIN_POSITIVE,
            f32::MIN_POSITIVE / 3.0,
            f32::from_bits(1),
            f32::MAX,
            f32::MIN,
            f32::EPSILON,
            f32::NAN,
            -f32::NAN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            std::f32::consts::PI,
            // Exact ties between two shortest texts (std takes the upper): 26889/64 = 420.140625
            // → 420.14063, where zmij gives 420.14062.
            26889.0 / 64.0,
            -26889.0 / 64.0,
            0.5,
            2.5,
            9.5,
            99999.5,
            57.29578,
            1.0 / 3.0,
        ] {
            check(v);
        }
    }

    #[test]
    fn matches_std_across_every_binade() {
        //! Every exponent with mantissas from both ends and a pseudo-random middle, both signs.
        let mut x: u32 = 0x9e37_79b9;
        for exp in 0..=255u32 {
            for m in (0..64u32).chain((1 << 23) - 64..1 << 23) {
                let bits = (exp << 23) | m;
                check(f32::from_bits(bits));
                check(f32::from_bits(bits | 1 << 31));
            }
            for _ in 0..2000 {
                x ^= x << 13;
                x ^= x >> 17;
                x ^= x << 5;
                check(f32::from_bits((exp << 23) | (x >> 9)));
            }
        }
    }

    #[test]
    #[ignore = "all 2³² f32 values: minutes; run with --ignored after touching push_f32"]
    fn matches_std_on_every_f32() {
        use rayon::prelude::*;
        (0..=u32::MAX >> 16).into_par_iter().for_each(|hi| {
            let mut out = [0u8; MAX_LEN];
            let mut std = String::with_capacity(64);
            for lo in 0..=u16::MAX as u32 {
                let v = f32::from_bits(hi << 16 | lo);
                std.clear();
                let n = write_f32(&mut out, v);
                use std::fmt::Write as _;
                let _ = write!(std, "{v}");
                assert_eq!(&out[..n], std.as_bytes(), "bits {:#010x}", v.to_bits());
            }
        });
    }
}
