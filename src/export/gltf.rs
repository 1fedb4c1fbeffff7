//! Binary glTF 2.0 (`.glb`) of the robot and its motion, written through `gltf-json`.
//!
//! Long file: one document built in one place — the binary buffer, the meshes, the animation
//! (with the free body's channels) and the scene share the index bookkeeping of one
//! `json::Root`; the window's sampling and the node naming already live in `window.rs` and
//! `nodes.rs`.
//!
//! One node per moving body, named: `base` (static), `titanium spring`, `coil rotor + ring`,
//! `shaft` (with its Kapton beams), `steel spring` and `wings`, each a mesh of the part geometry's
//! parts with one primitive per material (the renderer's colours, metallic and roughness,
//! double-sided). Every node but the base has a rotation animation sampled at the trace's samples
//! in the window, spherically interpolated between them.
//!
//! Springs: their meshes are rigid and their nodes turn by the mean of the angles of the two
//! bodies they join (the twist at mid-length): a spring's ends are off their bodies by half its
//! twist (at most 24° for the steel spring at its 48° limit, a few degrees for the titanium one),
//! which keeps the file plain glTF any viewer plays; the renderer's per-vertex twist is not
//! exported. Each Kapton beam's pseudo-rigid-body link (past its pivot at (1 − γ) of its length)
//! is a child node of the shaft, `beam 0`…, at its pivot, turning by the beam's deflection: the
//! simulated one with the contact ratchet, otherwise the renderer's rule for the joint-limit
//! ratchets (pressed just clear of the teeth, [`PartGeometry::clear_deflection`]).
//!
//! A free body's run (`flight.mode = "free"`) puts those nodes under one more, `free body`,
//! keyed with the base's height (translation) and yaw (rotation) at every sample: the robot rises
//! off glTF's ground plane (y = 0, the table) and turns, its parts turning on it as clamped.
//!
//! Frames: spinwing's world (mm, +z down the spin axis) becomes glTF's (metres, +y up):
//! (x, y, z) → (x, −z, y) · 0.001, so a turn by θ about +z is one by θ about −y.

use std::collections::BTreeMap;

use gltf_json as json;
use json::validation::Checked::Valid;
use json::validation::USize64;

use crate::geometry::{Body, Material, Part, PartGeometry, RobotMesh};
use crate::trace::{FlightSample, Sample, Trace};

pub use super::nodes::{beam_deflections, node_angle, node_meshes, NODES};

/// The unit quaternion (glTF's x, y, z, w) of a turn by `angle` about spinwing's +z, glTF's −y.
/// Computed from the unwrapped angle in f64, so consecutive keys stay close (no sign flips).
#[must_use]
pub fn rotation(angle: f64) -> [f32; 4] {
    let h = 0.5 * angle;
    [0.0, -h.sin() as f32, 0.0, h.cos() as f32]
}

/// Where a point of spinwing's world (mm) lies in glTF's (m).
fn to_gltf(p: [f32; 3]) -> [f32; 3] {
    [p[0] * 1e-3, -p[2] * 1e-3, p[1] * 1e-3]
}

/// A direction of spinwing's world in glTF's.
fn dir_to_gltf(n: [f32; 3]) -> [f32; 3] {
    [n[0], -n[2], n[1]]
}

/// The time window exported and how it is played.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GltfWindow {
    /// Start, ms of simulated time (the animation's time 0).
    pub from_ms: f64,
    /// End, ms.
    pub to_ms: f64,
    /// Slow-motion factor: an animation second is 1/slowmo s of simulated time (100: a 4 ms coil
    /// cycle plays in 0.4 s).
    pub slowmo: f64,
    /// The robot node's scale: 1 is its real size in glTF's metres (a 4 cm robot), 10 ten times
    /// that, for viewers that do not frame a small scene.
    pub scale: f64,
    /// `Some` where the window was cut to a loop ([`super::seamless::choose_loop`]): both ends
    /// are keyed at exactly their times (interpolated between trace samples), so a periodic
    /// motion meets itself when a viewer wraps, and the file's extras record the seam left.
    /// `None`: the keyframes are the trace's samples in the window.
    pub looped: Option<super::seamless::LoopChoice>,
}

