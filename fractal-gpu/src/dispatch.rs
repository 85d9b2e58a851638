//! What the kernels' host sides share: compiling entry points, and running a compute
//! pipeline over row tiles with one uniform (binding 0, or another), read-only inputs and one
//! output that is read back tile by tile.

use bytemuck::Pod;

use crate::tile::Tiles;
use crate::{Error, GpuContext};

/// Compiles `source` and one compute pipeline per entry point, in order.
///
/// # Errors
/// [`Error::Gpu`] when the driver rejects the shader or a pipeline, [`Error::DeviceLost`].
pub(crate) fn compile<const N: usize>(
    gpu: &GpuContext,
    label: &'static str,
    source: &str,
    entries: [&str; N],
) -> Result<[wgpu::ComputePipeline; N], Error> {
    let device = gpu.device();
    gpu.scoped(label, || {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some(label),
            source: wgpu::ShaderSource::Wgsl(source.into()),
        });
        entries.map(|entry| {
            device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some(entry),
                layout: None,
                module: &module,
                entry_point: Some(entry),
                compilation_options: Default::default(),
                cache: None,
            })
        })
    })
}

/// A read-only buffer of `bytes` (`usage` plus `COPY_DST`), at least 4 bytes long.
///
/// # Errors
/// [`Error::Gpu`] when the device refuses it.
pub(crate) fn input(
    gpu: &GpuContext,
    label: &'static str,
    bytes: &[u8],
    usage: wgpu::BufferUsages,
) -> Result<wgpu::Buffer, Error> {
    use wgpu::util::DeviceExt;
    let padding = [0u8; 4];
    let contents = if bytes.is_empty() {
        &padding[..]
    } else {
        bytes
    };
    gpu.scoped("buffer creation", || {
        gpu.device()
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some(label),
                contents,
                usage: usage | wgpu::BufferUsages::COPY_DST,
            })
    })
}

/// One tiled run: `pipeline` with `params` at binding 0, `inputs` at their bindings and the
/// output at `output_binding`, over `tiles` whose rows write `row_bytes` each.
pub(crate) struct Tiled<'a, P> {
    pub(crate) pipeline: &'a wgpu::ComputePipeline,
    pub(crate) params: P,
    pub(crate) inputs: &'a [(u32, &'a wgpu::Buffer)],
    pub(crate) output_binding: u32,
    pub(crate) tiles: Tiles,
    pub(crate) row_bytes: u64,
}

impl<P: Pod> Tiled<'_, P> {
    /// Runs every tile in order: `set_rows` writes a tile's first row and row count into the
    /// parameters, `before` may update inputs for it, `groups` gives its workgroup counts.
    /// Returns the output of all tiles, row after row.
    ///
    /// # Errors
    /// [`Error::LimitExceeded`] when the host cannot hold the output; [`Error::Gpu`],
    /// [`Error::DeviceLost`] and [`Error::ReadBack`] from the device.
    pub(crate) fn run(
        self,
        gpu: &GpuContext,
        set_rows: impl Fn(&mut P, u32, u32),
        before: impl FnMut(&wgpu::Queue, u32, u32),
        groups: impl Fn(u32) -> (u32, u32, u32),
    ) -> Result<Vec<u8>, Error> {
        self.run_with_params_at(0, gpu, set_rows, before, groups)
    }

    /// [`run`](Self::run) with the uniform at `params_binding` instead of 0 (for a module
    /// whose entry points each read their own uniform).
    ///
    /// # Errors
    /// As [`run`](Self::run).
    pub(crate) fn run_with_params_at(
        mut self,
        params_binding: u32,
        gpu: &GpuContext,
        set_rows: impl Fn(&mut P, u32, u32),
        mut before: impl FnMut(&wgpu::Queue, u32, u32),
        groups: impl Fn(u32) -> (u32, u32, u32),
    ) -> Result<Vec<u8>, Error> {
        let total = self.row_bytes.saturating_mul(u64::from(self.tiles.rows));
        let mut out = Vec::new();
        out.try_reserve_exact(usize::try_from(total).unwrap_or(usize::MAX))
            .map_err(|_| Error::LimitExceeded {
                what: "bytes of output",
                requested: total,
                limit: isize::MAX as u64,
            })?;
        let tile_bytes = (self.row_bytes * u64::from(self.tiles.per_tile)).max(4);
        let device = gpu.device();
        let (uniform, output, staging) = gpu.scoped("buffer creation", || {
            let buffer = |label, size, usage| {
                device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some(label),
                    size,
                    usage,
                    mapped_at_creation: false,
                })
            };
            use wgpu::BufferUsages as U;
            (
                buffer("params", size_of::<P>() as u64, U::UNIFORM | U::COPY_DST),
                buffer("output", tile_bytes, U::STORAGE | U::COPY_SRC),
                buffer("read-back", tile_bytes, U::MAP_READ | U::COPY_DST),
            )
        })?;
        let bind_group = gpu.scoped("bind group creation", || {
            let mut entries = vec![
                wgpu::BindGroupEntry {
                    binding: params_binding,
                    resource: uniform.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: self.output_binding,
                    resource: output.as_entire_binding(),
                },
            ];
            entries.extend(
                self.inputs
                    .iter()
                    .map(|(binding, buffer)| wgpu::BindGroupEntry {
                        binding: *binding,
                        resource: buffer.as_entire_binding(),
                    }),
            );
            device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("bindings"),
                layout: &self.pipeline.get_bind_group_layout(0),
                entries: &entries,
            })
        })?;
        for (start, count) in self.tiles.iter() {
            set_rows(&mut self.params, start, count);
            let bytes = self.row_bytes * u64::from(count);
            gpu.scoped("dispatch", || {
                before(gpu.queue(), start, count);
                gpu.queue()
                    .write_buffer(&uniform, 0, bytemuck::bytes_of(&self.params));
                let mut encoder = device.create_command_encoder(&Default::default());
                {
                    let mut pass = encoder.begin_compute_pass(&Default::default());
                    pass.set_pipeline(self.pipeline);
                    pass.set_bind_group(0, &bind_group, &[]);
                    let (x, y, z) = groups(count);
                    pass.dispatch_workgroups(x, y, z);
                }
                encoder.copy_buffer_to_buffer(&output, 0, &staging, 0, bytes);
                gpu.queue().submit([encoder.finish()]);
            })?;
            out.extend_from_slice(&gpu.read(&staging, bytes)?);
        }
        Ok(out)
    }
}
