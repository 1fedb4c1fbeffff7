//! Cameras and the named views of the robot (hero, bottom, close-ups, exploded, side, scale,
//! flight).

use glam::{Mat4, Vec3};

use crate::geometry::{Part, PartGeometry};

/// A pinhole camera in the world frame (mm; +z is the spin axis pointing down).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera {
    /// Eye position, mm.
    pub eye: Vec3,
    /// Point looked at, mm.
    pub target: Vec3,
    /// Which way is up on screen (need not be exact; it must not be parallel to the view).
    pub up: Vec3,
    /// Vertical field of view, degrees.
    pub fov_y_deg: f32,
}

impl Camera {
    /// Computes clip-from-world for an image of the given aspect ratio (wgpu's 0–1 depth).
    #[must_use]
    pub fn clip_from_world(&self, aspect: f32) -> Mat4 {
        let dist = (self.target - self.eye).length().max(1e-3);
        // Depth range sized to the scene: the robot is ~40 mm across.
        let near = (dist - 60.0).max(dist * 0.05).max(0.05);
        let far = dist + 80.0;
        let clip_from_view = glam::camera::rh::proj::directx::perspective(
            self.fov_y_deg.to_radians(),
            aspect,
            near,
            far,
        );
        let view_from_world = glam::camera::rh::view::look_at_mat4(self.eye, self.target, self.up);
        clip_from_view * view_from_world
    }

    /// The camera's (right, up, back) unit vectors in the world.
    #[must_use]
    pub fn basis(&self) -> (Vec3, Vec3, Vec3) {
        let back = (self.eye - self.target).normalize_or(Vec3::Z);
        let right = self.up.cross(back).normalize_or(Vec3::X);
        let up = back.cross(right);
        (right, up, back)
    }
}

/// Projects a world point to pixel coordinates (x right, y down) of a `width`×`height` image
/// through `clip_from_world`; `None` behind the camera. The one clip-to-pixel projection.
#[must_use]
pub fn project_to_pixel(
    clip_from_world: &Mat4,
    world: Vec3,
    width: f32,
    height: f32,
) -> Option<(f32, f32)> {
    let c = *clip_from_world * world.extend(1.0);
    (c.w > 0.0).then(|| {
        (
            (c.x / c.w * 0.5 + 0.5) * width,
            (0.5 - c.y / c.w * 0.5) * height,
        )
    })
}

/// The named camera presets.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CameraPreset {
    /// Three-quarter view of the whole robot from above, like the paper's Fig. 1.
    Hero,
    /// Along the spin axis from below: the wings turn anticlockwise here (§II).
    Bottom,
    /// Close-up of the ratchet from below, parts in front of it hidden (like Fig. 4).
    Ratchet,
    /// Close-up of the steel spring between the shaft and the wing hub, from the side.
    SteelSpring,
    /// Parts separated along the spin axis, labelled (like Fig. 2).
    Exploded,
    /// The whole robot from the side, level with it.
    Side,
    /// The robot on a table beside a US quarter dollar, lit like a product photo (Fig. 1).
    Scale,
    /// The free body from the side, the camera rising with it (`flight.mode = "free"`): the
    /// table, a height scale standing on it, and an arrow along the wake (down through the
    /// wings' disc).
    Flight,
}

impl CameraPreset {
    /// Every preset.
    pub const ALL: [CameraPreset; 8] = [
        CameraPreset::Hero,
        CameraPreset::Bottom,
        CameraPreset::Ratchet,
        CameraPreset::SteelSpring,
        CameraPreset::Exploded,
        CameraPreset::Side,
        CameraPreset::Scale,
        CameraPreset::Flight,
    ];

