//! B(y): the coil's coupling κ(y) = B(y)·l·n from the magnet and winding geometry.
//!
//! The paper computed B(y) by FEA (§II-B). Here the axially magnetised cylinder is replaced by its
//! equivalent surface current K = B_r/µ₀ on the side wall, and the force on the coil along its axis
//! is `F = I·n·⟨∂Φ/∂z⟩`, the mean over the winding cross-section of the axial gradient of the flux
//! that the magnet sends through one turn. (`2πr·B_r = −∂Φ/∂z`, so this *is* the radial field
//! averaged over the winding volume times the turn length, written without a second integral.)
//! The flux through a turn of radius ρ at axial offset z from a current loop of radius a is the
//! mutual inductance of two coaxial loops, in complete elliptic integrals. Over the winding,
//! `∫∂Φ/∂z dz` telescopes to `Φ(ρ, y − h/2) − Φ(ρ, y + h/2)`, so κ(y) needs Φ only at the two end
//! planes of the winding.
//!
//! Sign convention: κ(y) > 0 for y > 0, so a positive current pushes a coil that sits at y > 0
//! further along +y. κ is odd in y (B(0) = 0: from exact rest the drive cannot start the coil).

use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};

/// Complete elliptic integrals K(m) and E(m) of parameter m = k², by the arithmetic–geometric mean.
#[must_use]
pub fn elliptic_ke(m: f64) -> (f64, f64) {
    let mut a = 1.0_f64;
    let mut b = (1.0 - m).sqrt();
    let mut c2_sum = m; // Σ 2^(n−1) c_n², with c_0² = m weighted ½·2⁰… see below
    let mut pow = 1.0;
    // E/K = 1 − Σ_{n≥0} 2^(n−1) c_n², c_0 = k.
    let mut sum = 0.5 * c2_sum;
    for _ in 0..40 {
        let an = 0.5 * (a + b);
        let bn = (a * b).sqrt();
        let cn = 0.5 * (a - b);
        c2_sum = cn * cn;
        sum += pow * c2_sum;
        pow *= 2.0;
        a = an;
        b = bn;
        if cn.abs() < 1e-16 * a {
            break;
        }
    }
    let k = std::f64::consts::PI / (2.0 * a);
    (k, k * (1.0 - sum))
}

/// Flux (T·mm²) through a loop of radius `rho` (mm) at axial offset `z` (mm) from the midplane of a
/// cylinder magnet of radius `a`, height `h` and remanence `br` (T), by Gauss–Legendre quadrature of
/// the loop–loop mutual inductance over the magnet's equivalent surface current.
fn flux(rho: f64, z: f64, a: f64, h: f64, br: f64, nodes: &[(f64, f64)]) -> f64 {
    let mut total = 0.0;
    for &(x, w) in nodes {
        let zs = 0.5 * h * x; // source loop height in the magnet
        let d = z - zs;
        let m = 4.0 * a * rho / ((a + rho).powi(2) + d * d);
        let k = m.sqrt();
        let (kk, ee) = elliptic_ke(m);
        // M = µ0 √(aρ) [(2/k − k) K − (2/k) E]; the µ0 cancels against K = B_r/µ0.
        total += w * ((2.0 / k - k) * kk - 2.0 / k * ee);
    }
    br * (a * rho).sqrt() * total * 0.5 * h
}

/// Gauss–Legendre nodes and weights on [−1, 1], by Newton iteration on P_n.
#[must_use]
pub fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let mut x = (std::f64::consts::PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 1.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
            let dx = p1 / dp;
            x -= dx;
            if dx.abs() < 1e-15 {
                break;
            }
        }
        out.push((x, 2.0 / ((1.0 - x * x) * dp * dp)));
    }
    out
}

/// The geometry that fixes κ(y) (all mm, T), and the table layout.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WindingGeometry {
    /// Magnet radius.
    pub magnet_radius: f64,
    /// Magnet height.
    pub magnet_height: f64,
    /// Magnet remanence B_r, T.
    pub remanence: f64,
    /// Winding inner radius.
    pub inner_radius: f64,
    /// Winding outer radius.
    pub outer_radius: f64,
    /// Winding height.
    pub height: f64,
    /// Total turns n.
    pub turns: f64,
    /// Table spans |y| ≤ this.
    pub half_range: f64,
    /// Table points.
    pub points: usize,
}

