//! Headless images: every particle drawn as a shaded sphere impostor with correct depth into an
//! offscreen texture (wgpu), copied to a buffer, then titled, legended and written as PNG.

mod camera;
pub mod colors;
pub mod field;
pub mod janus_phase;
mod overlay;
pub mod phase;
pub mod plot;
pub mod poincare;
pub mod text;

use encase::ShaderType;
use glam::{Vec3, Vec4};
use image::RgbaImage;

use crate::gpu::params::{storage_bytes, uniform_bytes};
use crate::gpu::{GpuContext, GpuError};
use crate::scene::{Container, Scene};
use crate::state::SimState;
use camera::Camera;
pub use camera::CameraUniform;
use colors::{to_linear, viridis, JANUS_COLOURS, SPECIES_PALETTE, WALL_COLOUR};
pub use overlay::Overlay;

pub use crate::scene::output::{Coloring, RenderOptions, TemperatureScale, View, MAX_IMAGE_SIDE};

/// One sphere as the render shader reads it (`Sphere` in `shaders/render.wgsl`).
#[derive(Clone, Copy, Debug, Default, PartialEq, ShaderType)]
pub struct Sphere {
    pub center: Vec3,
    pub radius: f32,
    pub axis: Vec4,
    pub colour_a: Vec4,
    pub colour_b: Vec4,
}

const TARGET_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;
/// Pixels of the title band and the narrowest legend margin at text scale 2.
const TITLE_BAND: u32 = 28;
const LEGEND_WIDTH: u32 = 170;

/// The legend margin: wide enough for its longest label (swatch, gap, text at scale 2),
/// at most a third of the image.
fn legend_width(scene: &Scene, opts: &RenderOptions) -> u32 {
    let longest = match opts.coloring {
        Coloring::Species if !opts.field_map => scene
            .species
            .iter()
            .map(|s| text::text_width(&s.name, 2))
            .max()
            .unwrap_or(0),
        Coloring::Species | Coloring::Orientation if opts.field_map => scene
            .species
            .first()
            .map_or(0, |s| text::text_width(&s.name, 2))
            .saturating_sub(26),
        _ => 0,
    };
    // At least the legend's own width, at most a third of the image — unless the image is too
    // narrow for even that, where the third wins (a small image's legend is clipped, not a
    // panic).
    (12 + 26 + longest + 10)
        .max(LEGEND_WIDTH)
        .min((opts.width / 3).max(1))
}

/// The compiled render pipeline, reused for every image.
pub struct Renderer {
    pipeline: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
}

