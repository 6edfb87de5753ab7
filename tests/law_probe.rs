//! Every branch of the WGSL contact law against its Rust twin, one contact state at a time.
//!
//! Contact states come from driving single contacts through loading, plastic flow, unloading,
//! reloading, a neck held at negative overlap and its break, with slow tangential creep (load
//! reversals, micro-slip) or fast slip (peeling, sliding), evolved by the f64 Rust law. Each
//! state is rounded to what the GPU stores (f32 pair constants, packed f32 history) and then
//! evaluated by both: `contact_force` in WGSL through the law-probe kernel
//! (`tests/shaders/law_probe.wgsl`) and `kiln::laws::contact_force` in f64 on the same rounded
//! inputs. The test fails if any branch is never visited.

mod common;

use encase::ShaderType;
use glam::{DVec3, UVec4, Vec2, Vec4};
use kiln::gpu::kernels::{compose_with_laws, KernelConstants, WORKGROUP_SIZE};
use kiln::gpu::params::{from_storage_bytes, storage_bytes, PairParams, StepParams};
use kiln::gpu::readback::read_buffer;
use kiln::laws::history::{pack_history, unpack_history, ContactHistory, PackedHistory};
use kiln::laws::{contact_force, ContactGeometry, ContactOutput};
use kiln::materials::{Material, Pair};
use wgpu::util::DeviceExt;

/// `ProbeCase` of `tests/shaders/law_probe.wgsl`.
#[derive(Clone, Copy, Debug, ShaderType)]
struct ProbeCase {
    normal_overlap: Vec4,
    velocity_r_star: Vec4,
    hist_a: Vec4,
    hist_b: UVec4,
    hist_c: Vec4,
    dt: Vec4,
    pair: PairParams,
}

/// `ProbeResult` of the same.
#[derive(Clone, Copy, Debug, Default, ShaderType)]
struct ProbeResult {
    force_radius: Vec4,
    torque_open: Vec4,
    hist_a: Vec4,
    hist_b: UVec4,
    hist_c: Vec4,
    heat: Vec4,
}

const PROBE: &str = include_str!("shaders/law_probe.wgsl");
const R_STAR: f64 = 5.0e-5; // two 100 µm spheres
const DT: f64 = 2.0e-9;

/// One contact state and the f64 law's verdict on it.
struct State {
    family: usize,
    case: ProbeCase,
    geo: ContactGeometry,
    history: ContactHistory,
}

/// A pair of the probe: quartz-like spheres, optionally yielding, adhering, damped, heated.
struct Family {
    pair: PairParams,
    /// Peak overlap of its trajectory and the overlap it is pulled apart to [m].
    peak: f64,
    end: f64,
    /// Tangential slip per step [m]; reversed halfway when `reverse`.
    slip: f64,
    reverse: bool,
}

fn quartz(yield_stress: Option<f64>, surface_energy: f64, damping: f64, heat: bool) -> Material {
    Material {
        name: "quartz".into(),
        young: 7.0e10,
        poisson: 0.3,
        density: 2650.0,
        friction: 0.35,
        yield_stress,
        damping,
        surface_energy,
        conductivity: heat.then_some(1.4),
        heat_capacity: heat.then_some(800.0),
    }
}

/// The f64 constants the CPU reads for exactly the GPU's f32 ones.
fn pair_of(p: &PairParams) -> Pair {
    Pair {
        e_star: p.e_star as f64,
        g_star: p.g_star as f64,
        mu: p.mu as f64,
        yield_pressure: (p.plastic == 1).then_some(p.yield_pressure as f64),
        damping: p.damping as f64,
        conductance: p.conductance as f64,
        surface_energy: p.surface_energy as f64,
    }
}

fn families() -> Vec<Family> {
    let pair = |m: Material| PairParams::from(&Pair::between(&m, &m));
    let mut out = Vec::new();
    for (slip, reverse) in [(2.0e-10, true), (5.0e-8, false)] {
        // Elastic (Hertz + Walton–Braun), then plastic with damping and heat (Thornton).
        out.push(Family {
            pair: pair(quartz(None, 0.0, 0.0, false)),
            peak: 1.0e-7,
            end: -1.0e-9,
            slip,
            reverse,
        });
        out.push(Family {
            pair: pair(quartz(Some(5.0e8), 0.0, 1.0e-6, true)),
            peak: 1.0e-7,
            end: -1.0e-9,
            slip,
            reverse,
        });
        // Adhesive elastic (JKR, Thornton–Yin), then adhesive plastic, damped, heated
        // (Thornton–Ning). The JKR neck of these spheres breaks near −2.8 nm.
        out.push(Family {
            pair: pair(quartz(None, 0.2, 0.0, false)),
            peak: 2.0e-8,
            end: -6.0e-9,
            slip,
            reverse,
        });
        out.push(Family {
            pair: pair(quartz(Some(5.0e8), 0.2, 1.0e-6, true)),
            peak: 1.0e-7,
            end: -6.0e-9,
            slip,
            reverse,
        });
    }
    out
}

