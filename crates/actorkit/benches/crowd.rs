//! `make bench`: two clips sampled + blended + forward kinematics per character, on a synthetic
//! 64-joint skeleton, for 1, 100 and 10 000 characters on one core. Prints the median ns per
//! character over repeated runs.

use actorkit::playback::{blend_into, model_into, Locals, Skeleton, Track};
use glam::{Quat, Vec3};
use std::hint::black_box;
use std::time::Instant;

const JOINTS: usize = 64;
const FRAMES: usize = 120;

fn synthetic_track(seed: f32) -> Track {
    let frames: Vec<Vec<Quat>> = (0..FRAMES)
        .map(|f| {
            (0..JOINTS)
                .map(|j| {
                    Quat::from_euler(
                        glam::EulerRot::ZXY,
                        (f as f32 * 0.05 + j as f32 * seed).sin() * 0.6,
                        (f as f32 * 0.07 + j as f32).cos() * 0.4,
                        (j as f32 * 0.3 + seed).sin() * 0.2,
                    )
                })
                .collect()
        })
        .collect();
    let root: Vec<Vec3> = (0..FRAMES).map(|f| Vec3::new(0.0, 1.0, f as f32 * 0.04)).collect();
    Track::new(30.0, &frames, &root)
}

fn main() {
    // A branching skeleton: a spine of 8, four limbs of 14.
    let parent: Vec<u32> = (0..JOINTS)
        .map(|j| {
            if j == 0 {
                0
            } else if j < 8 {
                (j - 1) as u32
            } else {
                let limb = (j - 8) / 14;
                let k = (j - 8) % 14;
                if k == 0 {
                    [7, 7, 0, 0][limb]
                } else {
                    (j - 1) as u32
                }
            }
        })
        .collect();
    let offset: Vec<Vec3> = (0..JOINTS).map(|j| Vec3::new(0.01 * (j % 3) as f32, 0.1, 0.0)).collect();
    let skeleton = Skeleton { parent, offset };
    let (walk, run) = (synthetic_track(0.3), synthetic_track(0.7));
    println!("crowd benchmark: 64 joints, 2 clips sampled + blended + FK per character (1 core)");
    println!("{:>11} {:>16} {:>16}", "characters", "median ns/char", "best ns/char");
    for &n in &[1usize, 100, 10_000] {
        let mut a = Locals::new(JOINTS);
        let mut b = Locals::new(JOINTS);
        let mut mix = Locals::new(JOINTS);
        let mut pos = vec![Vec3::ZERO; JOINTS];
        let mut rot = vec![Quat::IDENTITY; JOINTS];
        let reps = (200_000 / n).clamp(5, 2000);
        let mut per = Vec::with_capacity(reps);
        for r in 0..reps {
            let t0 = Instant::now();
            for c in 0..n {
                let t = ((c * 7 + r) % FRAMES) as f32 / 30.0 * 0.97;
                walk.sample_into(black_box(t), &mut a);
                run.sample_into(black_box(t * 1.1), &mut b);
                blend_into(&a, &b, black_box(0.4), &mut mix);
                model_into(&skeleton, &mix, &mut pos, &mut rot);
                black_box(&pos);
            }
            per.push(t0.elapsed().as_nanos() as f64 / n as f64);
        }
        per.sort_by(f64::total_cmp);
        println!("{:>11} {:>16.0} {:>16.0}", n, per[per.len() / 2], per[0]);
    }
}
