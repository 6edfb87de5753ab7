//! Offscreen rendering: pixels of small known scenes (through lavapipe on CI).

mod common;

use glam::{DQuat, DVec3};
use image::RgbaImage;
use kiln::render::{Coloring, RenderOptions, Renderer, View};
use kiln::state::{Particles, SimState};

const W: u32 = 640;
const H: u32 = 480;
/// The renderer's layout: a title band on top, a legend column on the right.
const TITLE_BAND: u32 = 28;
const LEGEND: u32 = 170;

fn two_species_scene() -> kiln::scene::Scene {
    let text = common::collision_text(0.5, 0.0, None, 0.35, "1.0e-9").replace(
        "[container]",
        "[[species]]\nname = \"q\"\nmaterial = \"quartz\"\nradius = 1.0e-4\n[container]",
    );
    common::scene(&text)
}

/// Two touching spheres on the x axis: species 0 at −r, species 1 at +r.
fn pair_state(orientation: [DQuat; 2], velocity: [DVec3; 2]) -> SimState {
    let r = 1.0e-4;
    SimState {
        step: 0,
        particles: Particles {
            n_free: 2,
            position: vec![DVec3::new(-r, 0.0, 0.0), DVec3::new(r, 0.0, 0.0)],
            velocity: velocity.to_vec(),
            omega: vec![DVec3::ZERO; 2],
            orientation: orientation.to_vec(),
            radius: vec![r, r],
            body: vec![0, 1],
            wall_reference: vec![],
            ..Default::default()
        },
        contacts: vec![],
        plane_contacts: Vec::new(),
        grid: None,
    }
}

fn render(state: &SimState, coloring: Coloring) -> RgbaImage {
    let ctx = common::gpu();
    let opts = RenderOptions {
        width: W,
        height: H,
        coloring,
        view: View::Axial,
        show_walls: true,
        slice_thickness: None,
        field_map: false,
        temperature_scale: kiln::render::TemperatureScale::Bed,
        scaled_top: 1.0,
    };
    Renderer::new(&ctx)
        .render(&ctx, &two_species_scene(), state, &opts)
        .unwrap()
}

/// Pixel at the projected centre of the sphere at x = ±r (the camera frames the pair with a 4 %
/// margin: the sphere centres sit at ±r / (2.08 r) of the half-width).
fn sphere_centre_pixel(img: &RgbaImage, right: bool, dx: i64) -> [u8; 3] {
    let view_w = (W - LEGEND) as f64;
    let cx = view_w / 2.0 * (1.0 + if right { 1.0 } else { -1.0 } / 2.08);
    let cy = TITLE_BAND as f64 + (H - TITLE_BAND) as f64 / 2.0;
    let p = img.get_pixel((cx as i64 + dx) as u32, cy as u32);
    [p[0], p[1], p[2]]
}

#[test]
fn species_colours_land_where_the_particles_are() {
    let img = render(
        &pair_state([DQuat::IDENTITY; 2], [DVec3::ZERO; 2]),
        Coloring::Species,
    );
    assert_eq!((img.width(), img.height()), (W, H));
    let left = sphere_centre_pixel(&img, false, 0);
    let right = sphere_centre_pixel(&img, true, 0);
    // Species 0 is dark blue, species 1 orange (shading scales them, hue survives).
    assert!(
        left[2] > left[0] + 40 && left[2] > left[1],
        "left sphere {left:?} is not blue"
    );
    assert!(
        right[0] > right[2] + 80 && right[0] > right[1],
        "right sphere {right:?} is not orange"
    );
    // Far from both spheres the background stays white.
    let corner = img.get_pixel(5, H - 5);
    assert_eq!([corner[0], corner[1], corner[2]], [255, 255, 255]);
}

#[test]
fn speed_colouring_draws_the_colour_bar() {
    let img = render(
        &pair_state(
            [DQuat::IDENTITY; 2],
            [DVec3::new(0.1, 0.0, 0.0), DVec3::ZERO],
        ),
        Coloring::Speed,
    );
    // The moving sphere shows the top of viridis (yellow), the resting one the bottom (purple).
    let fast = sphere_centre_pixel(&img, false, 0);
    let slow = sphere_centre_pixel(&img, true, 0);
    assert!(
        fast[0] > 150 && fast[1] > 150 && fast[2] < 100,
        "fast sphere {fast:?}"
    );
    assert!(slow[2] > slow[1] && slow[0] < 120, "slow sphere {slow:?}");
    // The bar: 24 px wide at x = view width + 12, from y = title band + 40 downwards,
    // yellow at its top, purple at its bottom.
    let x = W - LEGEND + 12 + 12;
    let top = img.get_pixel(x, TITLE_BAND + 10 + 30 + 2);
    assert!(
        top[0] > 200 && top[1] > 200 && top[2] < 100,
        "bar top {top:?}"
    );
}

