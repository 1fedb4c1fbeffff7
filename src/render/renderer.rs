//! The off-screen wgpu renderer: one pipeline and one vertex buffer built once, per-frame uniform
//! updates, 4× MSAA with depth, and double-buffered readback into `image::RgbaImage` (built in
//! `setup.rs`).

use std::sync::mpsc;

use image::RgbaImage;

use super::background::Background;
use super::camera::View;
use super::device::DeviceErrors;
use super::error::RenderError;
use super::frame::{Frame, Overlay};
use super::readback::{Pending, Readback, Targets};
use super::uniforms::{PartBounds, Scene};
use crate::geometry::{PartGeometry, RobotMesh};
use crate::trace::Sample;

/// The off-screen renderer of one robot at one image size.
pub struct Renderer {
    pub(super) device: wgpu::Device,
    pub(super) queue: wgpu::Queue,
    pub(super) info: wgpu::AdapterInfo,
    pub(super) samples: u32,
    pub(super) scene_pipeline: wgpu::RenderPipeline,
    pub(super) shadow_pipeline: wgpu::RenderPipeline,
    pub(super) table_pipeline: wgpu::RenderPipeline,
    pub(super) table_bind: wgpu::BindGroup,
    pub(super) globals: wgpu::Buffer,
    pub(super) scene_bind: wgpu::BindGroup,
    pub(super) shadow_bind: wgpu::BindGroup,
    pub(super) shadow_view: wgpu::TextureView,
    pub(super) background: Background,
    pub(super) vertices: wgpu::Buffer,
    pub(super) vertex_count: u32,
    pub(super) targets: Targets,
    pub(super) mesh: RobotMesh,
    pub(super) geometry: std::sync::Arc<PartGeometry>,
    pub(super) max_steel_deg: f32,
    pub(super) part_bounds: Vec<PartBounds>,
    pub(super) errors: DeviceErrors,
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

    /// What a frame's uniforms are computed from: the geometry, the image size, the parts'
    /// bounds.
    pub(super) fn scene(&self) -> Scene<'_> {
        Scene {
            geometry: &self.geometry,
            width: self.targets.width,
            height: self.targets.height,
            max_steel_deg: self.max_steel_deg,
            part_bounds: &self.part_bounds,
        }
    }

    /// Waits for a submitted frame and reads it back ([`Targets::read_back`]).
    pub(super) fn read_back(&self, p: Pending) -> Result<Readback, RenderError> {
        self.targets.read_back(&self.device, &self.errors, p)
    }

    /// Writes the frame's uniforms, records the passes and the copy into readback slot `slot`,
    /// submits, and asks for the slot to be mapped.
    pub(super) fn submit(&self, index: usize, slot: usize, frame: Frame) -> Pending {
        let g = self.scene().globals_for(&frame);
        self.queue
            .write_buffer(&self.globals, 0, bytemuck::bytes_of(&g));
        let t = &self.targets;
        let mut enc = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("frame"),
            });
        self.shadow_pass(&mut enc);
        self.robot_pass(&mut enc);
        let table = frame.view.table;
        if table {
            self.table_pass(&mut enc);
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

    /// The shadow pass: the robot's depth from the key light into the shadow map.
    fn shadow_pass(&self, enc: &mut wgpu::CommandEncoder) {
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

    /// The robot pass: the robot (and the coin) over transparency, multisampled and resolved.
    fn robot_pass(&self, enc: &mut wgpu::CommandEncoder) {
        let (view, resolve_target) = if self.samples > 1 {
            (&self.targets.msaa_view, Some(&self.targets.resolve_view))
        } else {
            (&self.targets.resolve_view, None)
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
                view: &self.targets.depth_view,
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

    /// The table pass: the table and the background with the resolved robot composed over them.
    fn table_pass(&self, enc: &mut wgpu::CommandEncoder) {
        let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
            label: Some("table"),
            color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                view: &self.targets.composed_view,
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
