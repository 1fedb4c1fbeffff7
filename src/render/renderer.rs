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
use super::uniforms::{Globals, PartBounds};
use crate::geometry::{PartGeometry, RobotMesh};
use crate::robot::Robot;
use crate::trace::Sample;

/// MSAA samples per pixel where the adapter allows (lavapipe allows 1 or 4, DESIGN.md §7).
const SAMPLES: u32 = 4;
pub(super) const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
pub(super) const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// Side of the key light's shadow map, texels (chosen: 0.05 mm a texel over the hero view's
/// caster sphere, about a pixel of the 1280×720 hero view).
pub(super) const SHADOW_MAP_SIZE: u32 = 1024;

/// The off-screen renderer of one robot at one image size.
pub struct Renderer {
    pub(super) device: wgpu::Device,
    queue: wgpu::Queue,
    info: wgpu::AdapterInfo,
    samples: u32,
    scene_pipeline: wgpu::RenderPipeline,
    shadow_pipeline: wgpu::RenderPipeline,
    table_pipeline: wgpu::RenderPipeline,
    table_bind: wgpu::BindGroup,
    globals: wgpu::Buffer,
    scene_bind: wgpu::BindGroup,
    shadow_bind: wgpu::BindGroup,
    shadow_view: wgpu::TextureView,
    pub(super) background: Background,
    vertices: wgpu::Buffer,
    vertex_count: u32,
    pub(super) targets: Targets,
    pub(super) mesh: RobotMesh,
    pub(super) geometry: std::sync::Arc<PartGeometry>,
    pub(super) max_steel_deg: f32,
    pub(super) part_bounds: Vec<PartBounds>,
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
        let part_bounds = PartBounds::of(&mesh);
        // The robot, then the coin (hidden unless a view shows it).
        let mut all = mesh.vertices.clone();
        all.extend(super::stage::build(&robot.geometry));
        use wgpu::util::DeviceExt;
        let vertices = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("robot and stage vertices"),
            contents: bytemuck::cast_slice(&all),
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
        let shadow_texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("shadow map"),
            size: wgpu::Extent3d {
                width: SHADOW_MAP_SIZE,
                height: SHADOW_MAP_SIZE,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: DEPTH_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: &[],
        });
        let shadow_view = shadow_texture.create_view(&Default::default());
        // Bilinear comparison: each tap is itself a 2×2 percentage-closer filter.
        let shadow_sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("shadow comparison"),
            address_mode_u: wgpu::AddressMode::ClampToEdge,
            address_mode_v: wgpu::AddressMode::ClampToEdge,
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            compare: Some(wgpu::CompareFunction::LessEqual),
            ..Default::default()
        });
        let scene_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("scene"),
            entries: &[
                layout_entry(wgpu::ShaderStages::VERTEX_FRAGMENT),
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Depth,
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 2,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Comparison),
                    count: None,
                },
            ],
        });
        let scene_bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("scene"),
            layout: &scene_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: globals.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(&shadow_view),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::Sampler(&shadow_sampler),
                },
            ],
        });
        // The shadow pass binds only the uniforms (its target is the shadow map itself).
        let shadow_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("shadow"),
            entries: &[layout_entry(wgpu::ShaderStages::VERTEX)],
        });
        let shadow_bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("shadow"),
            layout: &shadow_layout,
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
        let shadow_pl = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("shadow"),
            bind_group_layouts: &[Some(&shadow_layout)],
            immediate_size: 0,
        });
        let shadow_pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("shadow"),
            layout: Some(&shadow_pl),
            vertex: wgpu::VertexState {
                module: &scene_module,
                entry_point: Some("vs_shadow"),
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
                // Against acne on surfaces at a grazing angle to the light (with the normal
                // offset in the shader).
                bias: wgpu::DepthBiasState {
                    constant: 2,
                    slope_scale: 2.0,
                    clamp: 0.0,
                },
            }),
            multisample: wgpu::MultisampleState::default(),
            fragment: None,
            multiview_mask: None,
            cache: None,
        });
        let targets = Self::make_targets(&device, opts.width, opts.height, samples);
        // The table pass: everything the scene binds, and the robot pass's resolved colour.
        let table_entries = [
            layout_entry(wgpu::ShaderStages::VERTEX_FRAGMENT),
            wgpu::BindGroupLayoutEntry {
                binding: 1,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Depth,
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
                count: None,
            },
            wgpu::BindGroupLayoutEntry {
                binding: 2,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Comparison),
                count: None,
            },
            wgpu::BindGroupLayoutEntry {
                binding: 3,
                visibility: wgpu::ShaderStages::FRAGMENT,
                ty: wgpu::BindingType::Texture {
                    sample_type: wgpu::TextureSampleType::Float { filterable: false },
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
                count: None,
            },
        ];
        let table_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("table"),
            entries: &table_entries,
        });
        let table_bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("table"),
            layout: &table_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: globals.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(&shadow_view),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::Sampler(&shadow_sampler),
                },
                wgpu::BindGroupEntry {
                    binding: 3,
                    resource: wgpu::BindingResource::TextureView(&targets.resolve_view),
                },
            ],
        });
        let table_pl = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("table"),
            bind_group_layouts: &[Some(&table_layout)],
            immediate_size: 0,
        });
        let table_pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("table"),
            layout: Some(&table_pl),
            vertex: wgpu::VertexState {
                module: &scene_module,
                entry_point: Some("vs_fullscreen"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: None,
            multisample: wgpu::MultisampleState::default(),
            fragment: Some(wgpu::FragmentState {
                module: &scene_module,
                entry_point: Some("fs_table"),
                compilation_options: Default::default(),
                targets: &color_target,
            }),
            multiview_mask: None,
            cache: None,
        });
        check_errors(&errors)?;
        Ok(Self {
            device,
            queue,
            info,
            samples,
            scene_pipeline,
            shadow_pipeline,
            table_pipeline,
            table_bind,
            globals,
            scene_bind,
            shadow_bind,
            shadow_view,
            background: Background::new(opts.height),
            vertex_count: all.len() as u32,
            vertices,
            targets,
            mesh,
            geometry: robot.geometry.clone(),
            max_steel_deg: robot.file.steel_spring.max_rotation_deg as f32,
            part_bounds,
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
    pub(super) fn submit(&self, index: usize, slot: usize, frame: Frame) -> Pending {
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
            let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("shadow"),
                color_attachments: &[],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &self.shadow_view,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Store,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_pipeline(&self.shadow_pipeline);
            pass.set_bind_group(0, &self.shadow_bind, &[]);
            pass.set_vertex_buffer(0, self.vertices.slice(..));
            pass.draw(0..self.vertex_count, 0..1);
        }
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
        let table = frame.view.table;
        if table {
            let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("table"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &t.composed_view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_pipeline(&self.table_pipeline);
            pass.set_bind_group(0, &self.table_bind, &[]);
            pass.draw(0..3, 0..1);
        }
        enc.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: if table { &t.composed } else { &t.resolve },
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
        let r = self.render_readback(0, frame.clone())?;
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
            if !frame.subframes.is_empty() {
                // A motion-blurred frame renders its sub-frames through both readback slots:
                // finish the frame in flight first.
                if let Some(p) = pending.take() {
                    raw_tx.send(self.read_back(p)?).map_err(|_| stopped())?;
                }
                raw_tx
                    .send(self.accumulate(i, frame)?)
                    .map_err(|_| stopped())?;
                while let Ok(done) = img_rx.try_recv() {
                    deliver(done)?;
                }
                continue;
            }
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
            Frame::instant(sample, view.clone(), overlay)
        });
        self.render_stream(frames, sink)
    }
}