#[test]
fn janus_particle_rotated_half_a_turn_swaps_its_faces() {
    // Face axis along +x (a quarter turn about y takes body z to world +x).
    let q = DQuat::from_rotation_y(std::f64::consts::FRAC_PI_2);
    let turned = DQuat::from_rotation_z(std::f64::consts::PI) * q;
    let a = render(&pair_state([q, q], [DVec3::ZERO; 2]), Coloring::Orientation);
    let b = render(
        &pair_state([turned, turned], [DVec3::ZERO; 2]),
        Coloring::Orientation,
    );
    // Sample the left sphere a third of its radius left and right of its centre.
    let off = ((W - LEGEND) as f64 / 2.0 / 2.08 / 3.0) as i64;
    let (al, ar) = (
        sphere_centre_pixel(&a, false, -off),
        sphere_centre_pixel(&a, false, off),
    );
    let (bl, br) = (
        sphere_centre_pixel(&b, false, -off),
        sphere_centre_pixel(&b, false, off),
    );
    let yellow = |p: [u8; 3]| p[0] > 150 && p[1] > 150 && p[2] < 120;
    let blue = |p: [u8; 3]| p[2] as i32 > p[0] as i32 + 40;
    // Axis +x: the right half (normals along +x) is face A (blue), the left face B (yellow).
    assert!(blue(ar) && yellow(al), "before: left {al:?}, right {ar:?}");
    assert!(
        blue(bl) && yellow(br),
        "after half a turn: left {bl:?}, right {br:?}"
    );
}

#[test]
fn rendering_the_same_state_twice_gives_identical_png_bytes() {
    let state = pair_state(
        [DQuat::from_rotation_x(0.3); 2],
        [DVec3::new(0.01, 0.0, 0.0); 2],
    );
    let dir = tempfile::tempdir().unwrap();
    let (p, q) = (dir.path().join("a.png"), dir.path().join("b.png"));
    render(&state, Coloring::Orientation).save(&p).unwrap();
    render(&state, Coloring::Orientation).save(&q).unwrap();
    assert_eq!(std::fs::read(&p).unwrap(), std::fs::read(&q).unwrap());
}

/// The two-sphere rig with heat: the left sphere at 300 K, the right one at 400 K.
fn hot_and_cold_pair() -> (kiln::scene::Scene, SimState) {
    let text = common::collision_text(0.5, 0.0, None, 0.35, "1.0e-9")
        .replace(
            "friction = 0.35",
            "friction = 0.35\nconductivity = 1.0\nheat_capacity = 800.0",
        )
        .replace("[time]", "[heat]\ninitial_temperature = 300.0\n[time]");
    let mut state = pair_state([DQuat::IDENTITY; 2], [DVec3::ZERO; 2]);
    state.particles.temperature = vec![300.0, 400.0];
    (common::scene(&text), state)
}

#[test]
fn hot_particle_on_a_cold_bed_shows_the_hot_end_of_the_colour_map() {
    let (scene, state) = hot_and_cold_pair();
    let ctx = common::gpu();
    let opts = RenderOptions {
        width: W,
        height: H,
        coloring: Coloring::Temperature,
        view: View::Axial,
        show_walls: true,
        slice_thickness: None,
        field_map: false,
        temperature_scale: kiln::render::TemperatureScale::Bed,
        scaled_top: 1.0,
    };
    let img = Renderer::new(&ctx)
        .render(&ctx, &scene, &state, &opts)
        .unwrap();
    let (cold, hot) = (
        sphere_centre_pixel(&img, false, 0),
        sphere_centre_pixel(&img, true, 0),
    );
    // Viridis: yellow at the hot end, dark purple at the cold end.
    assert!(
        hot[0] > 150 && hot[1] > 150 && hot[2] < 100,
        "hot particle {hot:?}"
    );
    assert!(
        cold[2] > cold[1] && cold[0] < 120 && cold[1] < 60,
        "cold particle {cold:?}"
    );
}