/// Overlap along a family's trajectory: touch, load to the peak, unload to 40 %, reload to
/// 80 %, then pull apart to `end` (each leg 30 steps).
fn overlap_path(f: &Family) -> Vec<f64> {
    let points = [1.0e-12, f.peak, 0.4 * f.peak, 0.8 * f.peak, f.end];
    let mut out = Vec::new();
    for w in points.windows(2) {
        for k in 0..30 {
            out.push(w[0] + (w[1] - w[0]) * k as f64 / 30.0);
        }
    }
    out.push(f.end);
    out
}

fn states() -> Vec<State> {
    let mut out = Vec::new();
    for (family, f) in families().iter().enumerate() {
        let pair = pair_of(&f.pair);
        // A normal off the axes, and a tangent perpendicular to it.
        let n = DVec3::new(0.3, -0.5, 0.81).normalize();
        let t = n.cross(DVec3::Z).normalize();
        let path = overlap_path(f);
        let mut history = ContactHistory::default();
        for k in 0..path.len() - 1 {
            let eta = path[k];
            let approach = (path[k + 1] - eta) / DT;
            let sign = if f.reverse && k >= path.len() / 3 {
                -1.0
            } else {
                1.0
            };
            let velocity = n * approach + t * (sign * f.slip / DT);
            let packed = pack_history(&history, k as u32);
            // Round to what the GPU holds, then let the f64 law evolve the contact.
            let v32 = velocity.as_vec3();
            let n32 = n.as_vec3();
            let case = ProbeCase {
                normal_overlap: n32.extend(eta as f32),
                velocity_r_star: v32.extend(R_STAR as f32),
                hist_a: Vec4::from_array(packed.a),
                hist_b: UVec4::from_array(packed.b),
                hist_c: Vec2::from_array(packed.c).extend(0.0).extend(0.0),
                dt: Vec4::new(DT as f32, 0.0, 0.0, 0.0),
                pair: f.pair,
            };
            let geo = ContactGeometry {
                normal: n32.as_dvec3(),
                overlap: eta as f32 as f64,
                r_star: R_STAR as f32 as f64,
                relative_velocity: v32.as_dvec3(),
            };
            let rounded = unpack_history(&packed);
            out.push(State {
                family,
                case,
                geo,
                history: rounded,
            });
            let (result, next) = contact_force(&geo, &pair, &rounded, DT as f32 as f64);
            history = if result.open {
                next
            } else {
                ContactHistory::default()
            };
        }
    }
    out
}

fn run_probe(
    ctx: &kiln::gpu::GpuContext,
    constants: KernelConstants,
    cases: &[ProbeCase],
) -> Vec<ProbeResult> {
    let device = &ctx.device;
    let source = compose_with_laws("law_probe", constants, PROBE);
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("law_probe"),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    });
    let storage = |read_only| wgpu::BindingType::Buffer {
        ty: wgpu::BufferBindingType::Storage { read_only },
        has_dynamic_offset: false,
        min_binding_size: None,
    };
    let entry = |binding, ty| wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty,
        count: None,
    };
    let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("law_probe"),
        entries: &[entry(0, storage(true)), entry(1, storage(false))],
    });
    let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("law_probe"),
        bind_group_layouts: &[Some(&layout)],
        immediate_size: 0,
    });
    let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some("law_probe"),
        layout: Some(&pipeline_layout),
        module: &module,
        entry_point: Some("law_probe"),
        compilation_options: Default::default(),
        cache: None,
    });
    let input = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("cases"),
        contents: &storage_bytes(cases),
        usage: wgpu::BufferUsages::STORAGE,
    });
    let size = cases.len() as u64 * ProbeResult::min_size().get();
    let output = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("results"),
        size,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    });
    let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("law_probe"),
        layout: &layout,
        entries: &[
            wgpu::BindGroupEntry {
                binding: 0,
                resource: input.as_entire_binding(),
            },
            wgpu::BindGroupEntry {
                binding: 1,
                resource: output.as_entire_binding(),
            },
        ],
    });
    let mut encoder = device.create_command_encoder(&Default::default());
    {
        let mut pass = encoder.begin_compute_pass(&Default::default());
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &group, &[]);
        pass.dispatch_workgroups((cases.len() as u32).div_ceil(WORKGROUP_SIZE), 1, 1);
    }
    ctx.queue.submit([encoder.finish()]);
    let bytes = read_buffer(ctx, &output, 0, size).expect("probe readback");
    from_storage_bytes::<Vec<ProbeResult>>(&bytes).expect("probe results")
}