    /// The preset's name on the command line.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Hero => "hero",
            Self::Bottom => "bottom",
            Self::Ratchet => "ratchet",
            Self::SteelSpring => "steel-spring",
            Self::Exploded => "exploded",
            Self::Side => "side",
            Self::Scale => "scale",
            Self::Flight => "flight",
        }
    }

    /// Builds the view of this preset for a robot of geometry `g`.
    #[must_use]
    pub fn view(self, g: &PartGeometry) -> View {
        let z = |h: f32| PartGeometry::z(f64::from(h)) as f32;
        let l = Aim::of(g);
        let mid = Vec3::new(0.0, 0.0, z((l.base_top + l.wing_center) / 2.0 + 0.5));
        let span = l.wing_length;
        let dir = |azimuth_deg: f32, elevation_deg: f32| {
            let (a, e) = (azimuth_deg.to_radians(), elevation_deg.to_radians());
            // Elevation above the horizon: up is −z.
            Vec3::new(a.cos() * e.cos(), a.sin() * e.cos(), -e.sin())
        };
        let mut hidden = Vec::new();
        let mut explode = false;
        let camera = match self {
            Self::Hero => Camera {
                eye: mid + dir(-60.0, 30.0) * span * 3.4,
                target: mid,
                up: Vec3::NEG_Z,
                fov_y_deg: 20.0,
            },
            Self::Bottom => Camera {
                eye: Vec3::new(0.0, 0.0, span * 2.25),
                target: Vec3::new(0.0, 0.0, z(l.coil_center)),
                up: Vec3::Y,
                fov_y_deg: 30.0,
            },
            Self::Ratchet => {
                hidden = vec![
                    Part::SupportBase,
                    Part::TitaniumSpring,
                    Part::LowerRod,
                    Part::LowerTube,
                    Part::SteelSpring,
                    Part::SteelGlue,
                    Part::UpperRod,
                    Part::UpperTube,
                    Part::WingHub,
                    Part::Wings,
                ];
                let target = Vec3::new(0.0, 0.0, z(l.coil_center));
                Camera {
                    eye: target + Vec3::new(-1.0, -1.8, 11.0),
                    target,
                    up: Vec3::Y,
                    fov_y_deg: 30.0,
                }
            }
            Self::SteelSpring => {
                hidden = vec![Part::Wings];
                let target = Vec3::new(0.0, 0.0, z((l.ring_bottom + l.hub_bottom) / 2.0 + 0.15));
                Camera {
                    eye: target + dir(75.0, -8.0) * 11.0,
                    target,
                    up: Vec3::NEG_Z,
                    fov_y_deg: 30.0,
                }
            }
            Self::Exploded => {
                explode = true;
                // Fitted, so the wing tips stay in frame at every wing angle, the left part
                // of the frame holding the parts and the right the labels.
                fit_camera(
                    &exploded_outline(g),
                    dir(-62.0, 18.0),
                    30.0,
                    ([-0.96, 0.36], [-0.94, 0.94]),
                )
            }
            Self::Side => Camera {
                eye: mid + dir(-90.0, 4.0) * span * 2.35,
                target: mid,
                up: Vec3::NEG_Z,
                fov_y_deg: 30.0,
            },
            Self::Flight => {
                // From the side and a little above, far enough back that 64 mm of the height
                // scale and the whole wing disc are in frame, aimed between the robot and its
                // scale; the frame rises with the body ([`View::follow`]).
                let foot = super::stage::scale_foot(g);
                let target = Vec3::new(0.3 * foot.x, 0.0, z(0.6 * l.wing_center));
                Camera {
                    eye: target + dir(-90.0, 10.0) * span * 6.0,
                    target,
                    up: Vec3::NEG_Z,
                    fov_y_deg: 30.0,
                }
            }
            Self::Scale => {
                // Between the robot and the coin, on the table.
                let coin = super::stage::coin_center(g);
                let target = Vec3::new(0.42 * coin.x, 0.42 * coin.y, z(0.35 * l.wing_center));
                Camera {
                    eye: target + dir(-15.0, 32.0) * span * 6.0,
                    target,
                    up: Vec3::NEG_Z,
                    fov_y_deg: 22.0,
                }
            }
        };
        let table = matches!(self, Self::Hero | Self::Side | Self::Scale | Self::Flight);
        let flight = self == Self::Flight;
        View {
            camera,
            hidden,
            explode,
            labels: explode,
            spin_arrow: self == Self::Bottom,
            table,
            coin: self == Self::Scale,
            follow: flight,
            height_scale: flight,
            wake: flight,
        }
    }
}

