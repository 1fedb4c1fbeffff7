//! The off-screen wgpu renderer: one pipeline and one vertex buffer built once, per-frame uniform
//! updates, 4× MSAA with depth, and double-buffered readback into `image::RgbaImage`.

use std::sync::mpsc;

use glam::{Vec3, Vec4};
use image::RgbaImage;

use super::camera::{explode_offset, View};
use super::overlay::{self, Timeline};
use super::shaders;
use crate::geometry::{Body, Material, Part, PartGeometry, RobotMesh};
use crate::robot::Robot;
use crate::trace::Sample;

/// Which graphics API to render with.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Backend {
    /// `WGPU_BACKEND` if set, else every available one; a GPU is preferred over a CPU driver.
    Auto,
    /// Vulkan (on a machine without a GPU: Mesa's lavapipe).
    Vulkan,
    /// OpenGL / GLES (on a machine without a GPU: Mesa's llvmpipe).
    Gl,
    /// Metal (Apple only).
    Metal,
    /// Direct3D 12 (Windows only).
    Dx12,
}

impl std::str::FromStr for Backend {
    type Err = RenderError;

    fn from_str(s: &str) -> Result<Self, Self::Err> {
        match s.to_ascii_lowercase().as_str() {
            "auto" => Ok(Self::Auto),
            "vulkan" | "vk" => Ok(Self::Vulkan),
            "gl" | "gles" | "opengl" => Ok(Self::Gl),
            "metal" => Ok(Self::Metal),
            "dx12" | "d3d12" => Ok(Self::Dx12),
            other => Err(RenderError::UnknownBackend(other.to_string())),
        }
    }
}

/// The apt command that installs Mesa's CPU drivers.
pub const APT_HINT: &str =
    "apt-get install -y libvulkan1 mesa-vulkan-drivers libegl1 libegl-mesa0 libgl1-mesa-dri";

/// Why rendering failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RenderError {
    /// No graphics adapter for the requested backend.
    #[error(
        "no graphics adapter for backend `{backend}` ({detail}); on a machine without a GPU, \
         install Mesa's CPU drivers: {APT_HINT}"
    )]
    NoAdapter {
        /// The backend asked for.
        backend: String,
        /// What was found instead.
        detail: String,
    },
    /// A backend name that does not exist.
    #[error("unknown backend `{0}`: expected auto, vulkan, gl, metal or dx12")]
    UnknownBackend(String),
    /// An image size out of range.
    #[error("image size {width}×{height} is out of range: each side must be 1 to {max} pixels")]
    BadSize {
        /// Requested width.
        width: u32,
        /// Requested height.
        height: u32,
        /// The adapter's limit.
        max: u32,
    },
    /// The device could not be created or was lost.
    #[error("graphics device error: {0}")]
    Device(String),
    /// Reading the image back failed.
    #[error("reading the frame back failed: {0}")]
    Readback(String),
    /// The frame consumer of [`Renderer::render_stream`] failed.
    #[error("frame consumer failed: {0}")]
    Sink(Box<dyn std::error::Error + Send + Sync>),
}

impl crate::InputError for RenderError {
    /// The user's input caused this when there is no adapter for the asked backend, the backend
    /// is unknown, or the size is out of range.
    fn is_input_error(&self) -> bool {
        matches!(
            self,
            Self::NoAdapter { .. } | Self::UnknownBackend(_) | Self::BadSize { .. }
        )
    }
}

/// What the renderer is asked for once.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct RenderOptions {
    /// Image width, pixels (any value: rows are unpadded on readback).
    pub width: u32,
    /// Image height, pixels.
    pub height: u32,
    /// Graphics API.
    pub backend: Backend,
}

impl Default for RenderOptions {
    fn default() -> Self {
        Self {
            width: 1280,
            height: 720,
            backend: Backend::Auto,
        }
    }
}

/// Debug overlays of one frame.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Overlay {
    /// Tint the ring and Kapton beams green when the ratchet is engaged, red when free.
    pub engagement: bool,
    /// Colour the steel spring by θ_con (blue relaxed → red at its rotation limit).
    pub spring: bool,
    /// Print t, f_wing, θ_coil, θ_con and the mode in the top-left corner.
    pub hud: bool,
    /// A strip of the engaged channel with a cursor along the bottom.
    pub timeline: Option<Timeline>,
    /// A caption in the top-right corner (e.g. a snapshot's label).
    pub caption: Option<String>,
}

impl Overlay {
    /// Every overlay on (no timeline, no caption).
    #[must_use]
    pub fn all() -> Self {
        Self {
            engagement: true,
            spring: true,
            hud: true,
            timeline: None,
            caption: None,
        }
    }
}