/// The most trace samples (keyframes) one export animates (chosen: 2 × 10⁵, 20 s of window at
/// the presets' 10 kHz: a ≈ 50 MB file and ≈ 20 s of work, each sample posing every beam; a
/// 10-minute window would be 1.5 GB, past what glTF viewers load).
pub const MAX_EXPORT_SAMPLES: usize = 200_000;

/// What can go wrong exporting.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum ExportError {
    /// The window holds fewer than two trace samples.
    #[error("the window {from_ms} to {to_ms} ms holds {samples} trace samples (need 2)")]
    EmptyWindow {
        /// Start, ms.
        from_ms: f64,
        /// End, ms.
        to_ms: f64,
        /// Samples inside.
        samples: usize,
    },
    /// The window holds more samples than an export is allowed to animate.
    #[error(
        "the window {from_ms} to {to_ms} ms holds {samples} trace samples, more than the {limit} \
         an export animates (≈ 250 bytes and ≈ 0.1 ms of work each): shorten the window or \
         lower simulation.output_rate_hz (the keyframe rate)"
    )]
    TooManySamples {
        /// Start, ms.
        from_ms: f64,
        /// End, ms.
        to_ms: f64,
        /// Samples inside.
        samples: usize,
        /// [`MAX_EXPORT_SAMPLES`].
        limit: usize,
    },
    /// The JSON chunk could not be serialised.
    #[error("serialising the glTF JSON: {0}")]
    Json(#[from] serde_json::Error),
}

impl crate::InputError for ExportError {
    fn is_input_error(&self) -> bool {
        matches!(self, Self::EmptyWindow { .. } | Self::TooManySamples { .. })
    }
}

/// Accumulates the binary chunk and its accessors.
struct Bin<'a> {
    root: &'a mut json::Root,
    bytes: Vec<u8>,
}

impl Bin<'_> {
    /// Appends `values` (f32, `width` per element) as a buffer view and an accessor.
    fn accessor(
        &mut self,
        values: &[f32],
        type_: json::accessor::Type,
        width: usize,
        bounds: bool,
        vertex: bool,
    ) -> json::Index<json::Accessor> {
        let offset = self.bytes.len();
        for v in values {
            self.bytes.extend_from_slice(&v.to_le_bytes());
        }
        let view = self.root.push(json::buffer::View {
            buffer: json::Index::new(0),
            byte_length: USize64::from(values.len() * 4),
            byte_offset: Some(USize64::from(offset)),
            byte_stride: None,
            name: None,
            target: vertex.then_some(Valid(json::buffer::Target::ArrayBuffer)),
            extensions: Default::default(),
            extras: Default::default(),
        });
        let (min, max) = if bounds {
            let mut lo = vec![f32::INFINITY; width];
            let mut hi = vec![f32::NEG_INFINITY; width];
            for c in values.chunks_exact(width) {
                for k in 0..width {
                    lo[k] = lo[k].min(c[k]);
                    hi[k] = hi[k].max(c[k]);
                }
            }
            (Some(json::Value::from(lo)), Some(json::Value::from(hi)))
        } else {
            (None, None)
        };
        self.root.push(json::Accessor {
            buffer_view: Some(view),
            byte_offset: Some(USize64(0)),
            count: USize64::from(values.len() / width),
            component_type: Valid(json::accessor::GenericComponentType(
                json::accessor::ComponentType::F32,
            )),
            extensions: Default::default(),
            extras: Default::default(),
            type_: Valid(type_),
            min,
            max,
            name: None,
            normalized: false,
            sparse: None,
        })
    }
}

