//! The WGSL sources in `shaders/`, embedded from this one place.

/// The robot: body transforms, spring twist, Kapton beam bending, lighting.
pub const SCENE: &str = include_str!("../../shaders/scene.wgsl");

/// Every shader with its file name (what the naga test validates).
pub const ALL: [(&str, &str); 1] = [("scene.wgsl", SCENE)];
