//! Building a [`Renderer`]: the device (its errors recorded, not panicked on), the shadow map,
//! the scene, shadow and table pipelines, the robot's and the stage's vertices, once.

use super::adapter::pick_adapter;
use super::background::Background;
use super::device::{
    check_errors, DeviceErrors, COLOR_FORMAT, DEPTH_FORMAT, SAMPLES, SHADOW_MAP_SIZE,
};
use super::error::RenderError;
use super::frame::RenderOptions;
use super::readback::Targets;
use super::renderer::Renderer;
use super::shaders;
use super::uniforms::{Globals, PartBounds};
use crate::geometry::RobotMesh;
use crate::robot::Robot;

impl Renderer {
    /// Creates the device, uploads the robot's meshes and builds the pipelines, once.
    pub fn new(robot: &Robot, opts: &RenderOptions) -> Result<Self, RenderError> {
        let OpenDevice {
            info,
            device,
            queue,
            errors,
            samples,
        } = open_device(opts)?;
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
        let (shadow_view, shadow_sampler) = shadow_map(&device);
        let scene_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("scene"),
            entries: &[
                uniform_entry(wgpu::ShaderStages::VERTEX_FRAGMENT),
                SHADOW_MAP_ENTRIES[0],
                SHADOW_MAP_ENTRIES[1],
            ],
        });
        // Uniforms, shadow map and its sampler: bindings 0–2 of both the scene's group and the
        // table's (which adds the resolved robot image).
        let scene_entries = [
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
        ];
        let scene_bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("scene"),
            layout: &scene_layout,
            entries: &scene_entries,
        });
        // The shadow pass binds only the uniforms (its target is the shadow map itself).
        let shadow_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("shadow"),
            entries: &[uniform_entry(wgpu::ShaderStages::VERTEX)],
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
        let color_target = [Some(wgpu::ColorTargetState {
            format: COLOR_FORMAT,
            blend: None,
            write_mask: wgpu::ColorWrites::ALL,
        })];
        let (scene_pipeline, shadow_pipeline) = mesh_pipelines(
            &device,
            &scene_module,
            (&scene_layout, &shadow_layout),
            samples,
            &color_target,
        );
        let targets = Targets::new(&device, opts.width, opts.height, samples);
        let (table_pipeline, table_bind) = table_pass(
            &device,
            &scene_module,
            &scene_entries,
            &targets,
            &color_target,
        );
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
}

/// The scene's pipeline (the robot and the coin, multisampled, into the colour target) and the
/// shadow pass's (depth only, into the shadow map), both from `scene_module`.
fn mesh_pipelines(
    device: &wgpu::Device,
    scene_module: &wgpu::ShaderModule,
    (scene_layout, shadow_layout): (&wgpu::BindGroupLayout, &wgpu::BindGroupLayout),
    samples: u32,
    color_target: &[Option<wgpu::ColorTargetState>; 1],
) -> (wgpu::RenderPipeline, wgpu::RenderPipeline) {
    let multisample = wgpu::MultisampleState {
        count: samples,
        mask: !0,
        alpha_to_coverage_enabled: false,
    };
    let scene_pipeline = mesh_pipeline(
        device,
        "scene",
        scene_layout,
        scene_module,
        "vs_main",
        Some(("fs_main", color_target)),
        wgpu::DepthBiasState::default(),
        multisample,
    );
    let shadow_pipeline = mesh_pipeline(
        device,
        "shadow",
        shadow_layout,
        scene_module,
        "vs_shadow",
        None,
        // Against acne on surfaces at a grazing angle to the light (with the normal offset
        // in the shader).
        wgpu::DepthBiasState {
            constant: 2,
            slope_scale: 2.0,
            clamp: 0.0,
        },
        wgpu::MultisampleState::default(),
    );
    (scene_pipeline, shadow_pipeline)
}

/// The device of the adapter `opts` asks for, its queue, its recorded errors and the MSAA
/// samples its formats allow.
struct OpenDevice {
    info: wgpu::AdapterInfo,
    device: wgpu::Device,
    queue: wgpu::Queue,
    errors: DeviceErrors,
    samples: u32,
}

