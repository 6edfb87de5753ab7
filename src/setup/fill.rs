//! The initial bed: a jittered hexagonal lattice inside the container, the lowest sites
//! taken first, then species assigned by the scene's arrangement.

use glam::{DQuat, DVec3};

use super::walls::wall_centres;
use super::SplitMix;
use crate::scene::{Arrangement, Container, Scene, Shape};
use crate::state::Particles;

/// Why a fill could not be built.
#[derive(Debug, thiserror::Error)]
pub enum FillError {
    #[error("the container holds only {sites} lattice sites but fill.level asks for {wanted} particles; lower fill.level or enlarge the container")]
    TooFull { sites: usize, wanted: usize },
    #[error("random placement found room for only {placed} of {wanted} particles (random sequential addition jams near a solid fraction of 0.38); lower fill.level or use placement = \"lattice\"")]
    RandomTooFull { placed: usize, wanted: usize },
    #[error("packing refused: {0}")]
    Packing(#[from] super::packing::PackingError),
    #[error("wall \"{wall}\" starts inside the bed: it overlaps free particle {particle} by {percent:.1} % of its radius (at most {limit} %); move the wall or lower fill.level")]
    WallInsideBed {
        wall: String,
        particle: usize,
        percent: f64,
        limit: f64,
    },
}

/// Volume of the container's interior [m³].
fn container_volume(container: &Container) -> f64 {
    match *container {
        Container::Tumbler {
            shape,
            diameter,
            length,
            ..
        } => shape.area(diameter) * length,
        Container::Box {
            width,
            height,
            length,
            ..
        }
        | Container::Hopper {
            width,
            height,
            length,
            ..
        } => width * height * length,
        Container::Collision { .. } => 0.0,
    }
}

/// Refuses a bed that a planar wall cuts at time 0 (an overlap beyond the packing tolerance).
fn check_planes(scene: &Scene, p: &Particles) -> Result<(), FillError> {
    use super::packing::MAX_IMPORT_OVERLAP;
    for plane in &scene.planes {
        let pose = plane.pose(0.0);
        for i in 0..p.n_free {
            let rel = p.position[i] - pose.point;
            let Some(g) =
                crate::laws::plane::plane_contact(rel, pose.normal, pose.rectangle, p.radius[i])
            else {
                continue;
            };
            if g.overlap > MAX_IMPORT_OVERLAP * p.radius[i] {
                return Err(FillError::WallInsideBed {
                    wall: plane.name.clone(),
                    particle: i,
                    percent: 100.0 * g.overlap / p.radius[i],
                    limit: 100.0 * MAX_IMPORT_OVERLAP,
                });
            }
        }
    }
    Ok(())
}

/// How many free and wall particles the scene's fill will build, counted without building them
/// (for the memory estimate before anything is allocated); the free count is `None` for a
/// packing file other than CSV.
pub fn planned_counts(scene: &Scene) -> (Option<usize>, usize) {
    let d = 2.0 * scene.max_radius();
    let walls = match scene.container {
        Container::Tumbler {
            shape,
            diameter,
            length,
            ..
        } => {
            let perimeter = match shape {
                Shape::Circle => std::f64::consts::PI * diameter,
                Shape::Square => 4.0 * diameter,
                Shape::Ellipse { aspect } => {
                    // Ramanujan's approximation.
                    let (a, b) = (diameter / 2.0, aspect * diameter / 2.0);
                    std::f64::consts::PI * (3.0 * (a + b) - ((3.0 * a + b) * (a + 3.0 * b)).sqrt())
                }
            };
            (perimeter / d).floor().max(3.0) * (length / d).round().max(1.0)
        }
        Container::Box {
            width,
            height,
            length,
            ..
        } => {
            let n = |x: f64| (x / d).round().max(1.0);
            n(length) * (n(width) + 2.0 * n(height))
        }
        Container::Hopper { .. } | Container::Collision { .. } => 0.0,
    };
    let free = match &scene.fill.file {
        Some(path)
            if path
                .extension()
                .is_some_and(|e| e.eq_ignore_ascii_case("csv")) =>
        {
            std::fs::read_to_string(path).ok().map(|t| {
                t.lines()
                    .filter(|l| !l.trim().is_empty())
                    .count()
                    .saturating_sub(1)
            })
        }
        Some(_) => None,
        None => Some(match scene.container {
            Container::Collision { .. } => 2,
            ref c => planned_species_counts(scene, c).iter().sum(),
        }),
    };
    (free, walls.min(usize::MAX as f64) as usize)
}

/// Builds the initial particles of a scene (free particles at rest, then wall particles).
/// The diameter of the largest species with particles in the bed.
fn present_diameter(scene: &Scene) -> f64 {
    2.0 * scene
        .species
        .iter()
        .filter(|s| s.share > 0.0)
        .map(|s| s.radius)
        .fold(0.0, f64::max)
}

pub fn initial_particles(scene: &Scene) -> Result<Particles, FillError> {
    let r_max = scene.max_radius();
    let wall_body = scene.species.len() as u32;
    let packed = match &scene.fill.file {
        Some(path) => Some(super::packing::read_packing(scene, path)?),
        None => None,
    };
    let (free, species) = match (&packed, &scene.container) {
        (Some(packed), _) => (
            packed.particles.iter().map(|p| p.position).collect(),
            packed.particles.iter().map(|p| p.species).collect(),
        ),
        (None, &Container::Collision { speed, angle, gap }) => {
            let mut pair = collision_pair(scene, speed, angle, gap);
            initial_orientations(scene, &mut pair);
            pair.start_companion(scene);
            return Ok(pair);
        }
        // Spaced for the largest species the bed has (a species with a share of zero has none).
        (None, c) if scene.fill.random => random_fill(scene, c, present_diameter(scene))?,
        (None, c) => lattice_fill(scene, c, present_diameter(scene))?,
    };
    // A turned drum's state keeps its walls where they stood (its angle 0 from now on).
    let walls = packed
        .as_ref()
        .and_then(|p| p.walls.clone())
        .unwrap_or_else(|| wall_centres(scene));
    let n_free = free.len();
    let mut radius: Vec<f64> = species
        .iter()
        .map(|&s| scene.species[s as usize].radius)
        .collect();
    radius.extend(std::iter::repeat_n(r_max, walls.len()));
    let mut body = species;
    body.extend(std::iter::repeat_n(wall_body, walls.len()));
    let mut position = free;
    position.extend(walls.iter().copied());
    let n = position.len();
    let temperature = match &scene.heat {
        Some(h) => (0..n)
            .map(|i| {
                if i < n_free {
                    scene.species[body[i] as usize].initial_temperature
                } else {
                    h.wall_temperature.unwrap_or(h.initial_temperature)
                }
            })
            .collect(),
        None => Vec::new(),
    };
    let mut particles = Particles {
        n_free,
        position,
        velocity: vec![DVec3::ZERO; n],
        omega: vec![DVec3::ZERO; n],
        orientation: vec![DQuat::IDENTITY; n],
        radius,
        body,
        wall_reference: walls,
        temperature,
        temperature_pending: Vec::new(),
        companion_temperature: Vec::new(),
        companion_temperature_pending: Vec::new(),
    };
    check_planes(scene, &particles)?;
    initial_orientations(scene, &mut particles);
    for (i, p) in packed.iter().flat_map(|p| &p.particles).enumerate() {
        particles.velocity[i] = p.velocity;
        particles.omega[i] = p.omega;
        if let Some(q) = p.orientation {
            particles.orientation[i] = q;
        }
        if let (Some(t), false) = (p.temperature, particles.temperature.is_empty()) {
            particles.temperature[i] = t;
        }
    }
    particles.start_companion(scene);
    Ok(particles)
}

/// The cross-section's bounding box (z = 0) and the periodic length of a container that is
/// filled.
fn fill_bounds(container: &Container) -> (DVec3, DVec3, f64) {
    match *container {
        Container::Tumbler {
            diameter, length, ..
        } => (
            DVec3::new(-diameter / 2.0, -diameter / 2.0, 0.0),
            DVec3::new(diameter / 2.0, diameter / 2.0, 0.0),
            length,
        ),
        Container::Box {
            width,
            height,
            length,
            ..
        } => (
            DVec3::new(-width / 2.0, 0.0, 0.0),
            DVec3::new(width / 2.0, height, 0.0),
            length,
        ),
        Container::Hopper {
            width,
            height,
            length,
            ..
        } => (DVec3::ZERO, DVec3::new(width, height, 0.0), length),
        Container::Collision { .. } => unreachable!("collision rigs are not filled"),
    }
}

/// Janus particles' orientations: face A towards the species' `axis`, or uniformly random
/// (Shoemake's method, seeded by the fill's seed apart from the placement's stream). Plain
/// particles keep the identity.
fn initial_orientations(scene: &Scene, particles: &mut Particles) {
    let mut rng = SplitMix(scene.fill.seed ^ 0x4A41_4E55_535F_5154);
    let mut unit = || 0.5 * (rng.symmetric() + 1.0);
    let tau = std::f64::consts::TAU;
    for i in 0..particles.n_free {
        let Some(janus) = &scene.species[particles.body[i] as usize].janus else {
            continue;
        };
        let (u1, u2, u3) = (unit(), unit(), unit());
        particles.orientation[i] = match janus.axis {
            Some(axis) => DQuat::from_rotation_arc(DVec3::Z, axis),
            None => {
                let (a, b) = ((1.0 - u1).sqrt(), u1.sqrt());
                DQuat::from_xyzw(
                    a * (tau * u2).sin(),
                    a * (tau * u2).cos(),
                    b * (tau * u3).sin(),
                    b * (tau * u3).cos(),
                )
                .normalize()
            }
        };
    }
}

/// Attempts at a random site per particle before the container counts as full.
const RANDOM_ATTEMPTS: usize = 2000;

/// Random sequential addition over the whole container: the particles of every species,
/// largest first, each at the first random site (uniform in the container's bounds, inside it
/// and clear of the planar walls with its radius to spare) that overlaps none placed before; then shuffled so that the
/// particle order carries no species pattern. A mixed start, meant to be poured and settled.
fn random_fill(
    scene: &Scene,
    container: &Container,
    d: f64,
) -> Result<(Vec<DVec3>, Vec<u32>), FillError> {
    use std::collections::HashMap;
    let counts = planned_species_counts(scene, container);
    let wanted: usize = counts.iter().sum();
    let (lo, hi, length) = fill_bounds(container);
    let mut order: Vec<u32> = counts
        .iter()
        .enumerate()
        .flat_map(|(s, &n)| std::iter::repeat_n(s as u32, n))
        .collect();
    let radius = |s: u32| scene.species[s as usize].radius;
    order.sort_by(|a, b| radius(*b).total_cmp(&radius(*a)));
    // Cells one largest diameter wide: every neighbour within reach is in the 27 around.
    let key = |p: DVec3| {
        (
            (p.x / d).floor() as i64,
            (p.y / d).floor() as i64,
            (p.z / d).floor() as i64,
        )
    };
    let nz = ((length / d).floor() as i64).max(1);
    let mut rng = SplitMix(scene.fill.seed);
    let unit = |rng: &mut SplitMix| 0.5 * (rng.symmetric() + 1.0);
    let mut cells: HashMap<(i64, i64, i64), Vec<(DVec3, f64)>> = HashMap::new();
    let mut placed: Vec<(DVec3, u32)> = Vec::with_capacity(wanted);
    let walls: Vec<_> = scene.planes.iter().map(|w| w.pose(0.0)).collect();
    'particles: for &s in &order {
        let r = radius(s);
        for _ in 0..RANDOM_ATTEMPTS {
            let p = DVec3::new(
                lo.x + unit(&mut rng) * (hi.x - lo.x),
                lo.y + unit(&mut rng) * (hi.y - lo.y),
                unit(&mut rng) * length,
            );
            if !container.contains(p, 1.05 * r) {
                continue;
            }
            // Poured grains start clear of the planar walls too.
            let touches_wall = walls.iter().any(|w| {
                crate::laws::plane::plane_contact(p - w.point, w.normal, w.rectangle, 1.05 * r)
                    .is_some_and(|g| g.overlap > 0.0)
            });
            if touches_wall {
                continue;
            }
            let (cx, cy, cz) = key(p);
            let clear = (-1..=1).all(|dx| {
                (-1..=1).all(|dy| {
                    (-1..=1).all(|dz| {
                        let z = (cz + dz).rem_euclid(nz);
                        cells.get(&(cx + dx, cy + dy, z)).is_none_or(|list| {
                            list.iter().all(|&(q, rq)| {
                                let mut sep = q - p;
                                sep.z -= length * (sep.z / length).round();
                                sep.length() >= 1.01 * (r + rq)
                            })
                        })
                    })
                })
            });
            if clear {
                cells
                    .entry((cx, cy, cz.rem_euclid(nz)))
                    .or_default()
                    .push((p, r));
                placed.push((p, s));
                continue 'particles;
            }
        }
        return Err(FillError::RandomTooFull {
            placed: placed.len(),
            wanted,
        });
    }
    // Fisher–Yates with the fill's generator.
    for i in (1..placed.len()).rev() {
        let j = (rng.next_u64() % (i as u64 + 1)) as usize;
        placed.swap(i, j);
    }
    Ok(placed.into_iter().unzip())
}