/// Writes the robot of geometry `g` moving as `trace` says over `window` as a binary glTF.
pub fn write_glb(
    g: &PartGeometry,
    trace: &Trace,
    window: &GltfWindow,
) -> Result<Vec<u8>, ExportError> {
    let owned = window_samples(trace, window)?;
    let samples: Vec<&Sample> = owned.iter().collect();
    let mesh = RobotMesh::build(g);
    let span_m = 2.0 * g.wings.tip_radius * 1e-3;
    let mut root = json::Root {
        asset: asset(trace, window, span_m)?,
        ..Default::default()
    };
    let materials = push_materials(&mut root);
    let mut bin = Bin {
        root: &mut root,
        bytes: Vec::new(),
    };
    let k = &g.beams;
    let meshes = push_meshes(&mut bin, &node_meshes(g, &mesh), &materials);
    let deflections = beam_deflections(g, trace, &samples);
    let beam_nodes: Vec<json::Index<json::Node>> = (0..k.count as usize)
        .map(|i| {
            let p = k.pivot(i as u32);
            bin.root.push(json::Node {
                mesh: Some(meshes[NODES.len() + i]),
                name: Some(format!("beam {i}")),
                translation: Some(to_gltf([p.x as f32, p.y as f32, 0.0])),
                rotation: Some(json::scene::UnitQuaternion(rotation(deflections[0][i]))),
                ..Default::default()
            })
        })
        .collect();
    // The free body's place at each keyframe (a flight trace's; `None` clamped).
    let flight: Option<Vec<FlightSample>> = trace
        .flight
        .as_ref()
        .and_then(|_| samples.iter().map(|s| trace.flight_at(s.t)).collect());
    let mut nodes = Vec::new();
    for (j, (name, parts)) in NODES.iter().enumerate() {
        let first = node_angle(parts, samples[0]);
        nodes.push(
            bin.root.push(json::Node {
                mesh: Some(meshes[j]),
                name: Some((*name).to_string()),
                rotation: Some(json::scene::UnitQuaternion(rotation(first))),
                children: (parts.contains(&Part::KaptonBeams) && !beam_nodes.is_empty())
                    .then(|| beam_nodes.clone()),
                ..Default::default()
            }),
        );
    }
    // A free body's nodes ride on one more node that rises and yaws with its base.
    let body = flight.as_ref().map(|f| {
        let node = bin.root.push(json::Node {
            children: Some(nodes.clone()),
            name: Some("free body (flight.mode = free)".to_string()),
            translation: Some(body_translation(&f[0])),
            rotation: Some(json::scene::UnitQuaternion(rotation(
                f[0].yaw_deg.to_radians(),
            ))),
            ..Default::default()
        });
        (node, f.as_slice())
    });
    let (channels, samplers) = push_animation(
        &mut bin,
        &samples,
        window,
        &nodes,
        &beam_nodes,
        &deflections,
        body,
    );
    let top = body.map_or(nodes, |(node, _)| vec![node]);
    let bytes = std::mem::take(&mut bin.bytes);
    root.push(json::Animation {
        extensions: Default::default(),
        extras: Default::default(),
        channels,
        name: Some(format!(
            "{:.3}–{:.3} s at {}× slow motion",
            window.from_ms * 1e-3,
            window.to_ms * 1e-3,
            window.slowmo
        )),
        samplers,
    });
    push_scene(&mut root, top, window, span_m, bytes.len());
    let text = serde_json::to_vec(&root)?;
    Ok(glb(text, bytes))
}

/// The window's samples, bounded: a loop's ends interpolated at exactly their times with the
/// samples strictly between them, else the samples inside the window.
fn window_samples(trace: &Trace, window: &GltfWindow) -> Result<Vec<Sample>, ExportError> {
    let samples: Vec<Sample> = if window.looped.is_some() {
        std::iter::once(trace.at(window.from_ms))
            .chain(
                trace
                    .samples
                    .iter()
                    .filter(|s| s.t > window.from_ms && s.t < window.to_ms)
                    .copied(),
            )
            .chain(std::iter::once(trace.at(window.to_ms)))
            .collect()
    } else {
        trace
            .samples
            .iter()
            .filter(|s| s.t >= window.from_ms && s.t <= window.to_ms)
            .copied()
            .collect()
    };
    if samples.len() > MAX_EXPORT_SAMPLES {
        return Err(ExportError::TooManySamples {
            from_ms: window.from_ms,
            to_ms: window.to_ms,
            samples: samples.len(),
            limit: MAX_EXPORT_SAMPLES,
        });
    }
    if samples.len() < 2 {
        return Err(ExportError::EmptyWindow {
            from_ms: window.from_ms,
            to_ms: window.to_ms,
            samples: samples.len(),
        });
    }
    Ok(samples)
}

