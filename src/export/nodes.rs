//! The robot as moving nodes, for the files other tools open (glTF, the Rerun recording): the
//! bodies' parts as meshes, each Kapton beam's pseudo-rigid-body link a mesh of its own at its
//! pivot, and the angles they turn by in a sample.

use crate::geometry::{Body, Part, PartGeometry, RobotMesh, Vertex};
use crate::trace::{Sample, Trace};

/// The animated nodes: name, the parts they carry, and the angle (rad) they turn by in a sample.
pub const NODES: [(&str, &[Part]); 6] = [
    (
        "base",
        &[
            Part::SupportBase,
            Part::MagnetHolder,
            Part::Magnet,
            Part::LowerRod,
        ],
    ),
    ("titanium spring", &[Part::TitaniumSpring]),
    (
        "coil rotor + ring",
        &[Part::Coil, Part::DeadCoil, Part::Arms, Part::Ring],
    ),
    (
        "shaft",
        &[
            Part::LowerTube,
            Part::Shaft,
            Part::KaptonBeams,
            Part::UpperTube,
        ],
    ),
    ("steel spring", &[Part::SteelSpring, Part::SteelGlue]),
    ("wings", &[Part::UpperRod, Part::WingHub, Part::Wings]),
];

/// The angle (rad, about +z) a node of parts `parts` turns by in sample `s`: its body's, or for
/// a spring the mean of its two bodies'.
#[must_use]
pub fn node_angle(parts: &[Part], s: &Sample) -> f64 {
    let body = |b: Body| match b {
        Body::Base => 0.0,
        Body::CoilRotor => s.theta_coil,
        Body::Shaft => s.theta_shaft,
        Body::Wings => s.theta_wing,
    };
    let (b0, b1) = parts[0].bodies();
    0.5 * (body(b0) + body(b1))
}

/// Each node's vertices, named: the [`NODES`] (the shaft's beams up to their pivots), then
/// `beam 0`… — each beam's triangles past its pivot at (1 − γ) of its length, placed relative to
/// the pivot (the link turns about it by the beam's deflection).
#[must_use]
pub fn node_meshes(g: &PartGeometry, mesh: &RobotMesh) -> Vec<(String, Vec<Vertex>)> {
    // The beams' triangles past their pivots move with their links; the rest stay on the shaft.
    let k = &g.beams;
    let n_beams = k.count as usize;
    let pivot_share = (1.0 - k.prbm_gamma) as f32;
    let beam_of = |v: &Vertex| {
        let a = f64::from(v.deform[2]);
        ((a / std::f64::consts::TAU * f64::from(k.count)).round() as usize) % n_beams.max(1)
    };
    let mut shaft_beams = Vec::new();
    let mut links: Vec<Vec<Vertex>> = vec![Vec::new(); n_beams];
    for tri in mesh.part_vertices(Part::KaptonBeams).chunks_exact(3) {
        let s = tri.iter().map(|v| v.deform[3]).sum::<f32>() / 3.0;
        if s > pivot_share {
            let i = beam_of(&tri[0]);
            let p = k.pivot(i as u32).as_vec2();
            links[i].extend(tri.iter().map(|v| Vertex {
                position: [v.position[0] - p.x, v.position[1] - p.y, v.position[2]],
                ..*v
            }));
        } else {
            shaft_beams.extend_from_slice(tri);
        }
    }
    let node_vertices = |parts: &[Part]| -> Vec<Vertex> {
        parts
            .iter()
            .flat_map(|&part| {
                if part == Part::KaptonBeams {
                    shaft_beams.clone()
                } else {
                    mesh.part_vertices(part).to_vec()
                }
            })
            .collect()
    };
    NODES
        .iter()
        .map(|(name, parts)| ((*name).to_string(), node_vertices(parts)))
        .chain(
            links
                .iter()
                .enumerate()
                .map(|(i, v)| (format!("beam {i}"), v.clone())),
        )
        .collect()
}

/// Each beam's deflection (rad) in each of `samples`: the simulated one with the contact
/// ratchet, otherwise the renderer's rule (pressed just clear of the teeth,
/// [`PartGeometry::clear_deflection`]).
#[must_use]
pub fn beam_deflections(g: &PartGeometry, trace: &Trace, samples: &[&Sample]) -> Vec<Vec<f64>> {
    let n_beams = g.beams.count as usize;
    samples
        .iter()
        .map(|s| match trace.beams_at(s.t) {
            Some(b) if b.len() == n_beams => b.iter().map(|x| f64::from(x.deflection)).collect(),
            _ => (0..n_beams)
                .map(|i| {
                    g.clear_deflection(i as u32, s.theta_coil - s.theta_shaft)
                        .unwrap_or(0.0)
                })
                .collect(),
        })
        .collect()
}