impl std::fmt::Display for CameraPreset {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The aspect ratio the presets frame for (the default 1280×720).
const FRAME_ASPECT: f32 = 16.0 / 9.0;

/// Points around the exploded robot's outline: every part's reach from the axis at its lifted
/// heights, on circles (the bodies turn, so a part can be at any angle), world frame, mm.
fn exploded_outline(g: &PartGeometry) -> Vec<Vec3> {
    let lifted = |part: Part, h: f64| PartGeometry::z(h) as f32 - explode_offset(part);
    let w = &g.wings;
    let wing_rise = 0.5 * w.chord * w.pitch.sin();
    let coil_reach = g.coil.arc_radius + g.coil.outer_radius.hypot(0.5 * g.coil.length);
    let rings = [
        (
            Part::Wings,
            w.tip_radius.hypot(0.5 * w.chord),
            w.center - wing_rise,
        ),
        (
            Part::Wings,
            w.tip_radius.hypot(0.5 * w.chord),
            w.center + wing_rise,
        ),
        (
            Part::SupportBase,
            g.base.half_side * std::f64::consts::SQRT_2,
            g.base.span.low,
        ),
        (
            Part::SupportBase,
            g.base.half_side * std::f64::consts::SQRT_2,
            g.base.span.high,
        ),
        (Part::Coil, coil_reach, g.coil.center),
        (Part::LowerRod, g.joints.rod_radius, g.joints.lower_rod.low),
        (Part::UpperRod, g.joints.rod_radius, g.joints.upper_rod.high),
    ];
    let mut points = Vec::new();
    for (part, r, h) in rings {
        for k in 0..32 {
            let a = std::f32::consts::TAU * k as f32 / 32.0;
            let r = r as f32;
            points.push(Vec3::new(r * a.cos(), r * a.sin(), lifted(part, h)));
        }
    }
    points
}

/// A camera looking along `-towards_eye` that fits `points` into the normalised-device box
/// `(x range, y range)` of a [`FRAME_ASPECT`] image at vertical field of view `fov_y_deg`, as
/// close as it can.
fn fit_camera(
    points: &[Vec3],
    towards_eye: Vec3,
    fov_y_deg: f32,
    ndc: ([f32; 2], [f32; 2]),
) -> Camera {
    let (lo, hi) = points.iter().fold(
        (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
        |(lo, hi), &p| (lo.min(p), hi.max(p)),
    );
    let mut target = 0.5 * (lo + hi);
    let camera = |target: Vec3, d: f32| Camera {
        eye: target + towards_eye.normalize() * d,
        target,
        up: Vec3::NEG_Z,
        fov_y_deg,
    };
    let extent = |c: &Camera| {
        let m = c.clip_from_world(FRAME_ASPECT);
        points.iter().fold(
            (
                [f32::INFINITY, f32::NEG_INFINITY],
                [f32::INFINITY, f32::NEG_INFINITY],
            ),
            |(x, y), &p| {
                let q = m * p.extend(1.0);
                let (px, py) = (q.x / q.w, q.y / q.w);
                ([x[0].min(px), x[1].max(px)], [y[0].min(py), y[1].max(py)])
            },
        )
    };
    let (want_x, want_y) = (ndc.0[1] - ndc.0[0], ndc.1[1] - ndc.1[0]);
    let mut d = 100.0;
    for _ in 0..4 {
        // The nearest distance at which the outline's spans fit (bisection: spans shrink
        // with distance).
        let (mut near, mut far) = (1.0f32, 2000.0f32);
        for _ in 0..40 {
            let mid = 0.5 * (near + far);
            let (x, y) = extent(&camera(target, mid));
            if x[1] - x[0] <= want_x && y[1] - y[0] <= want_y {
                far = mid;
            } else {
                near = mid;
            }
        }
        d = far;
        // Slide the target so the outline sits in the box's middle.
        let c = camera(target, d);
        let (x, y) = extent(&c);
        let (right, up, _) = c.basis();
        let half_h = d * (0.5 * fov_y_deg.to_radians()).tan();
        let dx = 0.5 * (x[0] + x[1]) - 0.5 * (ndc.0[0] + ndc.0[1]);
        let dy = 0.5 * (y[0] + y[1]) - 0.5 * (ndc.1[0] + ndc.1[1]);
        target += right * dx * half_h * FRAME_ASPECT + up * dy * half_h;
    }
    camera(target, d)
}

/// The heights (mm above the base's bottom) and sizes the cameras aim by.
struct Aim {
    base_top: f32,
    ring_bottom: f32,
    coil_center: f32,
    hub_bottom: f32,
    wing_center: f32,
    wing_length: f32,
}

impl Aim {
    fn of(g: &PartGeometry) -> Self {
        Self {
            base_top: g.base.span.high as f32,
            ring_bottom: g.ring.span.low as f32,
            coil_center: g.coil.center as f32,
            hub_bottom: g.hub.span.low as f32,
            wing_center: g.wings.center as f32,
            wing_length: g.wings.tip_radius as f32,
        }
    }
}

/// What to draw and from where.
#[derive(Debug, Clone, PartialEq)]
pub struct View {
    /// The camera.
    pub camera: Camera,
    /// Parts left out (to see inside).
    pub hidden: Vec<Part>,
    /// Separate the parts along the spin axis ([`explode_offset`]).
    pub explode: bool,
    /// Label the parts.
    pub labels: bool,
    /// Draw an arrow along the wings' path showing their drive sense (+θ, anticlockwise seen
    /// from below).
    pub spin_arrow: bool,
    /// Stand the robot on a table (the plane under its base), which receives its shadow.
    pub table: bool,
    /// Lay a US quarter dollar on the table beside the robot, for scale (the paper's Fig. 1).
    pub coin: bool,
    /// Raise the camera with the free body (eye and target go up by its height; the clamped
    /// robot never rises).
    pub follow: bool,
    /// Stand a height scale on the table beside the robot, labelled every 10 mm.
    pub height_scale: bool,
    /// Draw an arrow along the wake: down through the wings' disc, away from the lift.
    pub wake: bool,
}

/// How far a part is lifted along the spin axis in the exploded view, mm (upwards).
#[must_use]
pub fn explode_offset(part: Part) -> f32 {
    match part {
        Part::LowerRod => -5.5,
        Part::SupportBase | Part::MagnetHolder | Part::Magnet | Part::StopPosts => 0.0,
        Part::TitaniumSpring => 3.0,
        Part::Coil | Part::DeadCoil | Part::Arms => 6.0,
        Part::Ring => 7.5,
        Part::LowerTube => 8.5,
        Part::Shaft | Part::KaptonBeams => 10.0,
        Part::UpperTube => 11.5,
        Part::SteelSpring | Part::SteelGlue => 13.5,
        Part::UpperRod => 16.0,
        Part::WingHub | Part::Wings => 17.5,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::Robot;

    /// Signed turn of three points at increasing θ on the wings' circle, as seen on screen
    /// (normalised device coordinates, y up): > 0 is anticlockwise.
    fn screen_turn(preset: CameraPreset) -> f32 {
        let robot = Robot::load("calibrated", &[]).unwrap();
        let g = &robot.geometry;
        let m = preset.view(g).camera.clip_from_world(16.0 / 9.0);
        let p = |a: f32| {
            let c =
                m * Vec3::new(10.0 * a.cos(), 10.0 * a.sin(), -g.wings.center as f32).extend(1.0);
            glam::Vec2::new(c.x / c.w, c.y / c.w)
        };
        let (a, b, c) = (p(0.0), p(0.5), p(1.0));
        (b - a).perp_dot(c - b)
    }

    #[test]
    fn exploded_view_fits_the_wing_tips_at_every_angle() {
        // Every vertex of the lifted wings, turned through a whole turn, lands inside the
        // frame of a 16:9 image (the view used to crop the tips at some angles).
        let robot = Robot::load("calibrated", &[]).unwrap();
        let g = &robot.geometry;
        let mesh = crate::geometry::RobotMesh::build(g);
        let m = CameraPreset::Exploded
            .view(g)
            .camera
            .clip_from_world(16.0 / 9.0);
        let lift = explode_offset(Part::Wings);
        let mut worst = 0f32;
        for k in 0..72 {
            let a = std::f32::consts::TAU * k as f32 / 72.0;
            let turn = glam::Quat::from_rotation_z(a);
            for v in mesh.part_vertices(Part::Wings) {
                let p = turn * Vec3::from_array(v.position) - Vec3::Z * lift;
                let c = m * p.extend(1.0);
                worst = worst.max((c.x / c.w).abs()).max((c.y / c.w).abs());
            }
        }
        assert!(
            worst < 1.0,
            "a wing tip leaves the frame (|ndc| = {worst:.3})"
        );
    }

    #[test]
    fn positive_angles_turn_anticlockwise_seen_from_below() {
        // §II: the flywheel always rotates anticlockwise seen from the bottom.
        assert!(screen_turn(CameraPreset::Bottom) > 0.0);
        assert!(
            screen_turn(CameraPreset::Hero) < 0.0,
            "seen from above it is clockwise"
        );
    }
}