/// Particles of each species the fill level asks for: level × volume × packing over the
/// particle volume, by volume share.
fn planned_species_counts(scene: &Scene, container: &Container) -> Vec<usize> {
    let vol = |r: f64| 4.0 / 3.0 * std::f64::consts::PI * r.powi(3);
    let bed_volume = scene.fill.level * container_volume(container) * scene.fill.packing;
    scene
        .species
        .iter()
        .map(|s| (bed_volume * s.share / vol(s.radius)).round() as usize)
        .collect()
}

/// The lattice fill: a jittered hexagonal lattice of spacing 1.05 d, lowest sites first, its
/// species handed out by the arrangement. A left/right start of species of different sizes
/// lays each plain species on a lattice of its own size in its own band of x (species 0
/// leftmost, bands by cumulative volume share), so that a bed of many small particles beside
/// few large ones is as dense as either alone (the reference's segregated starts, chapters
/// 3–4); Janus species are dispersed through the bands they fit.
fn lattice_fill(
    scene: &Scene,
    container: &Container,
    d: f64,
) -> Result<(Vec<DVec3>, Vec<u32>), FillError> {
    let (lo, hi, _) = fill_bounds(container);
    let counts = planned_species_counts(scene, container);
    let wanted: usize = counts.iter().sum();
    let sizes_differ = scene
        .species
        .iter()
        .zip(&counts)
        .filter(|(_, &n)| n > 0)
        .any(|(s, _)| (2.0 * s.radius - d).abs() > 1e-9 * d);
    if scene.fill.arrangement == Arrangement::LeftRight && sizes_differ {
        // Band edges: x-quantiles, at the cumulative volume shares, of the bed the same volume
        // would make on the largest species' lattice, so each band holds its share of the bed.
        let r_max = 0.5 * d;
        let bed: f64 = counts
            .iter()
            .zip(&scene.species)
            .map(|(&n, s)| n as f64 * (s.radius / r_max).powi(3))
            .sum();
        let mut xs: Vec<f64> = lattice_sites(container, d)
            .into_iter()
            .take(bed.ceil() as usize)
            .map(|p| p.x)
            .collect();
        xs.sort_by(f64::total_cmp);
        let quantile = |q: f64| {
            if q <= 0.0 || xs.is_empty() {
                lo.x
            } else if q >= 1.0 {
                hi.x
            } else {
                xs[((q * xs.len() as f64) as usize).min(xs.len() - 1)]
            }
        };
        // Janus species are helpers, dispersed through the bands of the plain species (the
        // reference segregates the binary pair left/right; a helper band would start as one
        // bonded cluster): each band takes a share of the helpers on sites of its own lattice
        // they fit (a helper no larger than the band's particles).
        let helper = |s: usize| scene.species[s].janus.is_some();
        let plain_share: f64 = (0..counts.len())
            .filter(|&s| !helper(s))
            .map(|s| scene.species[s].share)
            .sum();
        let mut extra = vec![Vec::new(); counts.len()];
        for j in (0..counts.len()).filter(|&s| helper(s) && counts[s] > 0) {
            let rj = scene.species[j].radius;
            let hosts: Vec<usize> = (0..counts.len())
                .filter(|&s| !helper(s) && counts[s] > 0)
                .filter(|&s| scene.species[s].radius >= rj * (1.0 - 1e-9))
                .collect();
            let host_share: f64 = hosts.iter().map(|&s| scene.species[s].share).sum();
            if hosts.is_empty() {
                return Err(FillError::TooFull {
                    sites: 0,
                    wanted: counts[j],
                });
            }
            let mut left = counts[j];
            for (k, &s) in hosts.iter().enumerate() {
                let take = if k + 1 == hosts.len() {
                    left
                } else {
                    ((counts[j] as f64 * scene.species[s].share / host_share).round() as usize)
                        .min(left)
                };
                left -= take;
                extra[s].push((j as u32, take));
            }
        }
        let mut rng = SplitMix(scene.fill.seed);
        let (mut sites, mut species) = (Vec::new(), Vec::new());
        let mut from = 0.0;
        for (s, &n) in counts.iter().enumerate() {
            if helper(s) {
                continue;
            }
            let share = scene.species[s].share / plain_share;
            let (x0, x1) = (quantile(from), quantile(from + share));
            from += share;
            let helpers: usize = extra[s].iter().map(|e| e.1).sum();
            let n_band = n + helpers;
            if n_band == 0 {
                continue;
            }
            let ds = 2.0 * scene.species[s].radius;
            let mut band: Vec<DVec3> = lattice_sites(container, ds)
                .into_iter()
                // Half a diameter (and the jitter) clear of the band's edges: no particle
                // reaches into the neighbouring band's lattice.
                .filter(|p| p.x - 0.55 * ds >= x0 && p.x + 0.55 * ds < x1)
                .collect();
            if band.len() < n_band {
                return Err(FillError::TooFull {
                    sites: band.len(),
                    wanted: n_band,
                });
            }
            band.truncate(n_band);
            for p in &mut band {
                p.x += rng.symmetric() * scene.fill.jitter * ds;
                p.y += rng.symmetric() * scene.fill.jitter * ds;
            }
            // The band's species, then its helpers, shuffled over its sites.
            let mut kinds: Vec<u32> = std::iter::repeat_n(s as u32, n)
                .chain(
                    extra[s]
                        .iter()
                        .flat_map(|&(j, k)| std::iter::repeat_n(j, k)),
                )
                .collect();
            for i in (1..kinds.len()).rev().take_while(|_| helpers > 0) {
                let k = (rng.next_u64() % (i as u64 + 1)) as usize;
                kinds.swap(i, k);
            }
            species.extend(kinds);
            sites.extend(band);
        }
        return Ok((sites, species));
    }
    let mut sites = lattice_sites(container, d);
    if sites.len() < wanted {
        return Err(FillError::TooFull {
            sites: sites.len(),
            wanted,
        });
    }
    sites.truncate(wanted);
    let mut rng = SplitMix(scene.fill.seed);
    for p in &mut sites {
        p.x += rng.symmetric() * scene.fill.jitter * d;
        p.y += rng.symmetric() * scene.fill.jitter * d;
    }
    let species = assign_species(scene, &sites, &counts, &mut rng);
    Ok((sites, species))
}