/// One frame to draw: the robot's state, the view and the overlays.
#[derive(Debug, Clone, PartialEq)]
pub struct Frame {
    /// The state (angles and channels) to draw.
    pub sample: Sample,
    /// From where, with what hidden or exploded.
    pub view: View,
    /// Debug overlays.
    pub overlay: Overlay,
}

/// The tint of an engaged ratchet (linear RGB) — tests look for it.
pub const ENGAGED_TINT: [f32; 3] = [0.02, 0.80, 0.08];
/// The tint of a free ratchet (linear RGB).
pub const FREE_TINT: [f32; 3] = [0.85, 0.10, 0.03];

const SAMPLES: u32 = 4;
const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// The scene uniform block; layout matches `Globals` in `shaders/scene.wgsl`.
#[repr(C)]
#[derive(Debug, Clone, Copy, bytemuck::Pod, bytemuck::Zeroable)]
struct Globals {
    clip_from_world: [[f32; 4]; 4],
    eye: [f32; 4],
    angles: [f32; 4],
    ratchet: [f32; 4],
    beam: [f32; 4],
    key_light: [f32; 4],
    fill_light: [f32; 4],
    rim_light: [f32; 4],
    sky: [f32; 4],
    ground: [f32; 4],
    materials: [[f32; 4]; 2 * Material::COUNT],
    parts: [[f32; 4]; 2 * MAX_PARTS],
}

/// Size of the shader's part table (≥ [`Part::COUNT`]).
const MAX_PARTS: usize = 24;
const _: () = assert!(Part::COUNT <= MAX_PARTS);

/// The linear base colour, metallic and roughness of each material.
fn material_table() -> [[f32; 4]; 2 * Material::COUNT] {
    let mut t = [[0.0; 4]; 2 * Material::COUNT];
    let mut set = |m: Material, color: [f32; 3], metallic: f32, roughness: f32| {
        t[2 * m as usize] = [color[0], color[1], color[2], 1.0];
        t[2 * m as usize + 1] = [metallic, roughness, 0.0, 0.0];
    };
    set(Material::Aluminium, [0.74, 0.75, 0.77], 1.0, 0.5);
    set(Material::Copper, [0.93, 0.50, 0.28], 1.0, 0.35);
    set(Material::Titanium, [0.50, 0.47, 0.43], 1.0, 0.45);
    set(Material::Steel, [0.62, 0.64, 0.67], 1.0, 0.28);
    set(Material::Kapton, [0.80, 0.38, 0.03], 0.0, 0.30);
    set(Material::NickelNdFeB, [0.72, 0.72, 0.70], 1.0, 0.22);
    set(Material::CarbonFibre, [0.035, 0.035, 0.04], 0.0, 0.35);
    set(Material::Glue, [0.95, 0.92, 0.70], 0.0, 0.55);
    t
}

/// GPU targets of one image size.
struct Targets {
    width: u32,
    height: u32,
    padded_bytes_per_row: u32,
    msaa_view: wgpu::TextureView,
    resolve: wgpu::Texture,
    resolve_view: wgpu::TextureView,
    depth_view: wgpu::TextureView,
    readback: [wgpu::Buffer; 2],
}

/// The vertical background gradient, composited on the CPU under the robot's alpha.
///
/// A full-screen background pass costs lavapipe about as much as the whole robot at 4× MSAA
/// (every sample of every pixel is written and depth-tested); blending on the CPU after readback
/// costs a few milliseconds and leaves anti-aliased edges intact (the resolve averages the
/// robot's colour with transparent samples, i.e. premultiplied alpha).
struct Background {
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

