//! GPU targets of one image size and reading frames back into CPU memory (double-buffered; rows
//! of a texture → buffer copy are padded to 256 bytes and unpadded here).

use std::sync::mpsc;

use super::device::{check_errors, DeviceErrors, COLOR_FORMAT, DEPTH_FORMAT};
use super::error::RenderError;
use super::frame::Frame;

/// GPU targets of one image size.
pub(super) struct Targets {
    pub(super) width: u32,
    pub(super) height: u32,
    pub(super) padded_bytes_per_row: u32,
    pub(super) msaa_view: wgpu::TextureView,
    pub(super) resolve: wgpu::Texture,
    pub(super) resolve_view: wgpu::TextureView,
    /// The table pass's output: the table, the background and the resolved robot over them.
    pub(super) composed: wgpu::Texture,
    pub(super) composed_view: wgpu::TextureView,
    pub(super) depth_view: wgpu::TextureView,
    pub(super) readback: [wgpu::Buffer; 2],
}

/// A frame submitted and not yet read back.
pub(super) struct Pending {
    pub(super) index: usize,
    pub(super) slot: usize,
    pub(super) submission: wgpu::SubmissionIndex,
    pub(super) mapped: mpsc::Receiver<Result<(), wgpu::BufferAsyncError>>,
    pub(super) frame: Frame,
}

/// A frame's pixels read back (rows unpadded), waiting for the CPU overlays.
pub(super) struct Readback {
    pub(super) index: usize,
    pub(super) pixels: Vec<u8>,
    pub(super) frame: Frame,
}

impl Targets {
    /// The targets of a `width` × `height` image with `samples` MSAA samples.
    pub(super) fn new(device: &wgpu::Device, width: u32, height: u32, samples: u32) -> Targets {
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
            wgpu::TextureUsages::RENDER_ATTACHMENT
                | wgpu::TextureUsages::COPY_SRC
                | wgpu::TextureUsages::TEXTURE_BINDING,
        );
        let composed = texture(
            "composed colour",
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
            composed_view: composed.create_view(&Default::default()),
            composed,
            depth_view: depth.create_view(&Default::default()),
            readback,
        }
    }

    /// Waits for a submitted frame and copies its rows, unpadded, out of the readback buffer
    /// (which is unmapped again, free for the frame after next).
    pub(super) fn read_back(
        &self,
        device: &wgpu::Device,
        errors: &DeviceErrors,
        p: Pending,
    ) -> Result<Readback, RenderError> {
        device
            .poll(wgpu::PollType::Wait {
                submission_index: Some(p.submission),
                timeout: None,
            })
            .map_err(|e| RenderError::Device(e.to_string()))?;
        check_errors(errors)?;
        p.mapped
            .recv()
            .map_err(|e| RenderError::Readback(e.to_string()))?
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        let t = self;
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
}