/// The asset: the generator and, in its extras (the metadata glTF tools keep), what produced
/// the file — the run's provenance, the window, the units and a loop's seams.
fn asset(trace: &Trace, window: &GltfWindow, span_m: f64) -> Result<json::Asset, ExportError> {
    let mut extras = serde_json::json!({
        "spinwing": {
            "provenance": trace.provenance,
            "window_s": [window.from_ms * 1e-3, window.to_ms * 1e-3],
            "slowmo": window.slowmo,
            "scale": window.scale,
            "units": format!(
                "metres, as glTF's; the robot is {:.3} m across its wing tips{}",
                span_m * window.scale,
                if window.scale == 1.0 { " (its real size)" } else { " (scaled)" }
            ),
        }
    });
    if let (Some(c), Some(o)) = (window.looped, extras["spinwing"].as_object_mut()) {
        o.insert("loop".into(), c.json());
    }
    Ok(json::Asset {
        generator: Some(format!("spinwing {}", env!("CARGO_PKG_VERSION"))),
        extras: Some(serde_json::value::to_raw_value(&extras)?),
        ..Default::default()
    })
}

/// One glTF material per renderer material, with the renderer's PBR values.
fn push_materials(root: &mut json::Root) -> Vec<json::Index<json::Material>> {
    Material::ALL
        .iter()
        .map(|&m| {
            let (color, metallic, roughness) = crate::render::material_pbr(m);
            root.push(json::Material {
                name: Some(m.name().to_string()),
                double_sided: true,
                pbr_metallic_roughness: json::material::PbrMetallicRoughness {
                    base_color_factor: json::material::PbrBaseColorFactor([
                        color[0], color[1], color[2], 1.0,
                    ]),
                    metallic_factor: json::material::StrengthFactor(metallic),
                    roughness_factor: json::material::StrengthFactor(roughness),
                    ..Default::default()
                },
                ..Default::default()
            })
        })
        .collect()
}

/// One mesh per node's vertices, a primitive per material it uses.
fn push_meshes(
    bin: &mut Bin<'_>,
    named: &[(String, Vec<crate::geometry::Vertex>)],
    materials: &[json::Index<json::Material>],
) -> Vec<json::Index<json::Mesh>> {
    let mut meshes = Vec::new();
    for (name, vertices) in named {
        let mut primitives = Vec::new();
        for &m in &Material::ALL {
            let (mut pos, mut nrm) = (Vec::new(), Vec::new());
            for v in vertices {
                if v.material == m as u32 {
                    pos.extend(to_gltf(v.position));
                    nrm.extend(dir_to_gltf(v.normal));
                }
            }
            if pos.is_empty() {
                continue;
            }
            let p = bin.accessor(&pos, json::accessor::Type::Vec3, 3, true, true);
            let n = bin.accessor(&nrm, json::accessor::Type::Vec3, 3, false, true);
            let mut attributes = BTreeMap::new();
            attributes.insert(Valid(json::mesh::Semantic::Positions), p);
            attributes.insert(Valid(json::mesh::Semantic::Normals), n);
            primitives.push(json::mesh::Primitive {
                attributes,
                extensions: Default::default(),
                extras: Default::default(),
                indices: None,
                material: Some(materials[m as usize]),
                mode: Valid(json::mesh::Mode::Triangles),
                targets: None,
            });
        }
        meshes.push(bin.root.push(json::Mesh {
            extensions: Default::default(),
            extras: Default::default(),
            name: Some(name.clone()),
            primitives,
            weights: None,
        }));
    }
    meshes
}

/// Where the free body's node sits at a flight sample: the base raised by its height (glTF's +y).
fn body_translation(f: &FlightSample) -> [f32; 3] {
    to_gltf([0.0, 0.0, -f.height_mm as f32])
}

