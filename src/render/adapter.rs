//! Choosing the graphics API and adapter: a GPU before a CPU driver, Vulkan (lavapipe) before GL
//! (llvmpipe), and a clear error naming the apt command where there is none.

use super::error::RenderError;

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

/// Checks `WGPU_BACKEND` (which `auto` honours) names only backends wgpu knows: wgpu itself
/// skips unknown names silently and then finds no adapter, which would blame the machine.
fn check_backend_env() -> Result<(), RenderError> {
    let Ok(value) = std::env::var("WGPU_BACKEND") else {
        return Ok(());
    };
    const KNOWN: [&str; 11] = [
        "vulkan", "vk", "dx12", "d3d12", "metal", "mtl", "opengl", "gles", "gl", "webgpu", "noop",
    ];
    let bad: Vec<String> = value
        .split(',')
        .map(str::trim)
        .filter(|b| !KNOWN.contains(&b.to_lowercase().as_str()))
        .map(str::to_string)
        .collect();
    if bad.is_empty() {
        Ok(())
    } else {
        Err(RenderError::BadBackendEnv {
            value,
            unknown: bad.join(", "),
        })
    }
}

/// Picks the best adapter for `backend`.
pub(super) fn pick_adapter(backend: Backend) -> Result<wgpu::Adapter, RenderError> {
    if backend == Backend::Auto {
        check_backend_env()?;
    }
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
            detail: no_adapter_detail(backend, backends),
        })
}

/// Why no adapter was found, and the fix: a backend this operating system cannot have (Metal
/// off Apple, Direct3D 12 off Windows) is the choice's fault, not a missing driver's.
fn no_adapter_detail(backend: Backend, backends: wgpu::Backends) -> String {
    let native = if cfg!(target_vendor = "apple") {
        wgpu::Backends::METAL | wgpu::Backends::VULKAN | wgpu::Backends::GL
    } else if cfg!(windows) {
        wgpu::Backends::DX12 | wgpu::Backends::VULKAN | wgpu::Backends::GL
    } else {
        wgpu::Backends::VULKAN | wgpu::Backends::GL
    };
    let env = match (backend, std::env::var("WGPU_BACKEND")) {
        (Backend::Auto, Ok(v)) => {
            format!("WGPU_BACKEND={v} limits `auto` to {}; ", names(backends))
        }
        _ => String::new(),
    };
    if (backends & native).is_empty() {
        format!(
            "{env}{} does not exist on {}: pass --backend vulkan, gl or auto{}",
            names(backends),
            std::env::consts::OS,
            if env.is_empty() {
                ""
            } else {
                ", or unset WGPU_BACKEND"
            }
        )
    } else {
        format!(
            "{env}none found for {}; on a machine without a GPU, install Mesa's CPU drivers: \
             {APT_HINT}",
            names(backends)
        )
    }
}

/// `Vulkan`, `GL or Metal`, …: the backends in a set, as a user names them.
fn names(backends: wgpu::Backends) -> String {
    let all = [
        (wgpu::Backends::VULKAN, "Vulkan"),
        (wgpu::Backends::GL, "GL"),
        (wgpu::Backends::METAL, "Metal"),
        (wgpu::Backends::DX12, "Direct3D 12"),
        (wgpu::Backends::BROWSER_WEBGPU, "WebGPU"),
    ];
    let listed: Vec<&str> = all
        .iter()
        .filter(|(b, _)| backends.contains(*b))
        .map(|(_, n)| *n)
        .collect();
    match listed.as_slice() {
        [] => "no backend".into(),
        [one] => (*one).into(),
        [rest @ .., last] => format!("{} or {last}", rest.join(", ")),
    }
}
