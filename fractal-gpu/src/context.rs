//! A headless GPU context: one adapter, one device, one queue, shared by every kernel.

use std::sync::{Arc, Mutex, OnceLock, PoisonError};

use crate::Error;

/// How [`GpuContext::with_options`] chooses an adapter.
#[derive(Clone, Debug, PartialEq)]
pub struct ContextOptions {
    /// The backends searched. [`ContextOptions::default`] takes all of them, or those named by
    /// the `WGPU_BACKEND` environment variable (`vulkan`, `gl`, `metal`, `dx12`, comma
    /// separated).
    pub backends: wgpu::Backends,
    /// Prefer a discrete or an integrated GPU.
    pub power_preference: wgpu::PowerPreference,
    /// Ask for the fallback (software) adapter only.
    pub force_fallback_adapter: bool,
}

impl Default for ContextOptions {
    fn default() -> Self {
        Self {
            backends: wgpu::Backends::from_env().unwrap_or(wgpu::Backends::all()),
            power_preference: wgpu::PowerPreference::HighPerformance,
            force_fallback_adapter: false,
        }
    }
}

/// An adapter, its device and queue, and the errors wgpu reported on them.
///
/// Cheap to clone (the parts are reference counted). [`GpuContext::shared`] gives one
/// process-wide context; [`GpuContext::new`] opens a device of its own.
///
/// wgpu's default reaction to an error outside an error scope is to panic; a context
/// installs handlers that record such errors and a lost device instead, and its kernels
/// return them as [`Error`]s.
///
/// ```no_run
/// let gpu = fractal_gpu::GpuContext::shared()?;
/// println!("rendering on {}", gpu.describe());
/// # Ok::<(), fractal_gpu::Error>(())
/// ```
#[derive(Clone, Debug)]
pub struct GpuContext {
    inner: Arc<Inner>,
}

#[derive(Debug)]
struct Inner {
    adapter: wgpu::Adapter,
    device: wgpu::Device,
    queue: wgpu::Queue,
    info: wgpu::AdapterInfo,
    limits: wgpu::Limits,
    lost: Arc<Mutex<Option<String>>>,
    uncaptured: Arc<Mutex<Option<String>>>,
}

fn take(slot: &Mutex<Option<String>>) -> Option<String> {
    slot.lock().unwrap_or_else(PoisonError::into_inner).take()
}

fn peek(slot: &Mutex<Option<String>>) -> Option<String> {
    slot.lock().unwrap_or_else(PoisonError::into_inner).clone()
}

fn put(slot: &Mutex<Option<String>>, message: String) {
    let mut guard = slot.lock().unwrap_or_else(PoisonError::into_inner);
    if guard.is_none() {
        *guard = Some(message);
    }
}

impl GpuContext {
    /// A context on the adapter [`ContextOptions::default`] chooses.
    ///
    /// # Errors
    /// [`Error::NoAdapter`] when no adapter exists on the backends, [`Error::RequestDevice`]
    /// when the adapter refuses a device.
    pub fn new() -> Result<Self, Error> {
        Self::with_options(&ContextOptions::default())
    }