/// Every site of a hexagonal lattice for spheres of diameter `d` inside the container, lowest
/// first: triangular layers in the cross-section (rows a apart along x, a√3/2 apart along y,
/// odd rows shifted by a/2), stacked along z at least a√(2/3) apart, layer k shifted by
/// (k mod p)·(a/2, a/(2√3)): AB (p = 2) or ABC (p = 3) stacking, whichever fits more layers
/// into the period, so the periodic axis closes. Every nearest neighbour is at ≥ a = 1.05 d.
fn lattice_sites(container: &Container, d: f64) -> Vec<DVec3> {
    let (lo, hi, length) = fill_bounds(container);
    let a = 1.05 * d;
    let dz_min = a * (2.0f64 / 3.0).sqrt();
    let (period, n_layers) = [2usize, 3]
        .iter()
        .map(|&p| (p, p * (length / (p as f64 * dz_min)).floor() as usize))
        .max_by_key(|&(p, n)| (n, std::cmp::Reverse(p)))
        .unwrap_or((2, 2));
    let n_layers = n_layers.max(period);
    let dz = length / n_layers as f64;
    let row = a * 3f64.sqrt() / 2.0;

    let n_x = ((hi.x - lo.x) / a).ceil() as i64 + 1;
    let n_y = ((hi.y - lo.y) / row).ceil() as i64 + 1;
    let mut sites = Vec::new();
    for k in 0..n_layers {
        let shift_k = (k % period) as f64;
        let (bx, by) = (shift_k * 0.5 * a, shift_k * a / (2.0 * 3f64.sqrt()));
        let z = (k as f64 + 0.5) * dz;
        for j in -n_y..=n_y {
            let shift = if j.rem_euclid(2) == 1 { 0.5 * a } else { 0.0 };
            for i in -n_x..=n_x {
                let p = DVec3::new(i as f64 * a + shift + bx, j as f64 * row + by, z);
                if p.x >= lo.x
                    && p.x <= hi.x
                    && p.y >= lo.y
                    && p.y <= hi.y
                    && container.contains(p, 0.55 * d)
                {
                    sites.push(p);
                }
            }
        }
    }
    sites.sort_by(|p, q| {
        (p.y, p.x, p.z)
            .partial_cmp(&(q.y, q.x, q.z))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    sites
}

/// Species per site: sites are ordered by the arrangement's key and handed out species by species.
fn assign_species(
    scene: &Scene,
    sites: &[DVec3],
    counts: &[usize],
    rng: &mut SplitMix,
) -> Vec<u32> {
    let mut order: Vec<usize> = (0..sites.len()).collect();
    let key = |i: usize| -> f64 {
        let p = sites[i];
        match scene.fill.arrangement {
            Arrangement::Mixed => 0.0,
            Arrangement::LeftRight => p.x,
            Arrangement::BottomTop => p.y,
            Arrangement::CorePeriphery => {
                let c = sites.iter().fold(DVec3::ZERO, |s, q| s + *q) / sites.len() as f64;
                (p.x - c.x).hypot(p.y - c.y)
            }
        }
    };
    if scene.fill.arrangement == Arrangement::Mixed {
        for k in (1..order.len()).rev() {
            let m = (rng.next_u64() % (k as u64 + 1)) as usize;
            order.swap(k, m);
        }
    } else {
        let keys: Vec<f64> = (0..sites.len()).map(key).collect();
        order.sort_by(|&p, &q| {
            keys[p]
                .partial_cmp(&keys[q])
                .unwrap_or(std::cmp::Ordering::Equal)
                .then(p.cmp(&q))
        });
    }
    let mut species = vec![0u32; sites.len()];
    let mut next = 0;
    for (s, &c) in counts.iter().enumerate() {
        for &site in &order[next..next + c] {
            species[site] = s as u32;
        }
        next += c;
    }
    species
}

/// Two particles approaching along x: the first species on the left, the last on the right,
/// relative velocity at `angle` from the line of centres.
fn collision_pair(scene: &Scene, speed: f64, angle: f64, gap: f64) -> Particles {
    let (s1, s2) = (0u32, scene.species.len() as u32 - 1);
    let (r1, r2) = (scene.species[0].radius, scene.species[s2 as usize].radius);
    let half = 0.5 * (r1 + r2 + gap);
    let v_rel = DVec3::new(angle.cos(), angle.sin(), 0.0) * speed;
    Particles {
        n_free: 2,
        position: vec![DVec3::new(-half, 0.0, 0.0), DVec3::new(half, 0.0, 0.0)],
        velocity: vec![v_rel * 0.5, -v_rel * 0.5],
        omega: vec![DVec3::ZERO; 2],
        orientation: vec![DQuat::IDENTITY; 2],
        radius: vec![r1, r2],
        body: vec![s1, s2],
        wall_reference: Vec::new(),
        temperature: match scene.heat {
            Some(_) => vec![
                scene.species[0].initial_temperature,
                scene.species[s2 as usize].initial_temperature,
            ],
            None => Vec::new(),
        },
        ..Particles::default()
    }
}