#[test]
fn field_map_shows_the_hot_particle_in_its_cell() {
    let (scene, state) = hot_and_cold_pair();
    let ctx = common::gpu();
    let opts = RenderOptions {
        width: W,
        height: H,
        coloring: Coloring::Temperature,
        view: View::Axial,
        show_walls: true,
        slice_thickness: None,
        field_map: true,
        temperature_scale: kiln::render::TemperatureScale::Bed,
        scaled_top: 1.0,
    };
    let img = Renderer::new(&ctx)
        .render(&ctx, &scene, &state, &opts)
        .unwrap();
    let (cold, hot) = (
        sphere_centre_pixel(&img, false, 0),
        sphere_centre_pixel(&img, true, 0),
    );
    // Flat cells (no shading): exactly the ends of viridis.
    assert_eq!(hot, kiln::render::colors::viridis(1.0), "hot cell");
    assert_eq!(cold, kiln::render::colors::viridis(0.0), "cold cell");
}

#[test]
fn a_slice_keeps_only_the_particles_within_it() {
    let r = 1.0e-4;
    let mut state = pair_state([DQuat::IDENTITY; 2], [DVec3::ZERO; 2]);
    let p = &mut state.particles;
    // Species 0 at both ends in depth, species 1 in the middle.
    p.position = vec![
        DVec3::new(-2.0 * r, 0.0, 0.0),
        DVec3::new(0.0, 0.0, 5.0 * r),
        DVec3::new(2.0 * r, 0.0, 10.0 * r),
    ];
    p.velocity = vec![DVec3::ZERO; 3];
    p.omega = vec![DVec3::ZERO; 3];
    p.orientation = vec![DQuat::IDENTITY; 3];
    p.radius = vec![r; 3];
    p.body = vec![0, 1, 0];
    p.n_free = 3;
    let ctx = common::gpu();
    let renderer = Renderer::new(&ctx);
    let count = |img: &RgbaImage, blue: bool| {
        img.enumerate_pixels()
            .filter(|(_, y, _)| *y > TITLE_BAND)
            .filter(|(x, _, _)| *x < W - LEGEND)
            .filter(|(_, _, px)| {
                let (r, b) = (px[0] as i32, px[2] as i32);
                if blue {
                    b > r + 40
                } else {
                    r > b + 80
                }
            })
            .count()
    };
    let mut opts = RenderOptions {
        width: W,
        height: H,
        coloring: Coloring::Species,
        view: View::Axial,
        show_walls: true,
        slice_thickness: None,
        field_map: false,
        temperature_scale: kiln::render::TemperatureScale::Bed,
        scaled_top: 1.0,
    };
    let all = renderer
        .render(&ctx, &two_species_scene(), &state, &opts)
        .unwrap();
    assert!(count(&all, true) > 1000 && count(&all, false) > 1000);
    opts.slice_thickness = Some(2.0 * r);
    let sliced = renderer
        .render(&ctx, &two_species_scene(), &state, &opts)
        .unwrap();
    assert_eq!(
        count(&sliced, true),
        0,
        "particles outside the slice were drawn"
    );
    assert!(
        count(&sliced, false) > 1000,
        "the particle inside the slice is missing"
    );
}

#[test]
fn line_plot_writes_a_labelled_png() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("plot.png");
    let points: Vec<(f64, f64)> = (0..20).map(|i| (i as f64, (i as f64).sqrt())).collect();
    kiln::render::plot::line_plot(
        &path,
        "test",
        "x [s]",
        "y [K]",
        &[kiln::render::plot::Series {
            name: "sqrt",
            points: &points,
            markers: false,
        }],
    )
    .unwrap();
    let img = image::open(&path).unwrap().to_rgba8();
    assert_eq!((img.width(), img.height()), (800, 560));
    // The curve's colour (dark blue) and dark axis/label pixels are present.
    let blue = img
        .pixels()
        .filter(|p| p[0] < 60 && p[1] < 90 && p[2] > 120)
        .count();
    let dark = img
        .pixels()
        .filter(|p| p[0] < 60 && p[1] < 60 && p[2] < 60)
        .count();
    assert!(blue > 200 && dark > 500, "blue {blue}, dark {dark}");
}

