//! Cameras and the named views of the robot (hero, bottom, close-ups, exploded, side).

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
}

impl CameraPreset {
    /// Every preset.
    pub const ALL: [CameraPreset; 6] = [
        CameraPreset::Hero,
        CameraPreset::Bottom,
        CameraPreset::Ratchet,
        CameraPreset::SteelSpring,
        CameraPreset::Exploded,
        CameraPreset::Side,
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
                let target =
                    Vec3::new(1.5, 0.0, z(explode_offset(Part::Shaft) + l.shaft_top - 2.5));
                Camera {
                    eye: target + dir(-62.0, 18.0) * 57.0,
                    target,
                    up: Vec3::NEG_Z,
                    fov_y_deg: 30.0,
                }
            }
            Self::Side => Camera {
                eye: mid + dir(-90.0, 4.0) * span * 2.35,
                target: mid,
                up: Vec3::NEG_Z,
                fov_y_deg: 30.0,
            },
        };
        View {
            camera,
            hidden,
            explode,
            labels: explode,
            spin_arrow: self == Self::Bottom,
        }
    }
}

impl std::fmt::Display for CameraPreset {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The heights (mm above the base's bottom) and sizes the cameras aim by.
struct Aim {
    base_top: f32,
    ring_bottom: f32,
    coil_center: f32,
    shaft_top: f32,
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
            shaft_top: g.shaft.span.high as f32,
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
}

/// How far a part is lifted along the spin axis in the exploded view, mm (upwards).
#[must_use]
pub fn explode_offset(part: Part) -> f32 {
    match part {
        Part::LowerRod => -5.5,
        Part::SupportBase | Part::MagnetHolder | Part::Magnet => 0.0,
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
    fn positive_angles_turn_anticlockwise_seen_from_below() {
        // §II: the flywheel always rotates anticlockwise seen from the bottom.
        assert!(screen_turn(CameraPreset::Bottom) > 0.0);
        assert!(
            screen_turn(CameraPreset::Hero) < 0.0,
            "seen from above it is clockwise"
        );
    }
}
