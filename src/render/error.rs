//! Why rendering failed, and which failures the user's input caused.

/// Why rendering failed.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum RenderError {
    /// No graphics adapter for the requested backend.
    #[error("no graphics adapter for backend `{backend}`: {detail}")]
    NoAdapter {
        /// The backend asked for.
        backend: String,
        /// What was searched and the fix: Mesa's CPU drivers ([`super::APT_HINT`]), or another backend
        /// where this one cannot exist on the operating system.
        detail: String,
    },
    /// `WGPU_BACKEND` names a backend that does not exist.
    #[error(
        "WGPU_BACKEND={value}: `{unknown}` is not a backend (vulkan, gl, metal, dx12, or a \
         comma-separated list of them); fix or unset WGPU_BACKEND, or pass --backend"
    )]
    BadBackendEnv {
        /// The variable's value.
        value: String,
        /// The names that are not backends.
        unknown: String,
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
    /// The frame consumer of [`super::Renderer::render_stream`] failed.
    #[error("frame consumer failed: {0}")]
    Sink(Box<dyn std::error::Error + Send + Sync>),
}

impl crate::InputError for RenderError {
    /// The user's input caused this when there is no adapter for the asked backend, the backend
    /// is unknown, or the size is out of range.
    fn is_input_error(&self) -> bool {
        matches!(
            self,
            Self::NoAdapter { .. }
                | Self::UnknownBackend(_)
                | Self::BadBackendEnv { .. }
                | Self::BadSize { .. }
        )
    }
}