impl Renderer {
    pub fn new(ctx: &GpuContext) -> Self {
        let device = &ctx.device;
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("render_spheres"),
            source: wgpu::ShaderSource::Wgsl(include_str!("../../shaders/render.wgsl").into()),
        });
        let entry = |binding, ty| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
            ty,
            count: None,
        };
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("render_spheres"),
            entries: &[
                entry(
                    0,
                    wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                ),
                entry(
                    1,
                    wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Storage { read_only: true },
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                ),
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("render_spheres"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("render_spheres"),
            layout: Some(&pipeline_layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_sphere"),
                compilation_options: Default::default(),
                buffers: &[],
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
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_sphere"),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: TARGET_FORMAT,
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        });
        Renderer { pipeline, layout }
    }

    /// Draws `state` of `scene` as an image with a title line and a legend.
    pub fn render(
        &self,
        ctx: &GpuContext,
        scene: &Scene,
        state: &SimState,
        opts: &RenderOptions,
    ) -> Result<RgbaImage, GpuError> {
        self.render_with(ctx, scene, state, opts, &[])
    }

    /// [`Renderer::render`] with lines drawn over the spheres (field maps leave them out).
    pub fn render_with(
        &self,
        ctx: &GpuContext,
        scene: &Scene,
        state: &SimState,
        opts: &RenderOptions,
        overlays: &[Overlay],
    ) -> Result<RgbaImage, GpuError> {
        let (width, height) = (opts.width, opts.height);
        let view_w = width.saturating_sub(legend_width(scene, opts)).max(16);
        let view_h = height.saturating_sub(TITLE_BAND).max(16);
        let (spheres, speed_max) = spheres(scene, state, opts);
        let mut img = if opts.field_map {
            let mut img = RgbaImage::from_pixel(width, height, image::Rgba([255, 255, 255, 255]));
            let (map, range) = field_map(scene, state, opts, view_w as f64 / view_h as f64);
            field::draw_field(
                &mut img,
                &map,
                (0, TITLE_BAND, view_w, view_h),
                range,
                opts.show_walls,
            );
            img
        } else {
            let camera = Camera::fit(opts.view, &spheres, view_w as f64 / view_h as f64);
            let pixels = self.draw(
                ctx,
                &camera.uniform(),
                &spheres,
                (width, height),
                (0, TITLE_BAND, view_w, view_h),
            )?;
            let mut img = RgbaImage::from_raw(width, height, pixels)
                .ok_or_else(|| GpuError::Readback("image size mismatch".into()))?;
            overlay::draw(&mut img, &camera, (0, TITLE_BAND, view_w, view_h), overlays);
            img
        };
        annotate(&mut img, scene, state, opts, view_w, speed_max);
        Ok(img)
    }

    fn draw(
        &self,
        ctx: &GpuContext,
        camera: &CameraUniform,
        spheres: &[Sphere],
        size: (u32, u32),
        viewport: (u32, u32, u32, u32),
    ) -> Result<Vec<u8>, GpuError> {
        use wgpu::util::DeviceExt;
        let device = &ctx.device;
        let (width, height) = size;
        let extent = wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        };
        let texture = |format, usage| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some("render_target"),
                size: extent,
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let colour = texture(
            TARGET_FORMAT,
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        );
        let depth = texture(DEPTH_FORMAT, wgpu::TextureUsages::RENDER_ATTACHMENT);
        let (colour_view, depth_view) = (
            colour.create_view(&Default::default()),
            depth.create_view(&Default::default()),
        );
        let camera_buf = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("camera"),
            contents: &uniform_bytes(camera),
            usage: wgpu::BufferUsages::UNIFORM,
        });
        // An empty scene still binds one (invisible) sphere.
        let sphere_bytes = if spheres.is_empty() {
            storage_bytes(&[Sphere::default()][..])
        } else {
            storage_bytes(spheres)
        };
        let sphere_buf = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("spheres"),
            contents: &sphere_bytes,
            usage: wgpu::BufferUsages::STORAGE,
        });
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("render_spheres"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: camera_buf.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: sphere_buf.as_entire_binding(),
                },
            ],
        });
        // Rows of a texture copy are padded to 256 bytes.
        let row = width * 4;
        let padded = row.next_multiple_of(wgpu::COPY_BYTES_PER_ROW_ALIGNMENT);
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("render_readback"),
            size: (padded * height) as u64,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("render"),
        });
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("render_spheres"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &colour_view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::WHITE),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &depth_view,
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
            let (x, y, w, h) = viewport;
            pass.set_viewport(x as f32, y as f32, w as f32, h as f32, 0.0, 1.0);
            pass.set_pipeline(&self.pipeline);
            pass.set_bind_group(0, &group, &[]);
            pass.draw(0..6, 0..spheres.len() as u32);
        }
        encoder.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &colour,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(padded),
                    rows_per_image: Some(height),
                },
            },
            extent,
        );
        ctx.queue.submit([encoder.finish()]);
        let bytes = crate::gpu::readback::read_buffer(ctx, &readback, 0, (padded * height) as u64)?;
        let mut pixels = Vec::with_capacity((row * height) as usize);
        for r in 0..height as usize {
            pixels
                .extend_from_slice(&bytes[r * padded as usize..r * padded as usize + row as usize]);
        }
        Ok(pixels)
    }
}

/// The temperature range of the colour bar: the bed's (free particles') coldest to hottest in
/// this frame, so that early, slight heating still shows its pattern; walls are drawn grey.
/// The temperatures the colour bar spans: the bed's own range, or T0 to TW.
pub fn temperature_range(scene: &Scene, state: &SimState, opts: &RenderOptions) -> (f64, f64) {
    if let (TemperatureScale::Walls, Some(h)) = (opts.temperature_scale, &scene.heat) {
        if let Some(tw) = h.wall_temperature {
            let t0 = h.initial_temperature;
            let top = t0 + opts.scaled_top * (tw - t0);
            return (t0.min(top), t0.max(top).max(t0.min(top) + 1e-6));
        }
    }
    let p = &state.particles;
    let t = &p.temperature[..p.n_free.min(p.temperature.len())];
    let lo = t.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = t.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    if lo.is_finite() && hi.is_finite() {
        (lo, hi.max(lo + 1e-6))
    } else {
        (0.0, 1.0)
    }
}