    /// A context on the adapter `options` choose: wgpu's choice among the backends, with the
    /// adapter's own limits (so large storage buffers are available where the hardware has
    /// them).
    ///
    /// # Errors
    /// As [`GpuContext::new`].
    pub fn with_options(options: &ContextOptions) -> Result<Self, Error> {
        let mut descriptor = wgpu::InstanceDescriptor::new_without_display_handle_from_env();
        descriptor.backends = options.backends;
        let instance = wgpu::Instance::new(descriptor);
        let adapter = pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
            power_preference: options.power_preference,
            force_fallback_adapter: options.force_fallback_adapter,
            compatible_surface: None,
            ..Default::default()
        }))
        .map_err(|e| Error::NoAdapter {
            backends: format!("{:?}", options.backends),
            reason: e.to_string(),
        })?;
        let info = adapter.get_info();
        let limits = adapter.limits();
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("fractal-gpu"),
            required_limits: limits.clone(),
            ..Default::default()
        }))
        .map_err(|e| Error::RequestDevice {
            adapter: info.name.clone(),
            reason: e.to_string(),
        })?;
        let lost = Arc::new(Mutex::new(None));
        let uncaptured = Arc::new(Mutex::new(None));
        {
            let lost = Arc::clone(&lost);
            device.set_device_lost_callback(move |reason, message| {
                put(&lost, format!("{reason:?}: {message}"));
            });
        }
        {
            let uncaptured = Arc::clone(&uncaptured);
            device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
                put(&uncaptured, e.to_string());
            }));
        }
        Ok(Self {
            inner: Arc::new(Inner {
                adapter,
                device,
                queue,
                info,
                limits,
                lost,
                uncaptured,
            }),
        })
    }

    /// The process-wide context, opened on first use with [`ContextOptions::default`]. A
    /// failure is remembered: later calls return the same error without searching again.
    ///
    /// # Errors
    /// As [`GpuContext::new`].
    pub fn shared() -> Result<Self, Error> {
        static SHARED: OnceLock<Result<GpuContext, Error>> = OnceLock::new();
        SHARED.get_or_init(Self::new).clone()
    }

    /// The adapter wgpu chose.
    pub fn adapter(&self) -> &wgpu::Adapter {
        &self.inner.adapter
    }

    /// What the adapter says about itself: name, backend, device type, driver.
    pub fn adapter_info(&self) -> &wgpu::AdapterInfo {
        &self.inner.info
    }

    /// One line naming the adapter, e.g. `llvmpipe (LLVM 15.0.6, 256 bits) (Vulkan, Cpu,
    /// llvmpipe Mesa 22.3.6)`.
    pub fn describe(&self) -> String {
        let i = &self.inner.info;
        let driver = match (i.driver.is_empty(), i.driver_info.is_empty()) {
            (false, false) => format!(", {} {}", i.driver, i.driver_info),
            (false, true) => format!(", {}", i.driver),
            (true, false) => format!(", {}", i.driver_info),
            (true, true) => String::new(),
        };
        format!("{} ({:?}, {:?}{driver})", i.name, i.backend, i.device_type)
    }

    /// Whether the adapter is a software rasteriser (lavapipe, llvmpipe, WARP).
    pub fn is_software(&self) -> bool {
        self.inner.info.device_type == wgpu::DeviceType::Cpu
    }

    /// The device.
    pub fn device(&self) -> &wgpu::Device {
        &self.inner.device
    }

    /// The queue.
    pub fn queue(&self) -> &wgpu::Queue {
        &self.inner.queue
    }

    /// The device's limits (the adapter's own).
    pub fn limits(&self) -> &wgpu::Limits {
        &self.inner.limits
    }

    /// [`Error::DeviceLost`] once the device is lost, else the first error wgpu reported
    /// outside an error scope since the last call (as [`Error::Gpu`]).
    pub(crate) fn health(&self, during: &'static str) -> Result<(), Error> {
        if let Some(message) = peek(&self.inner.lost) {
            return Err(Error::DeviceLost(message));
        }
        match take(&self.inner.uncaptured) {
            Some(reason) => Err(Error::Gpu { during, reason }),
            None => Ok(()),
        }
    }

    /// Runs `f` inside validation and out-of-memory error scopes and turns what they catch
    /// into [`Error::Gpu`].
    pub(crate) fn scoped<T>(
        &self,
        during: &'static str,
        f: impl FnOnce() -> T,
    ) -> Result<T, Error> {
        self.health(during)?;
        let device = &self.inner.device;
        let memory = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let validation = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let value = f();
        let invalid = pollster::block_on(validation.pop());
        let oom = pollster::block_on(memory.pop());
        if let Some(e) = invalid.or(oom) {
            return Err(Error::Gpu {
                during,
                reason: e.to_string(),
            });
        }
        self.health(during)?;
        Ok(value)
    }

    /// Waits for the queue to finish its work.
    pub(crate) fn wait(&self, during: &'static str) -> Result<(), Error> {
        self.inner
            .device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| Error::Gpu {
                during,
                reason: e.to_string(),
            })?;
        self.health(during)
    }

    /// Waits for the queue, then copies the first `bytes` bytes of `buffer` (a buffer with
    /// [`MAP_READ`](wgpu::BufferUsages::MAP_READ) usage, `bytes` a multiple of 4) back to the
    /// CPU and unmaps it: the read-back step of a pipeline of your own.
    ///
    /// # Errors
    /// [`Error::ReadBack`] when the buffer cannot be mapped, [`Error::DeviceLost`] or
    /// [`Error::Gpu`] for errors the device reported meanwhile.
    pub fn read_buffer(&self, buffer: &wgpu::Buffer, bytes: u64) -> Result<Vec<u8>, Error> {
        self.read(buffer, bytes)
    }

    /// Copies `bytes` bytes of `buffer` (a `MAP_READ` buffer) back to the CPU.
    pub(crate) fn read(&self, buffer: &wgpu::Buffer, bytes: u64) -> Result<Vec<u8>, Error> {
        let slice = buffer.slice(..bytes);
        let (send, receive) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| {
            // The receiver waits below; if it is gone there is nobody left to tell.
            let _ = send.send(r);
        });
        self.wait("read-back")?;
        receive
            .recv()
            .map_err(|e| Error::ReadBack(e.to_string()))?
            .map_err(|e| Error::ReadBack(e.to_string()))?;
        let data = slice
            .get_mapped_range()
            .map_err(|e| Error::ReadBack(e.to_string()))?
            .to_vec();
        buffer.unmap();
        Ok(data)
    }
}
