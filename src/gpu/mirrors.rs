//! Texture copies of the particles' positions (`pos`, `pos_cell`) that `contact_forces` reads its
//! pairs' positions from (the only reads of a listed pair that is apart besides its partner word),
//! and the binning and the neighbour visits of a list rebuild theirs; and of the pair table, which
//! a touching pair reads its constants from (`load_pair` in contact_forces.wgsl).
//!
//! Why textures: on lavapipe (Mesa 22.3's llvmpipe) every storage-buffer load (even at the
//! invocation's own index) runs as a loop over the 8 lanes with a bounds check and a branch per
//! word, while a texel fetch is one vector gather (`emit_load_mem` against `lp_build_fetch_texel`
//! in gallivm). Measured on `kiln bench --cases d40,d40heat`: the step 8–23 % faster
//! (`contact_forces` 2.4–3.0 → 1.7–2.1 ms), and list rebuilds 20–40 % more, results bit for bit the
//! same (a texel holds the same four words). `integrate` writes the mirrors beside the buffers
//! every step (write-only storage textures); each batch and each rebuild first copies the buffers
//! in, so that whatever wrote them in between (an upload, a grown state) is seen. Particle i is
//! texel (i mod [`MIRROR_WIDTH`], i / [`MIRROR_WIDTH`]) (`mirror_texel` in common.wgsl).

use super::buffers::{Buffer, GpuBuffers};

/// Texels per row: a power of two (the shader splits an id with a mask and a shift).
pub const MIRROR_WIDTH: u32 = 2048;
/// log2 of [`MIRROR_WIDTH`].
pub const MIRROR_SHIFT: u32 = MIRROR_WIDTH.trailing_zeros();
/// Texels per entry of the pair table's mirror (`PairParams`: eight 4-byte words).
pub const PAIR_TABLE_TEXELS: u64 = 2;

/// How a kernel uses a mirror.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MirrorAccess {
    /// A `texture_2d` read with `textureLoad`.
    Read,
    /// A write-only storage texture (`integrate`'s position mirrors).
    Write,
}

/// A mirror texture, and the buffer it copies.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mirror {
    /// `pos`: offset in the voxel, radius.
    Pos,
    /// `pos_cell`: the voxel.
    PosCell,
    /// `pairs`, the pair table: two texels of words per `PairParams` entry, held as bits
    /// (`u32`), so every field reads back exact.
    PairTable,
}

impl Mirror {
    pub const ALL: [Mirror; 3] = [Mirror::Pos, Mirror::PosCell, Mirror::PairTable];

    /// Its WGSL name.
    pub fn name(self) -> &'static str {
        match self {
            Mirror::Pos => "pos_mirror",
            Mirror::PosCell => "pos_cell_mirror",
            Mirror::PairTable => "pair_table",
        }
    }

    pub fn format(self) -> wgpu::TextureFormat {
        match self {
            Mirror::Pos => wgpu::TextureFormat::Rgba32Float,
            Mirror::PosCell => wgpu::TextureFormat::Rgba32Sint,
            Mirror::PairTable => wgpu::TextureFormat::Rgba32Uint,
        }
    }

    /// The WGSL type of a binding with `access`.
    fn wgsl_type(self, access: MirrorAccess) -> String {
        let (sampled, storage) = match self {
            Mirror::Pos => ("f32", "rgba32float"),
            Mirror::PosCell => ("i32", "rgba32sint"),
            Mirror::PairTable => ("u32", "rgba32uint"),
        };
        match access {
            MirrorAccess::Read => format!("texture_2d<{sampled}>"),
            MirrorAccess::Write => format!("texture_storage_2d<{storage}, write>"),
        }
    }

    /// The buffer it copies.
    fn source(self) -> Buffer {
        match self {
            Mirror::Pos => Buffer::Pos,
            Mirror::PosCell => Buffer::PosCell,
            Mirror::PairTable => Buffer::Pairs,
        }
    }

    /// The bind-group layout entry of a binding with `access`.
    pub fn layout_entry(self, access: MirrorAccess, binding: u32) -> wgpu::BindGroupLayoutEntry {
        wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::COMPUTE,
            ty: match access {
                MirrorAccess::Read => wgpu::BindingType::Texture {
                    sample_type: match self {
                        Mirror::Pos => wgpu::TextureSampleType::Float { filterable: false },
                        Mirror::PosCell => wgpu::TextureSampleType::Sint,
                        Mirror::PairTable => wgpu::TextureSampleType::Uint,
                    },
                    view_dimension: wgpu::TextureViewDimension::D2,
                    multisampled: false,
                },
                MirrorAccess::Write => wgpu::BindingType::StorageTexture {
                    access: wgpu::StorageTextureAccess::WriteOnly,
                    format: self.format(),
                    view_dimension: wgpu::TextureViewDimension::D2,
                },
            },
            count: None,
        }
    }
}

