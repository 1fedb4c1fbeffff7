//! The background gradient, composited on the CPU under the robot's alpha after readback.

/// The vertical background gradient, composited on the CPU under the robot's alpha.
///
/// A full-screen background pass costs lavapipe about as much as the whole robot at 4× MSAA
/// (every sample of every pixel is written and depth-tested); blending on the CPU after readback
/// costs a few milliseconds and leaves anti-aliased edges intact (the resolve averages the
/// robot's colour with transparent samples, i.e. premultiplied alpha).
pub(super) struct Background {
    /// sRGB bytes of the gradient per row (alpha 0 fast path).
    rows: Vec<[u8; 3]>,
    /// Linear gradient colour per row.
    rows_linear: Vec<[f32; 3]>,
    /// sRGB byte → linear.
    to_linear: [f32; 256],
}

impl Background {
    /// Linear RGB at the top and bottom of the image.
    const TOP: [f32; 3] = [0.23, 0.26, 0.31];
    const BOTTOM: [f32; 3] = [0.035, 0.04, 0.05];
    /// The same, for the shader (the table fades into the gradient there).
    pub(super) const TOP_LINEAR: glam::Vec3 = glam::Vec3::from_array(Self::TOP);
    pub(super) const BOTTOM_LINEAR: glam::Vec3 = glam::Vec3::from_array(Self::BOTTOM);

    pub(super) fn new(height: u32) -> Self {
        let rows_linear: Vec<[f32; 3]> = (0..height)
            .map(|y| {
                let u = y as f32 / (height.max(2) - 1) as f32;
                std::array::from_fn(|k| Self::TOP[k] + (Self::BOTTOM[k] - Self::TOP[k]) * u)
            })
            .collect();
        let rows = rows_linear.iter().map(|c| c.map(srgb_byte)).collect();
        let to_linear = std::array::from_fn(|i| {
            let c = i as f32 / 255.0;
            if c <= 0.04045 {
                c / 12.92
            } else {
                ((c + 0.055) / 1.055).powf(2.4)
            }
        });
        Self {
            rows,
            rows_linear,
            to_linear,
        }
    }

    /// sRGB byte → linear value.
    pub(super) fn to_linear(&self) -> &[f32; 256] {
        &self.to_linear
    }

    /// Puts the gradient under every pixel whose alpha is below 1 (rows of `width` RGBA pixels).
    pub(super) fn composite(&self, pixels: &mut [u8], width: usize) {
        for (y, row) in pixels.chunks_exact_mut(width * 4).enumerate() {
            let (bg, bg_lin) = (self.rows[y], self.rows_linear[y]);
            for p in row.chunks_exact_mut(4) {
                match p[3] {
                    255 => {}
                    0 => {
                        p[..3].copy_from_slice(&bg);
                        p[3] = 255;
                    }
                    a => {
                        let a = f32::from(a) / 255.0;
                        for k in 0..3 {
                            let c = self.to_linear[p[k] as usize] + bg_lin[k] * (1.0 - a);
                            p[k] = srgb_byte(c);
                        }
                        p[3] = 255;
                    }
                }
            }
        }
    }
}

/// Encodes a linear value as an sRGB byte.
pub(super) fn srgb_byte(c: f32) -> u8 {
    let c = c.clamp(0.0, 1.0);
    let s = if c <= 0.003_130_8 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    };
    (s * 255.0).round() as u8
}