/// Picks the adapter, checks the image size against its limits and opens the device, its errors
/// recorded rather than panicked on.
fn open_device(opts: &RenderOptions) -> Result<OpenDevice, RenderError> {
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
    let samples =
        if flags.sample_count_supported(SAMPLES) && depth_flags.sample_count_supported(SAMPLES) {
            SAMPLES
        } else {
            1
        };

    Ok(OpenDevice {
        info,
        device,
        queue,
        errors,
        samples,
    })
}

/// The key light's shadow map (a depth texture the scene samples) and its comparison sampler.
fn shadow_map(device: &wgpu::Device) -> (wgpu::TextureView, wgpu::Sampler) {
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
    (shadow_view, shadow_sampler)
}

/// Binding 0 of a group: the frame's uniforms, seen by `visibility`.
fn uniform_entry(visibility: wgpu::ShaderStages) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding: 0,
        visibility,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

/// The table pass: a full-screen triangle that draws the table and the background and
/// composes the robot pass's resolved colour over them; it binds everything the scene binds
/// (`scene_entries`) and that colour.
fn table_pass(
    device: &wgpu::Device,
    scene_module: &wgpu::ShaderModule,
    scene_entries: &[wgpu::BindGroupEntry<'_>; 3],
    targets: &Targets,
    color_target: &[Option<wgpu::ColorTargetState>; 1],
) -> (wgpu::RenderPipeline, wgpu::BindGroup) {
    // The table pass: everything the scene binds, and the robot pass's resolved colour.
    let table_entries = [
        uniform_entry(wgpu::ShaderStages::VERTEX_FRAGMENT),
        SHADOW_MAP_ENTRIES[0],
        SHADOW_MAP_ENTRIES[1],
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
            scene_entries[0].clone(),
            scene_entries[1].clone(),
            scene_entries[2].clone(),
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
            module: scene_module,
            entry_point: Some("vs_fullscreen"),
            compilation_options: Default::default(),
            buffers: &[],
        },
        primitive: wgpu::PrimitiveState::default(),
        depth_stencil: None,
        multisample: wgpu::MultisampleState::default(),
        fragment: Some(wgpu::FragmentState {
            module: scene_module,
            entry_point: Some("fs_table"),
            compilation_options: Default::default(),
            targets: color_target,
        }),
        multiview_mask: None,
        cache: None,
    });
    (table_pipeline, table_bind)
}

/// A pipeline drawing the robot's vertex buffer (triangles, no culling, depth tested and
/// written): vertex entry point `vs` of `module`, and `fragment` (entry point, colour targets)
/// or none for a depth-only pass.
#[allow(clippy::too_many_arguments)]
fn mesh_pipeline(
    device: &wgpu::Device,
    label: &str,
    bind_layout: &wgpu::BindGroupLayout,
    module: &wgpu::ShaderModule,
    vs: &str,
    fragment: Option<(&str, &[Option<wgpu::ColorTargetState>])>,
    bias: wgpu::DepthBiasState,
    multisample: wgpu::MultisampleState,
) -> wgpu::RenderPipeline {
    let attributes = wgpu::vertex_attr_array![
        0 => Float32x3, 1 => Float32x3, 2 => Uint32, 3 => Uint32, 4 => Float32x4
    ];
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some(label),
        bind_group_layouts: &[Some(bind_layout)],
        immediate_size: 0,
    });
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(label),
        layout: Some(&layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some(vs),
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
            bias,
        }),
        multisample,
        fragment: fragment.map(|(entry, targets)| wgpu::FragmentState {
            module,
            entry_point: Some(entry),
            compilation_options: Default::default(),
            targets,
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// Bindings 1 and 2 of the scene's and the table's layouts: the key light's shadow map (a depth
/// texture) and its comparison sampler, read by the fragment shaders.
const SHADOW_MAP_ENTRIES: [wgpu::BindGroupLayoutEntry; 2] = [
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
];