impl WindingGeometry {
    /// The geometry's exact bits: the key of the table cache and of the presets' tables that
    /// `build.rs` computes (`super::field_presets`).
    pub(crate) fn key(&self) -> [u64; 9] {
        [
            self.magnet_radius.to_bits(),
            self.magnet_height.to_bits(),
            self.remanence.to_bits(),
            self.inner_radius.to_bits(),
            self.outer_radius.to_bits(),
            self.height.to_bits(),
            self.turns.to_bits(),
            self.half_range.to_bits(),
            self.points as u64,
        ]
    }
}

/// κ(y) in N/A (= mN/mA = V per mm/ms), tabulated on a uniform grid and interpolated by cubic
/// Hermite splines (C¹, exact slopes from the table's own central differences).
#[derive(Debug, Clone)]
pub struct CouplingTable {
    y0: f64,
    inv_dy: f64,
    dy: f64,
    values: Vec<f64>,
    slopes: Vec<f64>,
    scale: f64,
}

impl CouplingTable {
    /// Computes the geometric table (cached per geometry: sweeps reuse it), scale 1.
    #[must_use]
    pub fn geometric(g: &WindingGeometry) -> Self {
        static CACHE: OnceLock<Mutex<HashMap<[u64; 9], Arc<CouplingTable>>>> = OnceLock::new();
        let cache = CACHE.get_or_init(|| Mutex::new(HashMap::new()));
        if let Some(t) = cache
            .lock()
            .map(|c| c.get(&g.key()).cloned())
            .ok()
            .flatten()
        {
            return (*t).clone();
        }
        let table = Self::compute(g);
        if let Ok(mut c) = cache.lock() {
            c.insert(g.key(), Arc::new(table.clone()));
        }
        table
    }

    /// Computes the table from the geometry: the full quadrature (≈ 12 ms on 2 cores). `build.rs`
    /// runs this same function for the presets, whose tables are therefore these very bits.
    pub(crate) fn compute(g: &WindingGeometry) -> Self {
        let n = g.points.max(16);
        let dy = 2.0 * g.half_range / (n - 1) as f64;
        let z_nodes = gauss_legendre(64);
        let r_nodes = gauss_legendre(16);
        let a = g.magnet_radius;
        // Φ(ρ, z) at the end planes z = y ± h/2 of every table row: on a grid of spacing dy when
        // h/2 is a whole number of steps, else evaluated directly.
        let radial: Vec<(f64, f64)> = r_nodes
            .iter()
            .map(|&(x, w)| {
                let rho = 0.5 * (g.inner_radius + g.outer_radius)
                    + 0.5 * (g.outer_radius - g.inner_radius) * x;
                (rho, 0.5 * w) // mean over ρ: weights sum to 1
            })
            .collect();
        let phi = |z: f64| -> f64 {
            let z = z.abs(); // Φ is even in z
            radial
                .iter()
                .map(|&(rho, w)| w * flux(rho, z, a, g.magnet_height, g.remanence, &z_nodes))
                .sum()
        };
        let half_h = 0.5 * g.height;
        let mut memo: HashMap<u64, f64> = HashMap::new();
        let mut phi_memo = |z: f64| -> f64 {
            // Round to 1e-9 mm so the symmetric end planes of neighbouring rows share work.
            let key = (z.abs() * 1e9).round() as u64;
            *memo.entry(key).or_insert_with(|| phi(z))
        };
        let values: Vec<f64> = (0..n)
            .map(|i| {
                let y = -g.half_range + i as f64 * dy;
                // κ = n ⟨∂Φ/∂z⟩ over the winding, T·mm → ×1e-3 for N/A; sign: κ > 0 for y > 0.
                let mean_grad = (phi_memo(y - half_h) - phi_memo(y + half_h)) / g.height;
                g.turns * mean_grad * 1e-3
            })
            .collect();
        Self::from_values(g, values)
    }