/// Which branches of the laws a state takes, judged from the f64 law's result.
fn branches(
    s: &State,
    out: &ContactOutput,
    next: &ContactHistory,
    pair: &Pair,
) -> Vec<&'static str> {
    let mut b = Vec::new();
    let adhesive = pair.surface_energy > 0.0;
    let h = &s.history.normal;
    let eta = s.geo.overlap;
    if !out.open {
        b.push(if adhesive && h.contact_radius > 0.0 {
            "broken neck"
        } else {
            "apart"
        });
        return b;
    }
    let yielded = if adhesive {
        next.normal.yield_radius > 0.0
    } else {
        pair.yield_pressure
            .is_some_and(|p| eta > kiln::laws::normal::yield_overlap(pair.e_star, s.geo.r_star, p))
            || (pair.yield_pressure.is_some() && h.eta_max > eta)
    };
    match (yielded, eta >= h.eta_max) {
        (false, _) => b.push("elastic"),
        (true, true) => b.push("plastic loading"),
        (true, false) => b.push("unloading/reloading"),
    }
    if adhesive && eta < 0.0 && out.contact_radius > 0.0 {
        b.push("neck at negative overlap");
    }
    if adhesive && out.contact_radius == 0.0 {
        b.push("yielded and apart");
    }
    if next.peeled {
        b.push("peeled");
    }
    // Sliding: the tangential force sits at its Coulomb limit, μF_n (eq. 2.10) or, once
    // peeled, Thornton's μ(F_n + 2F_c) (eq. 2.31); judged on undamped pairs, where F_n is the
    // law's normal force.
    let ft = next.tangential.force.length();
    let normal_force = -out.force.dot(s.geo.normal);
    if pair.damping == 0.0 && ft > 0.0 {
        let limit = if adhesive {
            let f_c = kiln::laws::adhesion::pull_off_force(pair.surface_energy, s.geo.r_star);
            next.peeled.then_some(pair.mu * (normal_force + 2.0 * f_c))
        } else {
            Some(pair.mu * normal_force)
        };
        if limit.is_some_and(|l| ft >= 0.999 * l) {
            b.push(if adhesive {
                "adhesive sliding"
            } else {
                "sliding"
            });
        }
    }
    if pair.conductance > 0.0 {
        b.push("heat");
    }
    b
}

