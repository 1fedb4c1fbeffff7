//! The robot's parts: [`PartGeometry`], the one description of every part's dimensions and
//! placement (in one frame) that the rigid bodies and the meshes are both built from;
//! [`RobotMesh`], the triangles of every part of Table III; [`Part`], [`Body`] and [`Material`],
//! what each triangle is.

mod dimensions;
mod mesh;
mod part;
pub mod part_geometry;
mod ratchet_profile;
mod shape;

pub use self::mesh::{RobotMesh, Vertex};
pub use self::part::{Body, Material, Part};
pub use self::part_geometry::{PartGeometry, RatchetProfile, Span};
pub use self::shape::Shape;