    /// Builds the table from its geometric values κ(y_i), N/A at scale 1, on the grid of `g`
    /// (what [`Self::compute`] tabulates): the slopes follow from the values.
    pub(crate) fn from_values(g: &WindingGeometry, values: Vec<f64>) -> Self {
        let n = values.len();
        assert_eq!(n, g.points.max(16), "one κ value per point of the table");
        let dy = 2.0 * g.half_range / (n - 1) as f64;
        let slopes = (0..n)
            .map(|i| {
                if i == 0 {
                    (values[1] - values[0]) / dy
                } else if i == n - 1 {
                    (values[n - 1] - values[n - 2]) / dy
                } else {
                    (values[i + 1] - values[i - 1]) / (2.0 * dy)
                }
            })
            .collect();
        Self {
            y0: -g.half_range,
            inv_dy: 1.0 / dy,
            dy,
            values,
            slopes,
            scale: 1.0,
        }
    }

    /// The geometric values κ(y_i) at the table's points, N/A, unscaled.
    #[cfg_attr(not(test), allow(dead_code))] // build.rs and the tests read them
    pub(crate) fn geometric_values(&self) -> &[f64] {
        &self.values
    }

    /// Returns a copy whose values are multiplied by `scale` (the calibration factor).
    #[must_use]
    pub fn scaled(mut self, scale: f64) -> Self {
        self.scale = scale;
        self
    }

    /// The calibration factor applied to the geometric field.
    #[must_use]
    pub fn scale(&self) -> f64 {
        self.scale
    }

    /// The largest |y| the table covers, mm.
    #[must_use]
    pub fn half_range(&self) -> f64 {
        -self.y0
    }

    /// Evaluates κ(y), N/A; `None` outside the table.
    #[inline]
    #[must_use]
    pub fn try_eval(&self, y: f64) -> Option<f64> {
        (y.abs() <= self.half_range()).then(|| self.eval(y))
    }

    /// Evaluates κ(y), N/A, holding the end value outside the table (callers that care check
    /// [`Self::try_eval`] or [`Self::half_range`]).
    #[inline(always)]
    #[must_use]
    pub fn eval(&self, y: f64) -> f64 {
        let last = self.values.len() - 2;
        let s = ((y - self.y0) * self.inv_dy).max(0.0);
        let i = (s as usize).min(last);
        let t = (s - i as f64).min(1.0);
        let (p0, p1) = (self.values[i], self.values[i + 1]);
        let (m0, m1) = (self.slopes[i] * self.dy, self.slopes[i + 1] * self.dy);
        let t2 = t * t;
        let t3 = t2 * t;
        let v = (2.0 * t3 - 3.0 * t2 + 1.0) * p0
            + (t3 - 2.0 * t2 + t) * m0
            + (-2.0 * t3 + 3.0 * t2) * p1
            + (t3 - t2) * m1;
        v * self.scale
    }

    /// The largest |κ| in the table and where it is, (y mm, κ N/A).
    #[must_use]
    pub fn peak(&self) -> (f64, f64) {
        let (i, v) = self
            .values
            .iter()
            .enumerate()
            .fold(
                (0, 0.0_f64),
                |(bi, bv), (i, &v)| if v > bv { (i, v) } else { (bi, bv) },
            );
        (self.y0 + i as f64 * self.dy, v * self.scale)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn elliptic_integrals_match_known_values() {
        let (k, e) = elliptic_ke(0.5);
        assert!((k - 1.854_074_677_301_372).abs() < 1e-13);
        assert!((e - 1.350_643_881_047_675).abs() < 1e-13);
        let (k0, e0) = elliptic_ke(0.0);
        assert!((k0 - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
        assert!((e0 - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    }

    #[test]
    fn gauss_legendre_integrates_polynomials_exactly() {
        let nodes = gauss_legendre(8);
        let s: f64 = nodes.iter().map(|&(x, w)| w * x.powi(14)).sum();
        assert!((s - 2.0 / 15.0).abs() < 1e-14);
    }
}