#[test]
fn wgsl_contact_law_matches_rust_on_every_branch() {
    let ctx = common::gpu();
    let states = states();
    let cases: Vec<ProbeCase> = states.iter().map(|s| s.case).collect();
    let all = KernelConstants {
        plastic: true,
        damping: true,
        heat: true,
        companion: true,
        adhesion: true,
        orientation: false,
        janus: false,
        planes: 0,
    };
    let gpu = run_probe(&ctx, all, &cases);
    let fams = families();
    // Scales of each family: the largest force and contact radius its contact reaches, and the
    // adhesive pull-off force.
    let mut force_scale = vec![0.0f64; fams.len()];
    let mut radius_scale = vec![0.0f64; fams.len()];
    let mut cpu = Vec::new();
    for s in &states {
        let pair = pair_of(&fams[s.family].pair);
        let (out, next) = contact_force(&s.geo, &pair, &s.history, DT as f32 as f64);
        let pull_off = kiln::laws::adhesion::pull_off_force(pair.surface_energy, R_STAR);
        force_scale[s.family] = force_scale[s.family].max(out.force.length()).max(pull_off);
        radius_scale[s.family] = radius_scale[s.family].max(out.contact_radius);
        cpu.push((pair, out, next));
    }
    let mut seen = std::collections::BTreeMap::new();
    let (mut worst_force, mut worst_radius, mut worst_history) = (0.0f64, 0.0f64, 0.0f64);
    let mut worst_step = 0.0f64;
    for (k, (s, (pair, out, next))) in states.iter().zip(&cpu).enumerate() {
        for b in branches(s, out, next, pair) {
            *seen.entry(b).or_insert(0) += 1;
        }
        let g = &gpu[k];
        let what = || {
            format!(
                "state {k} of family {} (overlap {:e}, history {:?})",
                s.family, s.geo.overlap, s.history
            )
        };
        assert_eq!(
            g.torque_open[3] == 1.0,
            out.open,
            "open differs: {}",
            what()
        );
        let (fs, rs) = (force_scale[s.family], radius_scale[s.family]);
        let gf = DVec3::new(
            g.force_radius[0] as f64,
            g.force_radius[1] as f64,
            g.force_radius[2] as f64,
        );
        let gt = DVec3::new(
            g.torque_open[0] as f64,
            g.torque_open[1] as f64,
            g.torque_open[2] as f64,
        );
        let e_force = (gf - out.force)
            .length()
            .max((gt - out.torque_per_lever).length())
            / fs;
        let e_radius = (g.force_radius[3] as f64 - out.contact_radius).abs() / rs;
        worst_force = worst_force.max(e_force);
        // The tangential spring moves by a small increment per step: judge its new force
        // against that increment, so that an error in the spring's stiffness shows.
        let old_t =
            kiln::laws::tangential::project_tangential(s.history.tangential.force, s.geo.normal);
        let new_t = next.tangential.force;
        let got_t = DVec3::new(g.hist_a[0] as f64, g.hist_a[1] as f64, g.hist_a[2] as f64);
        let e_step = (got_t - new_t).length()
            / ((new_t - old_t).length()
                + STEP_FLOOR * (new_t.length() + old_t.length())
                + 1e-9 * fs);
        worst_step = worst_step.max(e_step);
        assert!(e_step < STEP_TOLERANCE, "tangential increment differs by {e_step:e} of itself: GPU {got_t:?}, CPU {new_t:?} from {old_t:?}; {}", what());
        worst_radius = worst_radius.max(e_radius);
        assert!(
            e_force < FORCE_TOLERANCE,
            "force differs by {e_force:e} of the scale: GPU {gf:?}, CPU {:?}; {}",
            out.force,
            what()
        );
        assert!(
            e_radius < RADIUS_TOLERANCE,
            "contact radius differs by {e_radius:e}: GPU {}, CPU {}; {}",
            g.force_radius[3],
            out.contact_radius,
            what()
        );
        if out.open {
            let heat = kiln::laws::contact::contact_conductance(pair, out.contact_radius);
            assert!(
                (g.heat[0] as f64 - heat).abs() <= RADIUS_TOLERANCE * pair.conductance * rs,
                "conductance {} vs {heat}; {}",
                g.heat[0],
                what()
            );
        }
        // The new history, packed alike: flags and age exactly, forces on the force scale,
        // lengths on the radius and overlap scales.
        let want = pack_history(
            next,
            kiln::laws::history::history_age(s.case.hist_b.to_array()) + 1,
        );
        let got = PackedHistory {
            a: g.hist_a.to_array(),
            b: g.hist_b.to_array(),
            c: g.hist_c.truncate().truncate().to_array(),
        };
        let c = if pair.surface_energy > 0.0 {
            want.c
        } else {
            got.c
        };
        assert_eq!(got.b[1], want.b[1], "flags or age differ; {}", what());
        let peak = fams[s.family].peak;
        let scaled = [
            (got.a[0], want.a[0], fs),
            (got.a[1], want.a[1], fs),
            (got.a[2], want.a[2], fs),
            (got.a[3], want.a[3], fs),
            (bits(got.b[0]), bits(want.b[0]), peak),
            (bits(got.b[2]), bits(want.b[2]), rs),
            (bits(got.b[3]), bits(want.b[3]), fs),
            (got.c[0], c[0], rs),
            (got.c[1], c[1], rs),
        ];
        for (i, (gv, wv, scale)) in scaled.into_iter().enumerate() {
            let e = (gv as f64 - wv as f64).abs() / scale;
            worst_history = worst_history.max(e);
            assert!(
                e < FORCE_TOLERANCE,
                "history field {i} differs by {e:e}: GPU {gv}, CPU {wv}; {}",
                what()
            );
        }
    }
    println!("{} states; worst differences on the family scales: force {worst_force:.1e}, radius {worst_radius:.1e}, history {worst_history:.1e}; of the tangential increment {worst_step:.1e}; branches {seen:?}", states.len());
    for branch in [
        "elastic",
        "plastic loading",
        "unloading/reloading",
        "neck at negative overlap",
        "broken neck",
        "yielded and apart",
        "peeled",
        "sliding",
        "adhesive sliding",
        "heat",
        "apart",
    ] {
        assert!(
            seen.contains_key(branch),
            "no state visits the branch \"{branch}\": {seen:?}"
        );
    }

    // The production kernels of a plain elastic scene compile the optional models out: the
    // elastic families must give the same answers without them.
    let plain = KernelConstants::default();
    let elastic: Vec<usize> = (0..states.len())
        .filter(|&k| {
            let p = &fams[states[k].family].pair;
            p.plastic == 0 && p.surface_energy == 0.0 && p.damping == 0.0 && p.conductance == 0.0
        })
        .collect();
    assert!(!elastic.is_empty());
    let subset: Vec<ProbeCase> = elastic.iter().map(|&k| cases[k]).collect();
    let lean = run_probe(&ctx, plain, &subset);
    for (r, &k) in lean.iter().zip(&elastic) {
        assert_eq!(
            r.force_radius, gpu[k].force_radius,
            "state {k}: the compiled-out kernel differs"
        );
        assert_eq!(r.hist_a, gpu[k].hist_a, "state {k}");
        assert_eq!(r.hist_b, gpu[k].hist_b, "state {k}");
    }
}

