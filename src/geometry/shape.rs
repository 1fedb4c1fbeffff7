//! Triangle-mesh primitives (boxes, tubes, cylinders, extrusions, swept rods) and crease normals.

use glam::{Mat4, Vec2, Vec3};

/// An indexed triangle mesh without normals: what a primitive produces before it joins a scene.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Shape {
    /// Vertex positions, mm.
    pub positions: Vec<Vec3>,
    /// Triangles as indices into `positions`.
    pub triangles: Vec<[u32; 3]>,
}

impl Shape {
    /// Builds an axis-aligned box centred at the origin with the given half extents, mm.
    #[must_use]
    pub fn cuboid(half: Vec3) -> Self {
        let c = parry3d_f64::shape::Cuboid::new(glam::DVec3::new(
            f64::from(half.x),
            f64::from(half.y),
            f64::from(half.z),
        ));
        let (v, t) = c.to_trimesh();
        Self {
            positions: v.iter().map(|p| p.as_vec3()).collect(),
            triangles: t,
        }
    }

    /// Builds a solid cylinder of `radius` and `height` (mm) along +z, centred at the origin.
    #[must_use]
    pub fn cylinder(radius: f32, height: f32, segments: u32) -> Self {
        let c = parry3d_f64::shape::Cylinder::new(f64::from(height) / 2.0, f64::from(radius));
        let (v, t) = c.to_trimesh(segments.max(3));
        // parry's cylinder axis is +y; ours is +z.
        Self {
            positions: v
                .iter()
                .map(|p| Vec3::new(p.x as f32, -(p.z as f32), p.y as f32))
                .collect(),
            triangles: t,
        }
    }

    /// Builds a hollow tube (annulus of radii `r_in` < `r_out`, mm) of `height` along +z, centred
    /// at the origin.
    #[must_use]
    pub fn tube(r_in: f32, r_out: f32, height: f32, segments: u32) -> Self {
        let n = segments.max(3) as usize;
        let ring = |r: f32| -> Vec<Vec2> {
            (0..n)
                .map(|i| {
                    let a = std::f32::consts::TAU * i as f32 / n as f32;
                    Vec2::new(r * a.cos(), r * a.sin())
                })
                .collect()
        };
        Self::extrude_annulus(&ring(r_in), &ring(r_out), -height / 2.0, height / 2.0)
    }

    /// Extrudes the region between two closed polylines with the same number of points (`inner`
    /// inside `outer`, both anticlockwise, point i of one facing point i of the other) from
    /// `z0` to `z1`.
    #[must_use]
    pub fn extrude_annulus(inner: &[Vec2], outer: &[Vec2], z0: f32, z1: f32) -> Self {
        assert_eq!(
            inner.len(),
            outer.len(),
            "extrude_annulus needs matched polylines"
        );
        let n = inner.len() as u32;
        let mut positions = Vec::with_capacity(4 * n as usize);
        for z in [z0, z1] {
            positions.extend(inner.iter().map(|p| p.extend(z)));
            positions.extend(outer.iter().map(|p| p.extend(z)));
        }
        // Index of point i of (layer, ring): layer 0 = z0, 1 = z1; ring 0 = inner, 1 = outer.
        let id = |layer: u32, ring: u32, i: u32| layer * 2 * n + ring * n + (i % n);
        let mut triangles = Vec::with_capacity(8 * n as usize);
        let mut quad = |a: u32, b: u32, c: u32, d: u32| {
            triangles.push([a, b, c]);
            triangles.push([a, c, d]);
        };
        for i in 0..n {
            let j = i + 1;
            quad(id(1, 0, i), id(1, 1, i), id(1, 1, j), id(1, 0, j)); // top
            quad(id(0, 0, i), id(0, 0, j), id(0, 1, j), id(0, 1, i)); // bottom
            quad(id(0, 1, i), id(0, 1, j), id(1, 1, j), id(1, 1, i)); // outer wall
            quad(id(0, 0, i), id(1, 0, i), id(1, 0, j), id(0, 0, j)); // inner wall
        }
        Self {
            positions,
            triangles,
        }
    }

    /// Extrudes a convex polygon (anticlockwise, in the xy plane) from `z0` to `z1`, with `layers`
    /// slices along z so the prism can be bent or twisted smoothly by a vertex shader.
    #[must_use]
    pub fn prism(polygon: &[Vec2], z0: f32, z1: f32, layers: u32) -> Self {
        let n = polygon.len() as u32;
        let layers = layers.max(1);
        let mut positions = Vec::new();
        for l in 0..=layers {
            let z = z0 + (z1 - z0) * l as f32 / layers as f32;
            positions.extend(polygon.iter().map(|p| p.extend(z)));
        }
        let mut triangles = Vec::new();
        for l in 0..layers {
            for i in 0..n {
                let j = (i + 1) % n;
                let (a, b, c, d) = (l * n + i, l * n + j, (l + 1) * n + j, (l + 1) * n + i);
                triangles.push([a, b, c]);
                triangles.push([a, c, d]);
            }
        }
        let top = layers * n;
        for i in 1..n.saturating_sub(1) {
            triangles.push([0, i + 1, i]);
            triangles.push([top, top + i, top + i + 1]);
        }
        Self {
            positions,
            triangles,
        }
    }

