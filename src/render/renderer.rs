//! The off-screen wgpu renderer: one pipeline and one vertex buffer built once, per-frame uniform
//! updates, 4× MSAA with depth, and double-buffered readback into `image::RgbaImage`.

use std::sync::mpsc;

use image::RgbaImage;

use super::adapter::pick_adapter;
use super::background::Background;
use super::camera::View;
use super::error::RenderError;
use super::frame::{Frame, Overlay, RenderOptions};
use super::readback::{Pending, Readback, Targets};
use super::shaders;
use super::uniforms::Globals;
use crate::geometry::{PartGeometry, RobotMesh};
use crate::robot::Robot;
use crate::trace::Sample;

/// MSAA samples per pixel where the adapter allows (lavapipe allows 1 or 4, DESIGN.md §7).
const SAMPLES: u32 = 4;
pub(super) const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
pub(super) const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// The off-screen renderer of one robot at one image size.
pub struct Renderer {
    pub(super) device: wgpu::Device,
    queue: wgpu::Queue,
    info: wgpu::AdapterInfo,
    samples: u32,
    scene_pipeline: wgpu::RenderPipeline,
    globals: wgpu::Buffer,
    scene_bind: wgpu::BindGroup,
    pub(super) background: Background,
    vertices: wgpu::Buffer,
    vertex_count: u32,
    pub(super) targets: Targets,
    pub(super) mesh: RobotMesh,
    pub(super) geometry: std::sync::Arc<PartGeometry>,
    pub(super) max_steel_deg: f32,
    pub(super) errors: DeviceErrors,
}

/// The first device error reported by wgpu, if any.
pub(super) type DeviceErrors = std::sync::Arc<std::sync::Mutex<Option<String>>>;

/// Turns a recorded device error into a [`RenderError::Device`].
pub(super) fn check_errors(errors: &DeviceErrors) -> Result<(), RenderError> {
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
                beams: None,
                view: view.clone(),
                overlay,
            }
        });
        self.render_stream(frames, sink)
    }
}