/// Largest difference of a force, torque or history value, as a fraction of the family's scale
/// (force: its peak force or pull-off force; overlap: its peak). f32 carries 6e-8 relative;
/// measured here: 3e-7 for forces, 1.1e-7 for histories. The bound leaves a factor of 30 for
/// other devices' `pow`/`sqrt` (WGSL allows a few ulps) and the subtractions of nearly equal
/// quantities in the laws (unloading η − η_p, the JKR overlap near the neck).
const FORCE_TOLERANCE: f64 = 1.0e-5;
/// The tangential force's difference as a fraction of its step increment; the increment is
/// computed as new − old, which in f32 carries 6e-8 of the force itself (`STEP_FLOOR` allows
/// 16 ulps of it).
const STEP_TOLERANCE: f64 = 1.0e-3;
const STEP_FLOOR: f64 = 1.0e-6;
/// Largest difference of a contact radius as a fraction of the family's largest radius
/// (measured 1.4e-6: the JKR radius comes from 12 Newton steps on δ(a)).
const RADIUS_TOLERANCE: f64 = 3.0e-5;

#[test]
fn history_packing_is_its_own_inverse() {
    // Every field survives a pack/unpack round trip exactly when it is f32-representable.
    let r = |x: f64| x as f32 as f64;
    let h = ContactHistory {
        normal: kiln::laws::normal::NormalHistory {
            eta_max: r(1.5e-8),
            contact_radius: r(2.25e-6),
            plastic_force: 0.125,
            plastic_radius: r(3.0e-6),
            yield_radius: r(1.0e-6),
        },
        peeled: true,
        tangential: kiln::laws::tangential::TangentialState {
            force: DVec3::new(0.5, -0.25, 0.0625),
            reversal: -0.75,
            increasing: true,
        },
        faces: [kiln::materials::Face::B, kiln::materials::Face::A],
    };
    let packed = pack_history(&h, 7);
    assert_eq!(unpack_history(&packed), h);
    assert_eq!(kiln::laws::history::history_age(packed.b), 7, "age");
    assert_eq!(packed.b[1] & 15, 7, "increasing, peeled, owner on face B");
    assert!(kiln::laws::history::history_is_open(packed.b));
    assert!(!kiln::laws::history::history_is_open(
        pack_history(&ContactHistory::default(), 0).b
    ));
    // Ages share the word with the flags exactly, past f32's 2^24, and stop at the limit.
    let old = pack_history(&h, (1 << 24) + 1);
    assert_eq!(kiln::laws::history::history_age(old.b), (1 << 24) + 1);
    assert_eq!(unpack_history(&old), h);
    let ancient = pack_history(&h, u32::MAX);
    assert_eq!(
        kiln::laws::history::history_age(ancient.b),
        kiln::laws::history::AGE_LIMIT
    );
    assert_eq!(unpack_history(&ancient), h);
    let _ = StepParams::default();
}

/// The float a packed history's `b` word holds.
fn bits(x: u32) -> f32 {
    f32::from_bits(x)
}