    /// A box `[x0,x1] × [y0,y1] × [z0,z1]` with `layers` slices along z.
    #[must_use]
    pub fn bar(x: [f32; 2], y: [f32; 2], z: [f32; 2], layers: u32) -> Self {
        let rect = [
            Vec2::new(x[0], y[0]),
            Vec2::new(x[1], y[0]),
            Vec2::new(x[1], y[1]),
            Vec2::new(x[0], y[1]),
        ];
        Self::prism(&rect, z[0], z[1], layers)
    }

    /// Builds a round rod of `radius` swept along an open polyline `path` (mm).
    #[must_use]
    pub fn swept_rod(path: &[Vec3], radius: f32, segments: u32) -> Self {
        let n = segments.max(3);
        let mut positions = Vec::new();
        let mut triangles = Vec::new();
        if path.len() < 2 {
            return Self::default();
        }
        for (k, &p) in path.iter().enumerate() {
            let prev = path[k.saturating_sub(1)];
            let next = path[(k + 1).min(path.len() - 1)];
            let dir = (next - prev).normalize_or(Vec3::Z);
            let side = if dir.z.abs() < 0.9 { Vec3::Z } else { Vec3::X };
            let u = dir.cross(side).normalize();
            let v = dir.cross(u);
            for i in 0..n {
                let a = std::f32::consts::TAU * i as f32 / n as f32;
                positions.push(p + radius * (u * a.cos() + v * a.sin()));
            }
        }
        for k in 0..path.len() as u32 - 1 {
            for i in 0..n {
                let j = (i + 1) % n;
                let (a, b, c, d) = (k * n + i, k * n + j, (k + 1) * n + j, (k + 1) * n + i);
                triangles.push([a, b, c]);
                triangles.push([a, c, d]);
            }
        }
        // End caps as fans around a centre vertex.
        for (k, p) in [
            (0u32, path[0]),
            (path.len() as u32 - 1, path[path.len() - 1]),
        ] {
            let c = positions.len() as u32;
            positions.push(p);
            for i in 0..n {
                let j = (i + 1) % n;
                triangles.push([c, k * n + j, k * n + i]);
            }
        }
        Self {
            positions,
            triangles,
        }
    }

    /// Returns this shape with every position mapped by `world_from_shape`.
    #[must_use]
    pub fn transformed(mut self, world_from_shape: Mat4) -> Self {
        for p in &mut self.positions {
            *p = world_from_shape.transform_point3(*p);
        }
        self
    }

    /// Computes one normal per triangle corner: the area-weighted mean of the normals of the
    /// triangles around that vertex whose direction is within `crease_deg` of this triangle's,
    /// so curved surfaces look smooth and edges stay sharp. Degenerate triangles get +z.
    #[must_use]
    pub fn corner_normals(&self, crease_deg: f32) -> Vec<[Vec3; 3]> {
        let face: Vec<Vec3> = self
            .triangles
            .iter()
            .map(|t| {
                let [a, b, c] = t.map(|i| self.positions[i as usize]);
                (b - a).cross(c - a)
            })
            .collect();
        let unit: Vec<Vec3> = face.iter().map(|f| f.normalize_or(Vec3::Z)).collect();
        let mut around: Vec<Vec<u32>> = vec![Vec::new(); self.positions.len()];
        for (ti, t) in self.triangles.iter().enumerate() {
            for &v in t {
                around[v as usize].push(ti as u32);
            }
        }
        let cos_crease = crease_deg.to_radians().cos();
        self.triangles
            .iter()
            .enumerate()
            .map(|(ti, t)| {
                t.map(|v| {
                    let mut sum = Vec3::ZERO;
                    for &o in &around[v as usize] {
                        // Opposite-facing neighbours (the two sides of a thin plate) count as the
                        // same direction only when they truly are: never blend across a fold.
                        if unit[o as usize].dot(unit[ti]) >= cos_crease {
                            sum += face[o as usize];
                        }
                    }
                    sum.normalize_or(unit[ti])
                })
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cylinder_is_along_z_and_sized() {
        let s = Shape::cylinder(0.8, 1.6, 24);
        let zmax = s.positions.iter().map(|p| p.z).fold(f32::MIN, f32::max);
        let rmax = s
            .positions
            .iter()
            .map(|p| p.truncate().length())
            .fold(0.0, f32::max);
        assert!((zmax - 0.8).abs() < 1e-6, "half height {zmax}");
        assert!((rmax - 0.8).abs() < 1e-5, "radius {rmax}");
    }

    #[test]
    fn tube_normals_point_outward_on_outer_wall() {
        let s = Shape::tube(0.5, 1.0, 1.0, 32);
        let n = s.corner_normals(40.0);
        let mut outer = 0;
        for (t, ns) in s.triangles.iter().zip(&n) {
            for (k, &v) in t.iter().enumerate() {
                let p = s.positions[v as usize];
                if (p.truncate().length() - 1.0).abs() < 1e-5 && ns[k].z.abs() < 0.5 {
                    outer += 1;
                    assert!(
                        ns[k].dot(p.truncate().extend(0.0)) > 0.0,
                        "inward normal at {p}"
                    );
                }
            }
        }
        assert!(outer > 0);
    }
}