/// Whether particle i lies in the view's slice (all do without one).
fn in_slice(state: &SimState, opts: &RenderOptions, i: usize) -> bool {
    let Some(thickness) = opts.slice_thickness else {
        return true;
    };
    let p = &state.particles;
    let (lo, hi) = p
        .position
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
            (a.min(x.z), b.max(x.z))
        });
    (p.position[i].z - 0.5 * (lo + hi)).abs() <= 0.5 * thickness
}

/// The binned field of the colouring's quantity and its colour range.
fn field_map(
    scene: &Scene,
    state: &SimState,
    opts: &RenderOptions,
    aspect: f64,
) -> (field::FieldMap, (f64, f64)) {
    let p = &state.particles;
    let keep = |i: usize| in_slice(state, opts, i);
    let cell = 2.0 * scene.max_radius();
    match opts.coloring {
        Coloring::Temperature => {
            let map = field::bin_field(p, cell, aspect, keep, |i| {
                p.temperature.get(i).copied().unwrap_or(0.0)
            });
            (map, temperature_range(scene, state, opts))
        }
        Coloring::Speed => {
            let map = field::bin_field(p, cell, aspect, keep, |i| p.velocity[i].length());
            let top = map.mean.iter().flatten().copied().fold(1e-12, f64::max);
            (map, (0.0, top))
        }
        Coloring::Species | Coloring::Orientation => (
            field::bin_field(p, cell, aspect, keep, |i| {
                if p.body[i] == 0 {
                    1.0
                } else {
                    0.0
                }
            }),
            (0.0, 1.0),
        ),
    }
}

/// The spheres to draw and the speed that maps to the top of the colour bar.
fn spheres(scene: &Scene, state: &SimState, opts: &RenderOptions) -> (Vec<Sphere>, f64) {
    let p = &state.particles;
    let speed_max = p.velocity[..p.n_free]
        .iter()
        .map(|v| v.length())
        .fold(0.0, f64::max)
        .max(1e-12);
    let range = temperature_range(scene, state, opts);
    let n_species = scene.species.len() as u32;
    let mut out = Vec::with_capacity(p.len());
    for i in 0..p.len() {
        let wall = i >= p.n_free;
        if (wall && !opts.show_walls) || !in_slice(state, opts, i) {
            continue;
        }
        let (a, b, janus) = if wall {
            (WALL_COLOUR, WALL_COLOUR, false)
        } else {
            match opts.coloring {
                Coloring::Species => {
                    let c = SPECIES_PALETTE
                        [(p.body[i].min(n_species) as usize) % SPECIES_PALETTE.len()];
                    (c, c, false)
                }
                Coloring::Speed => {
                    let c = viridis(p.velocity[i].length() / speed_max);
                    (c, c, false)
                }
                Coloring::Orientation => (JANUS_COLOURS[0], JANUS_COLOURS[1], true),
                Coloring::Temperature => {
                    let (lo, hi) = range;
                    let t = p.temperature.get(i).copied().unwrap_or(lo);
                    let c = viridis((t - lo) / (hi - lo).max(1e-12));
                    (c, c, false)
                }
            }
        };
        let axis = face_axis(p.orientation[i]);
        out.push(Sphere {
            center: p.position[i].as_vec3(),
            radius: p.radius[i] as f32,
            axis: axis.as_vec3().extend(if janus { 1.0 } else { 0.0 }),
            colour_a: Vec4::from_array(to_linear(a)),
            colour_b: Vec4::from_array(to_linear(b)),
        });
    }
    (out, speed_max)
}

pub use crate::laws::janus::face_axis;