/// The animation's channels and samplers: one time input shared by every moving node, each
/// node's rotation keyed at every sample (the beams' deflections too), and a free body's node
/// (`body`, with its flight sample at each keyframe) its translation and rotation.
fn push_animation(
    bin: &mut Bin<'_>,
    samples: &[&Sample],
    window: &GltfWindow,
    nodes: &[json::Index<json::Node>],
    beam_nodes: &[json::Index<json::Node>],
    deflections: &[Vec<f64>],
    body: Option<(json::Index<json::Node>, &[FlightSample])>,
) -> (Vec<json::animation::Channel>, Vec<json::animation::Sampler>) {
    let times: Vec<f32> = samples
        .iter()
        .map(|s| ((s.t - window.from_ms) * 1e-3 * window.slowmo) as f32)
        .collect();
    let input = bin.accessor(&times, json::accessor::Type::Scalar, 1, true, false);
    let mut channels = Vec::new();
    let mut samplers = Vec::new();
    let animated = NODES
        .iter()
        .enumerate()
        .filter(|(_, (_, parts))| parts[0].bodies() != (Body::Base, Body::Base))
        .map(|(j, (_, parts))| {
            let keys: Vec<f32> = samples
                .iter()
                .flat_map(|s| rotation(node_angle(parts, s)))
                .collect();
            (nodes[j], keys)
        })
        .chain(beam_nodes.iter().enumerate().map(|(i, &node)| {
            let keys: Vec<f32> = deflections.iter().flat_map(|d| rotation(d[i])).collect();
            (node, keys)
        }))
        .collect::<Vec<_>>();
    let mut keyed: Vec<_> = animated
        .into_iter()
        .map(|(node, keys)| (node, keys, json::animation::Property::Rotation))
        .collect();
    if let Some((node, f)) = body {
        keyed.push((
            node,
            f.iter().flat_map(body_translation).collect(),
            json::animation::Property::Translation,
        ));
        keyed.push((
            node,
            f.iter()
                .flat_map(|f| rotation(f.yaw_deg.to_radians()))
                .collect(),
            json::animation::Property::Rotation,
        ));
    }
    for (node, keys, path) in keyed {
        let (type_, width) = match path {
            json::animation::Property::Translation => (json::accessor::Type::Vec3, 3),
            _ => (json::accessor::Type::Vec4, 4),
        };
        let output = bin.accessor(&keys, type_, width, false, false);
        channels.push(json::animation::Channel {
            sampler: json::Index::new(samplers.len() as u32),
            target: json::animation::Target {
                extensions: Default::default(),
                extras: Default::default(),
                node,
                path: Valid(path),
            },
            extensions: Default::default(),
            extras: Default::default(),
        });
        samplers.push(json::animation::Sampler {
            extensions: Default::default(),
            extras: Default::default(),
            input,
            interpolation: Valid(json::animation::Interpolation::Linear),
            output,
        });
    }
    (channels, samplers)
}

/// The robot's node (its size in the name, so a viewer's outliner says why the scene looks
/// empty), the scene and the one buffer of `byte_length` bytes.
fn push_scene(
    root: &mut json::Root,
    nodes: Vec<json::Index<json::Node>>,
    window: &GltfWindow,
    span_m: f64,
    byte_length: usize,
) {
    let size_cm = span_m * window.scale * 100.0;
    let scale = window.scale as f32;
    let robot = root.push(json::Node {
        children: Some(nodes),
        name: Some(format!(
            "spinwing robot, {size_cm:.1} cm across (glTF units are metres)"
        )),
        scale: (window.scale != 1.0).then_some([scale, scale, scale]),
        ..Default::default()
    });
    let scene = root.push(json::Scene {
        extensions: Default::default(),
        extras: Default::default(),
        name: Some("spinwing".to_string()),
        nodes: vec![robot],
    });
    root.scene = Some(scene);
    root.push(json::Buffer {
        byte_length: USize64::from(byte_length),
        name: None,
        uri: None,
        extensions: Default::default(),
        extras: Default::default(),
    });
}

/// Frames a JSON chunk and a binary chunk as a GLB container (glTF 2.0 §4.4: a 12-byte
/// header, then each chunk's length and type, padded to 4 bytes: JSON with spaces, BIN with 0).
fn glb(mut text: Vec<u8>, mut bin: Vec<u8>) -> Vec<u8> {
    while !text.len().is_multiple_of(4) {
        text.push(b' ');
    }
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    let total = 12 + 8 + text.len() + 8 + bin.len();
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(text.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&text);
    out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&bin);
    out
}
