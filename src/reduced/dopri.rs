//! The Dormand–Prince 5(4) Runge–Kutta step (with its embedded error estimate) on fixed-size
//! states: the integrator of the reduced model.

/// Butcher tableau of Dormand & Prince (1980), RK5(4)7M.
const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
/// 5th-order weights (= last row of A: the method is FSAL).
const B5: [f64; 7] = [
    35.0 / 384.0,
    0.0,
    500.0 / 1113.0,
    125.0 / 192.0,
    -2187.0 / 6784.0,
    11.0 / 84.0,
    0.0,
];
/// 4th-order embedded weights.
const B4: [f64; 7] = [
    5179.0 / 57600.0,
    0.0,
    7571.0 / 16695.0,
    393.0 / 640.0,
    -92097.0 / 339200.0,
    187.0 / 2100.0,
    1.0 / 40.0,
];

/// The result of one step.
pub struct Step<const N: usize> {
    /// State at t + h (5th order).
    pub y: [f64; N],
    /// Derivative at t + h (the FSAL stage, reused as the next step's first stage).
    pub f: [f64; N],
    /// Local error estimate (5th − 4th order) per component.
    pub err: [f64; N],
}

/// Takes one step of size `h` from `(t, y)` with `f0 = rhs(t, y)`.
#[inline]
pub fn step<const N: usize>(
    rhs: &impl Fn(f64, &[f64; N]) -> [f64; N],
    t: f64,
    y: &[f64; N],
    f0: &[f64; N],
    h: f64,
) -> Step<N> {
    let mut k = [[0.0; N]; 7];
    k[0] = *f0;
    for s in 1..7 {
        let mut ys = *y;
        for (j, kj) in k.iter().enumerate().take(s) {
            let a = A[s][j];
            if a != 0.0 {
                for i in 0..N {
                    ys[i] += h * a * kj[i];
                }
            }
        }
        k[s] = rhs(t + C[s] * h, &ys);
    }
    let mut y5 = *y;
    let mut err = [0.0; N];
    for (s, ks) in k.iter().enumerate() {
        let (b5, d) = (B5[s], B5[s] - B4[s]);
        for i in 0..N {
            y5[i] += h * b5 * ks[i];
            err[i] += h * d * ks[i];
        }
    }
    Step {
        y: y5,
        f: k[6],
        err,
    }
}

/// Cubic Hermite interpolation of component `i` at fraction `u` ∈ [0, 1] of a step of size `h`.
#[inline]
#[must_use]
pub fn hermite(y0: f64, f0: f64, y1: f64, f1: f64, h: f64, u: f64) -> f64 {
    let u2 = u * u;
    let u3 = u2 * u;
    (2.0 * u3 - 3.0 * u2 + 1.0) * y0
        + (u3 - 2.0 * u2 + u) * h * f0
        + (-2.0 * u3 + 3.0 * u2) * y1
        + (u3 - u2) * h * f1
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fifth_order_convergence_on_harmonic_oscillator() {
        let rhs = |_t: f64, y: &[f64; 2]| [y[1], -y[0]];
        let run = |n: usize| {
            let h = 1.0 / n as f64;
            let (mut t, mut y) = (0.0, [1.0, 0.0]);
            let mut f = rhs(t, &y);
            for _ in 0..n {
                let s = step(&rhs, t, &y, &f, h);
                y = s.y;
                f = s.f;
                t += h;
            }
            (y[0] - 1.0_f64.cos()).abs()
        };
        let ratio = run(10) / run(20);
        // Global error of a 5th-order method falls by 2⁵ = 32 when h halves.
        assert!(ratio > 25.0 && ratio < 40.0, "ratio {ratio}");
    }
}
