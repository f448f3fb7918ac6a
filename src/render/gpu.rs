//! A headless GPU device for the CLI, tests and benchmarks. The limits requested are WebGL2's
//! downlevel defaults (what wgpu's GL backend and old GPUs give), so the renderer stays within
//! them. (The WebGL2 web page itself draws with `render::webgl`, not wgpu.)

use super::RenderError;

/// An adapter, device and queue.
pub struct GpuContext {
    /// The adapter's description (backend and name).
    pub adapter_info: wgpu::AdapterInfo,
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
}

impl GpuContext {
    /// Opens the first adapter of the backends in `WGPU_BACKEND` (default: Vulkan, then GL).
    pub fn headless() -> Result<Self, RenderError> {
        // Vulkan first (lavapipe in CI), GL only if no Vulkan adapter exists; an explicit
        // WGPU_BACKEND wins. Initialising GL needlessly makes EGL complain on stderr.
        let tries = if std::env::var_os("WGPU_BACKEND").is_some() {
            vec![wgpu::InstanceDescriptor::new_without_display_handle_from_env().backends]
        } else {
            vec![wgpu::Backends::VULKAN, wgpu::Backends::GL]
        };
        Self::headless_on(&tries)
    }

    /// Opens the first adapter found, trying `backends` in order (snapshot tests pin Vulkan).
    pub fn headless_on(tries: &[wgpu::Backends]) -> Result<Self, RenderError> {
        let tries = tries.to_vec();
        let mut reasons = Vec::new();
        for backends in tries {
            let mut descriptor = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
            descriptor.backends = backends;
            let instance = wgpu::Instance::new(descriptor);
            match pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::HighPerformance,
                force_fallback_adapter: false,
                compatible_surface: None,
                apply_limit_buckets: false,
            })) {
                Ok(adapter) => return Self::open(adapter),
                Err(e) => reasons.push(format!("{backends:?}: {e}")),
            }
        }
        Err(RenderError::NoAdapter { reason: reasons.join("; ") })
    }

    fn open(adapter: wgpu::Adapter) -> Result<Self, RenderError> {
        let limits = wgpu::Limits::downlevel_webgl2_defaults().using_resolution(adapter.limits());
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("jaclab headless"),
            required_features: wgpu::Features::empty(),
            required_limits: limits,
            experimental_features: wgpu::ExperimentalFeatures::disabled(),
            memory_hints: wgpu::MemoryHints::Performance,
            trace: wgpu::Trace::Off,
        }))
        .map_err(|e| RenderError::Device { reason: e.to_string() })?;
        Ok(Self { adapter_info: adapter.get_info(), device, queue })
    }

    /// `vulkan` / `gl` / …
    pub fn backend_name(&self) -> String {
        format!("{:?}", self.adapter_info.backend).to_lowercase()
    }
}
