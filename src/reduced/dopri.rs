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

/// An ODE right-hand side ẏ = f(t, y). A trait rather than a closure so that its
/// `#[inline(always)]` evaluation is inlined into every stage of [`step`].
pub trait System<const N: usize> {
    /// Computes f(t, y).
    fn rhs(&self, t: f64, y: &[f64; N]) -> [f64; N];
}

/// The result of one step.
#[derive(Debug, Clone, Copy)]
pub struct Step<const N: usize> {
    /// State at t + h (5th order).
    pub y: [f64; N],
    /// Derivative at t + h (the FSAL stage, reused as the next step's first stage).
    pub f: [f64; N],
    /// Local error estimate (5th − 4th order) per component.
    pub err: [f64; N],
}

/// Takes one step of size `h` from `(t, y)` with `f0 = rhs(t, y)`.
///
/// Written out stage by stage, so that the compiler keeps the stages in registers and the
/// processor can overlap what does not depend on the previous stage; the arithmetic is that of
/// the tableau loop, term for term and in the same order (`ys_i = y_i + (h·a_s0)·k0_i + …`,
/// skipping the zero entries of A), so the results are the same bits.
#[inline(always)]
pub fn step<const N: usize>(
    sys: &impl System<N>,
    t: f64,
    y: &[f64; N],
    f0: &[f64; N],
    h: f64,
) -> Step<N> {
    let k0 = *f0;
    let k1 = sys.rhs(t + C[1] * h, &stage(y, h, &A[1], [&k0]));
    let k2 = sys.rhs(t + C[2] * h, &stage(y, h, &A[2], [&k0, &k1]));
    let k3 = sys.rhs(t + C[3] * h, &stage(y, h, &A[3], [&k0, &k1, &k2]));
    let k4 = sys.rhs(t + C[4] * h, &stage(y, h, &A[4], [&k0, &k1, &k2, &k3]));
    let k5 = sys.rhs(t + C[5] * h, &stage(y, h, &A[5], [&k0, &k1, &k2, &k3, &k4]));
    let k6 = sys.rhs(
        t + C[6] * h,
        &stage(y, h, &A[6], [&k0, &k1, &k2, &k3, &k4, &k5]),
    );
    let k = [&k0, &k1, &k2, &k3, &k4, &k5, &k6];
    let mut y5 = *y;
    let mut err = [0.0; N];
    for (s, ks) in k.iter().enumerate() {
        let (b5, d) = (B5[s], B5[s] - B4[s]);
        for i in 0..N {
            y5[i] += h * b5 * ks[i];
            err[i] += h * d * ks[i];
        }
    }
    Step { y: y5, f: k6, err }
}

/// The state at which stage `s` is evaluated: `y + Σ_j (h·a_j)·k_j` over the earlier stages, in
/// order, leaving out the zero entries of `a`.
#[inline(always)]
fn stage<const N: usize, const S: usize>(
    y: &[f64; N],
    h: f64,
    a: &[f64; 6],
    k: [&[f64; N]; S],
) -> [f64; N] {
    let mut ys = *y;
    for (j, kj) in k.iter().enumerate() {
        if a[j] != 0.0 {
            for i in 0..N {
                ys[i] += h * a[j] * kj[i];
            }
        }
    }
    ys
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
        struct Oscillator;
        impl System<2> for Oscillator {
            fn rhs(&self, _t: f64, y: &[f64; 2]) -> [f64; 2] {
                [y[1], -y[0]]
            }
        }
        let run = |n: usize| {
            let h = 1.0 / n as f64;
            let (mut t, mut y) = (0.0, [1.0, 0.0]);
            let mut f = Oscillator.rhs(t, &y);
            for _ in 0..n {
                let s = step(&Oscillator, t, &y, &f, h);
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