/// Rows of `n` texels (the mirrors of `n` particles).
pub fn mirror_rows(n: u64) -> u64 {
    n.div_ceil(MIRROR_WIDTH as u64).max(1)
}

/// Bytes of the mirrors of `n` particles and a pair table of `entries` entries.
pub fn mirror_bytes(n: u64, entries: u64) -> u64 {
    // Rows of 16-byte texels: two position textures, then the pair table's.
    let row = MIRROR_WIDTH as u64 * 16;
    (2 * mirror_rows(n) + mirror_rows(PAIR_TABLE_TEXELS * entries)) * row
}

/// The WGSL declaration of `mirror` with `access` at `binding`.
pub fn declaration(mirror: Mirror, access: MirrorAccess, binding: usize) -> String {
    format!(
        "@group(0) @binding({binding}) var {}: {};\n",
        mirror.name(),
        mirror.wgsl_type(access)
    )
}

/// The mirrors of one simulation, indexed by [`Mirror`].
pub struct ParticleMirrors {
    textures: [wgpu::Texture; 3],
    views: [wgpu::TextureView; 3],
    /// Texels each texture mirrors: the particles, twice; the pair table's.
    texels: [u32; 3],
}

impl ParticleMirrors {
    /// Mirrors for `n` particles and a pair table of `entries` entries (the rows were checked
    /// against the adapter's limit by `memory::check_scene` or `GpuState`'s caller).
    pub fn new(device: &wgpu::Device, n: u32, entries: u32) -> Self {
        let texels = [n, n, PAIR_TABLE_TEXELS as u32 * entries];
        let textures: [wgpu::Texture; 3] = std::array::from_fn(|k| {
            let mirror = Mirror::ALL[k];
            let rows = mirror_rows(texels[k] as u64) as u32;
            let format = mirror.format();
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some(mirror.name()),
                size: wgpu::Extent3d {
                    width: MIRROR_WIDTH,
                    height: rows,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage: wgpu::TextureUsages::TEXTURE_BINDING
                    | wgpu::TextureUsages::STORAGE_BINDING
                    | wgpu::TextureUsages::COPY_DST,
                view_formats: &[],
            })
        });
        let views = textures
            .each_ref()
            .map(|t| t.create_view(&Default::default()));
        ParticleMirrors {
            textures,
            views,
            texels,
        }
    }

    /// Bytes of the allocated textures.
    pub fn bytes(&self) -> u64 {
        self.textures
            .iter()
            .map(|t| t.width() as u64 * t.height() as u64 * 16)
            .sum()
    }

    /// The bind-group entry of `mirror` at `binding`.
    pub fn entry(&self, mirror: Mirror, binding: u32) -> wgpu::BindGroupEntry<'_> {
        wgpu::BindGroupEntry {
            binding,
            resource: wgpu::BindingResource::TextureView(&self.views[mirror as usize]),
        }
    }

    /// Copies the mirrored buffers into the textures: whole rows, then the last partial one.
    pub fn refresh(&self, encoder: &mut wgpu::CommandEncoder, buffers: &GpuBuffers) {
        let w = MIRROR_WIDTH;
        for ((texture, mirror), &n) in self.textures.iter().zip(Mirror::ALL).zip(&self.texels) {
            let buffer = mirror.source();
            let (full, rest) = (n / w, n % w);
            for (y, width, height) in [(0, w, full), (full, rest, 1)] {
                if width == 0 || height == 0 {
                    continue;
                }
                encoder.copy_buffer_to_texture(
                    wgpu::TexelCopyBufferInfo {
                        buffer: &buffers[buffer],
                        layout: wgpu::TexelCopyBufferLayout {
                            offset: 16 * w as u64 * y as u64,
                            bytes_per_row: Some(16 * w),
                            rows_per_image: None,
                        },
                    },
                    wgpu::TexelCopyTextureInfo {
                        texture,
                        mip_level: 0,
                        origin: wgpu::Origin3d { x: 0, y, z: 0 },
                        aspect: wgpu::TextureAspect::All,
                    },
                    wgpu::Extent3d {
                        width,
                        height,
                        depth_or_array_layers: 1,
                    },
                );
            }
        }
    }
}
