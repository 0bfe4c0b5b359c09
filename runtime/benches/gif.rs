//! GIF animation benchmark: the 301-frame animation `simulate --links 5 --lqr --animate` writes
//! (10 s at 30 frames/s, 480 × 360), of a synthetic 5-link cart-pendulum motion: the cart
//! sliding and the links swinging about upright with decaying amplitude, drawn as the general
//! scene (points P0..P5, P0 a box, one chain, view "xy"). Also the HTML viewer page.

use criterion::{Criterion, criterion_group, criterion_main};
use pydy_runtime::Trajectory;
use pydy_runtime::viz::{PointGeometry, Scene, ViewPlane, Visual, animate, html};
use std::hint::black_box;

const LINKS: usize = 5;
const LENGTH: f64 = 0.2;

fn trajectory() -> Trajectory {
    let k = 1001;
    let t: Vec<f64> = (0..k).map(|i| 10.0 * i as f64 / (k - 1) as f64).collect();
    let x = t
        .iter()
        .map(|&s| {
            let e = (-0.5 * s).exp();
            let mut q = vec![0.4 * e * (1.3 * s).sin()];
            q.extend(
                (1..=LINKS)
                    .map(|i| std::f64::consts::FRAC_PI_2 + 0.3 * e * (2.0 * s + i as f64).cos()),
            );
            let u = vec![0.0; LINKS + 1];
            q.into_iter().chain(u).collect()
        })
        .collect();
    let names = (0..=LINKS)
        .map(|i| format!("q{i}"))
        .chain((0..=LINKS).map(|i| format!("u{i}")))
        .collect();
    Trajectory {
        names,
        nq: LINKS + 1,
        t,
        x,
    }
}

fn geometry() -> PointGeometry<impl Fn(&[f64], &mut [[f64; 3]])> {
    PointGeometry {
        visual: Visual {
            points: (0..=LINKS).map(|i| format!("P{i}")).collect(),
            chains: vec![(0..=LINKS).collect()],
            boxes: vec![0],
            view: Some(ViewPlane::Xy),
            ..Visual::default()
        },
        nq: Some(LINKS + 1),
        positions: |x: &[f64], out: &mut [[f64; 3]]| {
            out[0] = [x[0], 0.0, 0.0];
            for i in 1..=LINKS {
                let p = out[i - 1];
                out[i] = [p[0] + LENGTH * x[i].cos(), p[1] + LENGTH * x[i].sin(), 0.0];
            }
        },
    }
}

fn bench(c: &mut Criterion) {
    let traj = trajectory();
    let geometry = geometry();
    let opts = animate::AnimationOptions::default();
    let dir = std::env::temp_dir().join(format!("pydy-bench-gif-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("a.gif");
    let scene: Scene = animate::animation_scene(&traj, &geometry, opts.fps).unwrap();
    assert_eq!(scene.frames.len(), 301);
    c.bench_function("gif_301_frames_links5", |b| {
        b.iter(|| animate::write_gif(&path, black_box(&scene), &opts).unwrap())
    });
    c.bench_function("html_page_links5", |b| {
        b.iter(|| html::html_page(black_box(&traj), &geometry, &Default::default()).unwrap())
    });
    std::fs::remove_dir_all(&dir).unwrap();
}

criterion_group!(benches, bench);
criterion_main!(benches);