    fn new(height: u32) -> Self {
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

    /// Puts the gradient under every pixel whose alpha is below 1 (rows of `width` RGBA pixels).
    fn composite(&self, pixels: &mut [u8], width: usize) {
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
fn srgb_byte(c: f32) -> u8 {
    let c = c.clamp(0.0, 1.0);
    let s = if c <= 0.003_130_8 {
        12.92 * c
    } else {
        1.055 * c.powf(1.0 / 2.4) - 0.055
    };
    (s * 255.0).round() as u8
}

/// A frame submitted and not yet read back.
struct Pending {
    index: usize,
    slot: usize,
    submission: wgpu::SubmissionIndex,
    mapped: mpsc::Receiver<Result<(), wgpu::BufferAsyncError>>,
    frame: Frame,
}

/// A frame's pixels read back (rows unpadded), waiting for the CPU overlays.
struct Readback {
    index: usize,
    pixels: Vec<u8>,
    frame: Frame,
}

/// The off-screen renderer of one robot at one image size.
pub struct Renderer {
    device: wgpu::Device,
    queue: wgpu::Queue,
    info: wgpu::AdapterInfo,
    samples: u32,
    scene_pipeline: wgpu::RenderPipeline,
    globals: wgpu::Buffer,
    scene_bind: wgpu::BindGroup,
    background: Background,
    vertices: wgpu::Buffer,
    vertex_count: u32,
    targets: Targets,
    mesh: RobotMesh,
    geometry: std::sync::Arc<PartGeometry>,
    max_steel_deg: f32,
    errors: DeviceErrors,
}

/// The first device error reported by wgpu, if any.
type DeviceErrors = std::sync::Arc<std::sync::Mutex<Option<String>>>;

/// Turns a recorded device error into a [`RenderError::Device`].
fn check_errors(errors: &DeviceErrors) -> Result<(), RenderError> {
    let first = errors
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
        .take();
    match first {
        Some(e) => Err(RenderError::Device(e)),
        None => Ok(()),
    }
}

impl std::fmt::Debug for Renderer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Renderer")
            .field("adapter", &self.info.name)
            .field("backend", &self.info.backend)
            .field("width", &self.targets.width)
            .field("height", &self.targets.height)
            .field("triangles", &(self.vertex_count / 3))
            .finish()
    }
}

/// Ranks adapters: a GPU before a CPU driver; Vulkan before GL at equal rank.
fn adapter_rank(info: &wgpu::AdapterInfo) -> (u8, u8) {
    let kind = match info.device_type {
        wgpu::DeviceType::DiscreteGpu => 0,
        wgpu::DeviceType::IntegratedGpu => 1,
        wgpu::DeviceType::VirtualGpu => 2,
        wgpu::DeviceType::Cpu => 3,
        wgpu::DeviceType::Other => 4,
    };
    let api = match info.backend {
        wgpu::Backend::Vulkan | wgpu::Backend::Metal | wgpu::Backend::Dx12 => 0,
        _ => 1,
    };
    (kind, api)
}

/// Picks the best adapter for `backend`.
fn pick_adapter(backend: Backend) -> Result<wgpu::Adapter, RenderError> {
    let from_env = wgpu::InstanceDescriptor::new_without_display_handle_from_env().backends;
    let backends = match backend {
        Backend::Auto => from_env,
        Backend::Vulkan => wgpu::Backends::VULKAN,
        Backend::Gl => wgpu::Backends::GL,
        Backend::Metal => wgpu::Backends::METAL,
        Backend::Dx12 => wgpu::Backends::DX12,
    };
    let enumerate = |b: wgpu::Backends| {
        let mut desc = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
        desc.backends = b;
        let instance = wgpu::Instance::new(desc);
        pollster::block_on(instance.enumerate_adapters(b))
    };
    // Vulkan alone first: bringing up GL (EGL) is slower and noisy on headless machines, so it
    // is only tried when Vulkan has nothing to offer.
    let mut adapters = Vec::new();
    if backends.contains(wgpu::Backends::VULKAN) {
        adapters = enumerate(wgpu::Backends::VULKAN);
    }
    if adapters.is_empty() {
        adapters = enumerate(backends);
    }
    adapters.sort_by_key(|a| adapter_rank(&a.get_info()));
    let name = format!("{backend:?}").to_lowercase();
    adapters
        .into_iter()
        .next()
        .ok_or_else(|| RenderError::NoAdapter {
            backend: name,
            detail: format!("none found among backends {backends:?}"),
        })
}

impl Renderer {
    /// Creates the device, uploads the robot's meshes and builds the pipelines, once.
    pub fn new(robot: &Robot, opts: &RenderOptions) -> Result<Self, RenderError> {
        let adapter = pick_adapter(opts.backend)?;
        let info = adapter.get_info();
        let limits = adapter.limits();
        let max = limits.max_texture_dimension_2d.min(8192);
        if opts.width == 0 || opts.height == 0 || opts.width > max || opts.height > max {
            return Err(RenderError::BadSize {
                width: opts.width,
                height: opts.height,
                max,
            });
        }
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("spinwing"),
            required_features: wgpu::Features::empty(),
            required_limits: limits,
            ..Default::default()
        }))
        .map_err(|e| RenderError::Device(e.to_string()))?;
        // wgpu's default handler panics on a device error (e.g. out of memory for a huge image);
        // record the first one instead and report it as a RenderError.
        let errors: DeviceErrors = Default::default();
        let sink = errors.clone();
        device.on_uncaptured_error(std::sync::Arc::new(move |e: wgpu::Error| {
            let mut first = sink
                .lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner);
            if first.is_none() {
                *first = Some(e.to_string());
            }
        }));
        let flags = adapter.get_texture_format_features(COLOR_FORMAT).flags;
        let depth_flags = adapter.get_texture_format_features(DEPTH_FORMAT).flags;
        let samples = if flags.sample_count_supported(SAMPLES)
            && depth_flags.sample_count_supported(SAMPLES)
        {
            SAMPLES
        } else {
            1
        };

        let mesh = RobotMesh::build(&robot.geometry);
        use wgpu::util::DeviceExt;
        let vertices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("robot vertices"),
            contents: bytemuck::cast_slice(&mesh.vertices),
            usage: wgpu::BufferUsages::VERTEX,
        });
        let globals = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("globals"),
            size: std::mem::size_of::<Globals>() as u64,
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let layout_entry = |visibility| wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        };
        let scene_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("scene"),
            entries: &[layout_entry(wgpu::ShaderStages::VERTEX_FRAGMENT)],
        });
        let scene_bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("scene"),
            layout: &scene_layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: globals.as_entire_binding(),
            }],
        });
        let scene_module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("scene.wgsl"),
            source: wgpu::ShaderSource::Wgsl(shaders::SCENE.into()),
        });
        let multisample = wgpu::MultisampleState {
            count: samples,
            mask: !0,
            alpha_to_coverage_enabled: false,
        };
        let color_target = [Some(wgpu::ColorTargetState {
            format: COLOR_FORMAT,
            blend: None,
            write_mask: wgpu::ColorWrites::ALL,
        })];
        let attributes = wgpu::vertex_attr_array![
            0 => Float32x3, 1 => Float32x3, 2 => Uint32, 3 => Uint32, 4 => Float32x4
        ];
        let scene_pl = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("scene"),
            bind_group_layouts: &[Some(&scene_layout)],
            immediate_size: 0,
        });
        let scene_pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("scene"),
            layout: Some(&scene_pl),
            vertex: wgpu::VertexState {
                module: &scene_module,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &[Some(wgpu::VertexBufferLayout {
                    array_stride: std::mem::size_of::<crate::geometry::Vertex>() as u64,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &attributes,
                })],
            },
            primitive: wgpu::PrimitiveState {
                topology: wgpu::PrimitiveTopology::TriangleList,
                cull_mode: None,
                ..Default::default()
            },
            depth_stencil: Some(wgpu::DepthStencilState {
                format: DEPTH_FORMAT,
                depth_write_enabled: Some(true),
                depth_compare: Some(wgpu::CompareFunction::Less),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample,
            fragment: Some(wgpu::FragmentState {
                module: &scene_module,
                entry_point: Some("fs_main"),
                compilation_options: Default::default(),
                targets: &color_target,
            }),
            multiview_mask: None,
            cache: None,
        });
        let targets = Self::make_targets(&device, opts.width, opts.height, samples);
        check_errors(&errors)?;
        Ok(Self {
            device,
            queue,
            info,
            samples,
            scene_pipeline,
            globals,
            scene_bind,
            background: Background::new(opts.height),
            vertex_count: mesh.vertices.len() as u32,
            vertices,
            targets,
            mesh,
            geometry: robot.geometry.clone(),
            max_steel_deg: robot.file.steel_spring.max_rotation_deg as f32,
            errors,
        })
    }

    fn make_targets(device: &wgpu::Device, width: u32, height: u32, samples: u32) -> Targets {
        let size = wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        };
        let texture = |label, format, sample_count, usage| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size,
                mip_level_count: 1,
                sample_count,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let msaa = texture(
            "msaa colour",
            COLOR_FORMAT,
            samples,
            wgpu::TextureUsages::RENDER_ATTACHMENT,
        );
        let resolve = texture(
            "resolved colour",
            COLOR_FORMAT,
            1,
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        );
        let depth = texture(
            "depth",
            DEPTH_FORMAT,
            samples,
            wgpu::TextureUsages::RENDER_ATTACHMENT,
        );
        // Rows of a texture → buffer copy are padded to 256 bytes.
        let align = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
        let padded_bytes_per_row = (width * 4).div_ceil(align) * align;
        let readback = std::array::from_fn(|i| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(if i == 0 { "readback 0" } else { "readback 1" }),
                size: u64::from(padded_bytes_per_row) * u64::from(height),
                usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
                mapped_at_creation: false,
            })
        });
        Targets {
            width,
            height,
            padded_bytes_per_row,
            msaa_view: msaa.create_view(&Default::default()),
            resolve_view: resolve.create_view(&Default::default()),
            resolve,
            depth_view: depth.create_view(&Default::default()),
            readback,
        }
    }

    /// The adapter in use, e.g. "llvmpipe (LLVM 19.1.7, 256 bits) (Vulkan)".
    #[must_use]
    pub fn adapter_name(&self) -> String {
        format!("{} ({:?})", self.info.name, self.info.backend)
    }

    /// MSAA samples per pixel (4, or 1 where the adapter cannot multisample).
    #[must_use]
    pub fn msaa_samples(&self) -> u32 {
        self.samples
    }

    /// The robot's meshes as uploaded.
    #[must_use]
    pub fn mesh(&self) -> &RobotMesh {
        &self.mesh
    }

    /// The part geometry the meshes were built from (cameras aim by it).
    #[must_use]
    pub fn geometry(&self) -> &PartGeometry {
        &self.geometry
    }

    /// Image size, pixels.
    #[must_use]
    pub fn size(&self) -> (u32, u32) {
        (self.targets.width, self.targets.height)
    }

    /// Angles of the four bodies for a sample: base, coil rotor, shaft, wings.
    ///
    /// The wings' unwrapped angle grows by ~300 rad/s (1.8e5 rad after a 600 s run, where an
    /// f32 holds only 0.016 rad), so it is reduced modulo 2π in f64 before the cast, and the
    /// shaft keeps its offset θ_con from the wings (reducing both separately could put a whole
    /// turn into the steel spring's twist).
    fn body_angles(s: &Sample) -> [f32; 4] {
        use std::f64::consts::{PI, TAU};
        let wings = s.theta_wing.rem_euclid(TAU);
        let shaft = wings + (s.theta_shaft - s.theta_wing);
        let coil = s.theta_coil.rem_euclid(TAU);
        let coil = if coil > PI { coil - TAU } else { coil };
        [0.0, coil as f32, shaft as f32, wings as f32]
    }

    fn globals_for(&self, frame: &Frame) -> Globals {
        let t = &self.targets;
        let cam = &frame.view.camera;
        let aspect = t.width as f32 / t.height as f32;
        let (right, up, back) = cam.basis();
        let light = |d: Vec3, w: f32| d.normalize().extend(w).to_array();
        let p = &self.geometry.ring.profile;
        let k = &self.geometry.beams;
        let mut parts = [[0.0; 4]; 2 * MAX_PARTS];
        let s = &frame.sample;
        let engaged = s.engaged > 0.5;
        for part in Part::ALL {
            let (b0, b1) = part.bodies();
            let mut tint = [0.0; 4];
            let o = &frame.overlay;
            if o.engagement && matches!(part, Part::Ring | Part::KaptonBeams) {
                let c = if engaged { ENGAGED_TINT } else { FREE_TINT };
                // The beams keep some amber so they stand out against the ring.
                let a = if part == Part::Ring { 0.85 } else { 0.45 };
                tint = [c[0], c[1], c[2], a];
            }
            if o.spring && part == Part::SteelSpring {
                let share = (s.theta_con.to_degrees() as f32 / self.max_steel_deg.max(1e-3)).abs();
                let c = overlay::deflection_color(share);
                tint = [c[0], c[1], c[2], 0.9];
            }
            let offset = if frame.view.explode {
                -explode_offset(part)
            } else {
                0.0
            };
            let visible = if frame.view.hidden.contains(&part) {
                0.0
            } else {
                1.0
            };
            parts[2 * part as usize] = tint;
            parts[2 * part as usize + 1] = [body_index(b0), body_index(b1), offset, visible];
        }
        Globals {
            clip_from_world: cam.clip_from_world(aspect).to_cols_array_2d(),
            eye: cam.eye.extend(1.0).to_array(),
            angles: Self::body_angles(s),
            ratchet: [
                p.r_hill as f32,
                p.r_valley as f32,
                p.teeth as f32,
                p.steep as f32,
            ],
            beam: [
                k.root_radius as f32,
                k.length as f32,
                k.lean as f32,
                k.clearance as f32,
            ],
            key_light: light(-0.55 * right + 0.75 * up + 0.6 * back, 2.2),
            fill_light: light(0.85 * right + 0.05 * up + 0.5 * back, 0.9),
            rim_light: light(0.2 * right + 0.6 * up - 0.9 * back, 1.6),
            sky: Vec4::new(0.55, 0.60, 0.70, 1.0).to_array(),
            ground: Vec4::new(0.22, 0.21, 0.20, 1.0).to_array(),
            materials: material_table(),
            parts,
        }
    }

    /// Writes the frame's uniforms, records the passes and the copy into readback slot `slot`,
    /// submits, and asks for the slot to be mapped.
    fn submit(&self, index: usize, slot: usize, frame: Frame) -> Pending {
        let g = self.globals_for(&frame);
        self.queue
            .write_buffer(&self.globals, 0, bytemuck::bytes_of(&g));
        let t = &self.targets;
        let mut enc = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("frame"),
            });
        {
            let (view, resolve_target) = if self.samples > 1 {
                (&t.msaa_view, Some(&t.resolve_view))
            } else {
                (&t.resolve_view, None)
            };
            let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("robot"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view,
                    depth_slice: None,
                    resolve_target,
                    ops: wgpu::Operations {
                        // Transparent: the background is composited on the CPU, where the
                        // robot's (MSAA-resolved) alpha is below 1.
                        load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                        // Discarding the multisampled colour (only the resolve is read) measured
                        // no faster on lavapipe (11–13 vs 11–14 fps), so it is simply stored.
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &t.depth_view,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Discard,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_pipeline(&self.scene_pipeline);
            pass.set_bind_group(0, &self.scene_bind, &[]);
            pass.set_vertex_buffer(0, self.vertices.slice(..));
            pass.draw(0..self.vertex_count, 0..1);
        }
        enc.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &t.resolve,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &t.readback[slot],
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(t.padded_bytes_per_row),
                    rows_per_image: Some(t.height),
                },
            },
            wgpu::Extent3d {
                width: t.width,
                height: t.height,
                depth_or_array_layers: 1,
            },
        );
        let submission = self.queue.submit([enc.finish()]);
        let (tx, rx) = mpsc::channel();
        t.readback[slot]
            .slice(..)
            .map_async(wgpu::MapMode::Read, move |r| {
                let _ = tx.send(r);
            });
        Pending {
            index,
            slot,
            submission,
            mapped: rx,
            frame,
        }
    }

    /// Waits for a submitted frame and copies its rows, unpadded, out of the readback buffer
    /// (which is unmapped again, free for the frame after next).
    fn read_back(&self, p: Pending) -> Result<Readback, RenderError> {
        self.device
            .poll(wgpu::PollType::Wait {
                submission_index: Some(p.submission),
                timeout: None,
            })
            .map_err(|e| RenderError::Device(e.to_string()))?;
        check_errors(&self.errors)?;
        p.mapped
            .recv()
            .map_err(|e| RenderError::Readback(e.to_string()))?
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        let t = &self.targets;
        let buf = &t.readback[p.slot];
        let row = (t.width * 4) as usize;
        let mut pixels = Vec::with_capacity(row * t.height as usize);
        {
            let data = buf
                .slice(..)
                .get_mapped_range()
                .map_err(|e| RenderError::Readback(e.to_string()))?;
            for y in 0..t.height as usize {
                let start = y * t.padded_bytes_per_row as usize;
                pixels.extend_from_slice(&data[start..start + row]);
            }
        }
        buf.unmap();
        Ok(Readback {
            index: p.index,
            pixels,
            frame: p.frame,
        })
    }

    /// Puts the background under the robot and draws the 2-D overlays (CPU only).
    fn post_process(&self, r: Readback) -> Result<RgbaImage, RenderError> {
        let t = &self.targets;
        let mut pixels = r.pixels;
        self.background.composite(&mut pixels, t.width as usize);
        let mut img = RgbaImage::from_raw(t.width, t.height, pixels)
            .ok_or_else(|| RenderError::Readback("image buffer size mismatch".into()))?;
        self.draw_2d(&mut img, &r.frame);
        Ok(img)
    }

    /// Draws labels, HUD, caption and timeline.
    fn draw_2d(&self, img: &mut RgbaImage, frame: &Frame) {
        let (w, h) = (img.width() as f32, img.height() as f32);
        let px = (h / 36.0).clamp(9.0, 22.0);
        if frame.view.labels {
            let items = self.label_anchors(frame);
            overlay::draw_labels(img, &items, px * 0.9);
        }
        if frame.view.spin_arrow {
            self.draw_spin_arrow(img, frame, px);
        }
        if frame.overlay.hud {
            overlay::text_panel(
                img,
                px * 0.5,
                px * 0.5,
                px,
                &overlay::hud_lines(&frame.sample),
            );
        }
        if let Some(c) = &frame.overlay.caption {
            let cw = overlay::text_width(c, px) + px;
            overlay::text_panel(
                img,
                w - cw - px * 0.5,
                px * 0.5,
                px,
                std::slice::from_ref(c),
            );
        }
        if let Some(tl) = &frame.overlay.timeline {
            tl.draw(img, (h * 0.12).clamp(24.0, 90.0) as u32);
        }
    }

    /// Draws an arc with an arrowhead at 0.6 R, from just ahead of the first wing
    /// towards +θ: on screen it turns the way the wings do.
    fn draw_spin_arrow(&self, img: &mut RgbaImage, frame: &Frame, px: f32) {
        let t = &self.targets;
        let (w, h) = (t.width as f32, t.height as f32);
        let clip_from_world = frame.view.camera.clip_from_world(w / h);
        let wing_center = self.geometry.wings.center as f32;
        let r = self.geometry.wings.tip_radius as f32 * 0.6;
        let a0 = Self::body_angles(&frame.sample)[3] + 0.35;
        let project = |a: f32| {
            let p = Vec3::new(r * a.cos(), r * a.sin(), -wing_center);
            let c = clip_from_world * p.extend(1.0);
            ((c.x / c.w * 0.5 + 0.5) * w, (0.5 - c.y / c.w * 0.5) * h)
        };
        let color = [255, 214, 60, 255];
        let n = 48;
        let pts: Vec<(f32, f32)> = (0..=n)
            .map(|i| project(a0 + 1.6 * i as f32 / n as f32))
            .collect();
        for pair in pts.windows(2) {
            for d in [-1.0, 0.0, 1.0] {
                overlay::draw_line(
                    img,
                    (pair[0].0 + d, pair[0].1),
                    (pair[1].0 + d, pair[1].1),
                    color,
                );
                overlay::draw_line(
                    img,
                    (pair[0].0, pair[0].1 + d),
                    (pair[1].0, pair[1].1 + d),
                    color,
                );
            }
        }
        // Arrowhead: two strokes back from the tip, either side of the path.
        let (tip, back) = (pts[n], pts[n - 4]);
        let (dx, dy) = (tip.0 - back.0, tip.1 - back.1);
        let len = (dx * dx + dy * dy).sqrt().max(1e-3);
        let (ux, uy) = (dx / len, dy / len);
        let s = px * 1.2;
        for side in [-1.0f32, 1.0] {
            let end = (
                tip.0 - s * ux + side * 0.6 * s * uy,
                tip.1 - s * uy - side * 0.6 * s * ux,
            );
            for d in [-1.0, 0.0, 1.0] {
                overlay::draw_line(img, (tip.0 + d, tip.1), (end.0 + d, end.1), color);
            }
        }
        let mid = pts[n / 2];
        // Beside the middle of the arc, on its outer side (away from the hub).
        let hub = project_center(&clip_from_world, wing_center, w, h);
        let (ox, oy) = (mid.0 - hub.0, mid.1 - hub.1);
        let on = (ox * ox + oy * oy).sqrt().max(1e-3);
        let (lx, ly) = (mid.0 + ox / on * px * 1.2, mid.1 + oy / on * px * 1.2);
        overlay::draw_text(img, lx - px, ly - px * 0.5, px, color, "ω_wing");
    }

    /// For each visible part with a label, the rightmost on-screen point of the part, in pixels.
    fn label_anchors(&self, frame: &Frame) -> Vec<(String, (f32, f32))> {
        let t = &self.targets;
        let (w, h) = (t.width as f32, t.height as f32);
        let clip_from_world = frame.view.camera.clip_from_world(w / h);
        let angles = Self::body_angles(&frame.sample);
        let mut out = Vec::new();
        let mut seen = std::collections::HashSet::new();
        for part in Part::ALL {
            if frame.view.hidden.contains(&part) {
                continue;
            }
            let label = &self.mesh.labels[part as usize];
            // One label per distinct name unless the parts are apart (e.g. the two Kapton tubes).
            if !seen.insert(label.clone()) && !frame.view.explode {
                continue;
            }
            let (b0, _) = part.bodies();
            let a = angles[b0 as usize];
            let (sa, ca) = a.sin_cos();
            let dz = if frame.view.explode {
                -explode_offset(part)
            } else {
                0.0
            };
            let mut best: Option<(f32, f32)> = None;
            for v in self.mesh.part_vertices(part) {
                let p = v.position;
                let world = Vec3::new(ca * p[0] - sa * p[1], sa * p[0] + ca * p[1], p[2] + dz);
                let c = clip_from_world * world.extend(1.0);
                if c.w <= 0.0 {
                    continue;
                }
                let x = (c.x / c.w * 0.5 + 0.5) * w;
                let y = (0.5 - c.y / c.w * 0.5) * h;
                if x < 0.0 || y < 0.0 || x >= w * 0.66 || y >= h {
                    continue;
                }
                if best.is_none_or(|b| x > b.0) {
                    best = Some((x, y));
                }
            }
            if let Some(b) = best {
                out.push((label.clone(), b));
            }
        }
        out
    }

    /// Renders one frame and reads it back.
    pub fn render(&mut self, frame: &Frame) -> Result<RgbaImage, RenderError> {
        let p = self.submit(0, 0, frame.clone());
        let r = self.read_back(p)?;
        self.post_process(r)
    }

    /// Renders a sequence of frames, handing each image to `sink(index, image)` in order.
    ///
    /// Three stages overlap: the driver renders frame i+1 (on lavapipe the submit itself does
    /// the rendering) while a post-processing thread composites the background and draws the
    /// overlays of frame i, and `sink` consumes earlier frames (send the image to a worker
    /// thread in `sink` to overlap encoding too). Readback is double-buffered. Nothing is
    /// re-created per frame; only the uniform block is written.
    pub fn render_stream<I, F>(&mut self, frames: I, mut sink: F) -> Result<(), RenderError>
    where
        I: IntoIterator<Item = Frame>,
        F: FnMut(usize, RgbaImage) -> Result<(), Box<dyn std::error::Error + Send + Sync>>,
    {
        let this: &Self = self;
        std::thread::scope(|scope| {
            let (raw_tx, raw_rx) = mpsc::channel::<Readback>();
            let (img_tx, img_rx) = mpsc::channel::<(usize, Result<RgbaImage, RenderError>)>();
            scope.spawn(move || {
                for r in raw_rx {
                    let index = r.index;
                    if img_tx.send((index, this.post_process(r))).is_err() {
                        break;
                    }
                }
            });
            // On any error `raw_tx` is dropped with this call, so the thread ends and the scope
            // joins it.
            this.stream_frames(frames, &mut sink, raw_tx, &img_rx)
        })
    }

    /// The submitting side of [`Renderer::render_stream`].
    fn stream_frames<I, F>(
        &self,
        frames: I,
        sink: &mut F,
        raw_tx: mpsc::Sender<Readback>,
        img_rx: &mpsc::Receiver<(usize, Result<RgbaImage, RenderError>)>,
    ) -> Result<(), RenderError>
    where
        I: IntoIterator<Item = Frame>,
        F: FnMut(usize, RgbaImage) -> Result<(), Box<dyn std::error::Error + Send + Sync>>,
    {
        let stopped = || RenderError::Readback("the post-processing thread stopped".into());
        let mut deliver = |(index, img): (usize, Result<RgbaImage, RenderError>)| {
            sink(index, img?).map_err(RenderError::Sink)
        };
        let mut pending: Option<Pending> = None;
        for (i, frame) in frames.into_iter().enumerate() {
            let next = self.submit(i, i % 2, frame);
            if let Some(p) = pending.take() {
                raw_tx.send(self.read_back(p)?).map_err(|_| stopped())?;
            }
            pending = Some(next);
            while let Ok(done) = img_rx.try_recv() {
                deliver(done)?;
            }
        }
        if let Some(p) = pending {
            raw_tx.send(self.read_back(p)?).map_err(|_| stopped())?;
        }
        drop(raw_tx);
        for done in img_rx.iter() {
            deliver(done)?;
        }
        Ok(())
    }
}