/// Title line (scene, time, revolutions) and legend.
fn annotate(
    img: &mut RgbaImage,
    scene: &Scene,
    state: &SimState,
    opts: &RenderOptions,
    view_w: u32,
    speed_max: f64,
) {
    let t = state.step as f64 * scene.time.dt;
    let mut title = format!("{}  t = {:.3} s", scene.name, t);
    if let Container::Tumbler { omega, .. } = scene.container {
        let turned = scene.container_angle(state.step) / std::f64::consts::TAU;
        if omega > 0.0 {
            title.push_str(&format!("  {turned:.2} rev"));
        }
    }
    // A long scene name in a small panel drops to the small font rather than run off it.
    let scale = if text::text_width(&title, 2) + 16 <= img.width() {
        2
    } else {
        1
    };
    text::draw_text(img, 8, 6, scale, [0, 0, 0], &title);
    let x = view_w as i64 + 12;
    let mut y = TITLE_BAND as i64 + 10;
    match opts.coloring {
        Coloring::Species | Coloring::Orientation if opts.field_map => {
            let h = (img.height() as i64 - y - 90).clamp(40, 360) as u32;
            text::draw_text(img, x, y, 2, [0, 0, 0], "fraction");
            text::draw_text(img, x, y + 18, 2, [0, 0, 0], &scene.species[0].name);
            text::colour_bar(img, (x, y + 48, 24, h), viridis, ["0", "0.5", "1"], 2);
            y += 48 + h as i64 + 24;
        }
        Coloring::Species => {
            // A species the scene has none of (a share of zero) is left out.
            for (s, sp) in scene
                .species
                .iter()
                .enumerate()
                .filter(|(_, sp)| sp.share > 0.0)
            {
                text::fill(
                    img,
                    x,
                    y,
                    18,
                    18,
                    SPECIES_PALETTE[s % SPECIES_PALETTE.len()],
                );
                text::draw_text(img, x + 26, y + 1, 2, [0, 0, 0], &sp.name);
                y += 28;
            }
        }
        Coloring::Speed => {
            let h = (img.height() as i64 - y - 90).clamp(40, 360) as u32;
            let top = format!("{speed_max:.3}");
            let mid = format!("{:.3}", speed_max / 2.0);
            text::draw_text(img, x, y, 2, [0, 0, 0], "|v| m/s");
            text::colour_bar(img, (x, y + 30, 24, h), viridis, ["0", &mid, &top], 2);
            y += 30 + h as i64 + 24;
        }
        Coloring::Temperature => {
            let (lo, hi) = temperature_range(scene, state, opts);
            let h = (img.height() as i64 - y - 90).clamp(40, 360) as u32;
            let digits = if hi - lo < 0.1 {
                4
            } else if hi - lo < 10.0 {
                2
            } else {
                1
            };
            let walls = opts.temperature_scale == TemperatureScale::Walls;
            let labels = if walls {
                let top = opts.scaled_top;
                ["0".to_owned(), format!("{}", 0.5 * top), format!("{top}")]
            } else {
                [
                    format!("{lo:.digits$}"),
                    format!("{:.digits$}", 0.5 * (lo + hi)),
                    format!("{hi:.digits$}"),
                ]
            };
            if walls {
                text::draw_text(img, x, y - 4, 2, [0, 0, 0], "T scaled");
                text::draw_text(img, x, y + 14, 1, [0, 0, 0], "(T-T0)/(Tw-T0)");
            } else {
                text::draw_text(img, x, y, 2, [0, 0, 0], "T [K]");
            }
            text::colour_bar(
                img,
                (x, y + 30, 24, h),
                viridis,
                [&labels[0], &labels[1], &labels[2]],
                2,
            );
            y += 30 + h as i64 + 24;
        }
        Coloring::Orientation => {
            for (k, name) in ["face A (+z)", "face B (-z)"].iter().enumerate() {
                text::fill(img, x, y, 18, 18, JANUS_COLOURS[k]);
                text::draw_text(img, x + 26, y + 1, 2, [0, 0, 0], name);
                y += 28;
            }
        }
    }
    if opts.show_walls && state.particles.len() > state.particles.n_free {
        text::fill(img, x, y, 18, 18, WALL_COLOUR);
        text::draw_text(img, x + 26, y + 1, 2, [0, 0, 0], "wall");
    }
}
