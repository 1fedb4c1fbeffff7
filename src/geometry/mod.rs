//! Procedural triangle meshes of every part of the robot (Table III), dimensioned from the robot
//! file: [`Scene::build`] places them; [`Part`], [`Body`] and [`Material`] say what each triangle is.

mod part;
mod scene;
mod shape;

pub use self::part::{Body, Material, Part};
pub use self::scene::{Layout, RatchetProfile, Scene, Vertex};
pub use self::shape::Shape;