#[test]
fn an_overlay_line_lands_where_its_world_points_project() {
    // A horizontal line through the pair's centres (y = 0) from x = −r to +r: drawn in red
    // along the view's middle row from one sphere centre to the other, over the spheres.
    let ctx = common::gpu();
    let r = 1.0e-4;
    let opts = RenderOptions {
        width: W,
        height: H,
        ..Default::default()
    };
    let overlay = kiln::render::Overlay {
        from: DVec3::new(-r, 0.0, 0.0),
        to: DVec3::new(r, 0.0, 0.0),
        label: "fitted".into(),
    };
    let state = pair_state([DQuat::IDENTITY; 2], [DVec3::ZERO; 2]);
    let img = Renderer::new(&ctx)
        .render_with(&ctx, &two_species_scene(), &state, &opts, &[overlay])
        .unwrap();
    let red = |p: [u8; 3]| p[0] > 180 && p[1] < 60 && p[2] < 60;
    for (right, dx) in [(false, 0), (false, 20), (true, -20), (true, 0)] {
        let p = sphere_centre_pixel(&img, right, dx);
        assert!(
            red(p),
            "right {right}, dx {dx}: {p:?} is not the line's red"
        );
    }
    // Off the line (a sphere's centre a few rows up) the sphere shows, and the line stops at
    // the projected ends: well outside them, no red on the middle row.
    let cy = TITLE_BAND + (H - TITLE_BAND) / 2;
    let above = img.get_pixel((W - LEGEND) / 4, cy - 12);
    assert!(!red([above[0], above[1], above[2]]), "{above:?}");
    let view_w = (W - LEGEND) as f64;
    let beyond = img.get_pixel((view_w / 2.0 * (1.0 + 1.3 / 2.08)) as u32, cy);
    assert!(!red([beyond[0], beyond[1], beyond[2]]), "{beyond:?}");
    // The plain render has no red at all.
    let plain = render(&state, Coloring::Species);
    assert!(!plain.pixels().any(|p| red([p[0], p[1], p[2]])));
}

#[test]
fn the_walls_temperature_scale_spans_t0_to_tw_whatever_the_bed() {
    // Two spheres at 310 K and 320 K in a scene heated from 300 K by walls at 400 K: on the
    // walls' scale both are near its cold end (dark), where the bed's own scale would put the
    // hotter one at its top (yellow).
    let text = common::collision_text(0.5, 0.0, None, 0.35, "1.0e-9")
        .replace(
            "[container]",
            "[[species]]\nname = \"q\"\nmaterial = \"quartz\"\nradius = 1.0e-4\n[container]",
        )
        .replace(
            "friction = 0.35",
            "friction = 0.35\nconductivity = 1.0\nheat_capacity = 700.0",
        )
        + "\n[heat]\ninitial_temperature = 300.0\n";
    // A collision rig has no walls to heat; the scale reads only the two temperatures.
    let mut scene = common::scene(&text);
    scene.heat.as_mut().unwrap().wall_temperature = Some(400.0);
    let mut state = pair_state([DQuat::IDENTITY; 2], [DVec3::ZERO; 2]);
    state.particles.temperature = vec![310.0, 320.0];
    let ctx = common::gpu();
    let image = |scale, scaled_top| {
        let opts = RenderOptions {
            width: W,
            height: H,
            coloring: Coloring::Temperature,
            temperature_scale: scale,
            scaled_top,
            ..Default::default()
        };
        Renderer::new(&ctx)
            .render(&ctx, &scene, &state, &opts)
            .unwrap()
    };
    use kiln::render::TemperatureScale;
    let bed = sphere_centre_pixel(&image(TemperatureScale::Bed, 1.0), true, 0);
    let walls = sphere_centre_pixel(&image(TemperatureScale::Walls, 1.0), true, 0);
    // The walls' scale topped at 0.2 puts 320 K, the hotter particle, at the top.
    let topped = sphere_centre_pixel(&image(TemperatureScale::Walls, 0.2), true, 0);
    // Viridis: yellow (high red and green) at the top, dark purple-blue near the bottom.
    assert!(bed[0] > 150 && bed[1] > 150, "bed scale: {bed:?}");
    assert!(walls[0] < 120 && walls[1] < 120, "walls scale: {walls:?}");
    assert!(
        topped[0] > 150 && topped[1] > 150,
        "walls scale to 0.2: {topped:?}"
    );
}

#[test]
fn a_small_image_is_drawn_with_its_legend_clipped() {
    // 64 px is the smallest side a scenario may ask for: the legend's own width (170 px) is
    // more than a third of the image and must give way, not panic.
    let ctx = common::gpu();
    let state = pair_state([DQuat::IDENTITY; 2], [DVec3::ZERO; 2]);
    for (w, h) in [(64, 64), (400, 300)] {
        let opts = RenderOptions {
            width: w,
            height: h,
            ..Default::default()
        };
        let img = Renderer::new(&ctx)
            .render(&ctx, &two_species_scene(), &state, &opts)
            .unwrap();
        assert_eq!((img.width(), img.height()), (w, h));
    }
}