impl Renderer {
    /// Renders one view of a sequence of samples (e.g. a trace resampled at a video's frame
    /// times) through [`Renderer::render_stream`]; the HUD and engagement tints follow each
    /// sample, and a timeline's cursor moves to each sample's time.
    pub fn render_samples<I, F>(
        &mut self,
        samples: I,
        view: &View,
        overlay: &Overlay,
        sink: F,
    ) -> Result<(), RenderError>
    where
        I: IntoIterator<Item = Sample>,
        F: FnMut(usize, RgbaImage) -> Result<(), Box<dyn std::error::Error + Send + Sync>>,
    {
        let frames = samples.into_iter().map(|sample| {
            let mut overlay = overlay.clone();
            if let Some(t) = overlay.timeline.as_mut() {
                t.cursor = sample.t;
            }
            Frame {
                sample,
                view: view.clone(),
                overlay,
            }
        });
        self.render_stream(frames, sink)
    }
}

/// Where the spin axis at height `h` lands on screen, pixels.
fn project_center(clip_from_world: &glam::Mat4, h: f32, w: f32, ht: f32) -> (f32, f32) {
    let c = *clip_from_world * Vec4::new(0.0, 0.0, -h, 1.0);
    ((c.x / c.w * 0.5 + 0.5) * w, (0.5 - c.y / c.w * 0.5) * ht)
}

fn body_index(b: Body) -> f32 {
    b as u32 as f32
}

/// Encodes an image as PNG (fast compression with adaptive filters: DESIGN.md §7).
pub fn encode_png(img: &RgbaImage) -> Result<Vec<u8>, image::ImageError> {
    use image::ImageEncoder;
    let mut out = Vec::with_capacity(img.as_raw().len() / 4);
    image::codecs::png::PngEncoder::new_with_quality(
        &mut out,
        image::codecs::png::CompressionType::Fast,
        image::codecs::png::FilterType::Adaptive,
    )
    .write_image(
        img.as_raw(),
        img.width(),
        img.height(),
        image::ExtendedColorType::Rgba8,
    )?;
    Ok(out)
}
