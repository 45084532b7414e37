//! `make bench`: scene playback — every actor's state at every 120 Hz step for 60 s of scene time
//! — on examples/reconstruction.json and on a generated scene of 1 000 actors on paths.
//! Prints simulation steps per second and actors × steps per second (median of runs, 1 core);
//! then the bodies: animating the example's actors along their schedules (gait cycles, fades,
//! foot locking) in frames per second of output, and the one-off cost of making the gaits.

use actorkit::scene::format::parse;
use actorkit::scene::schedule::{schedule, Schedule};
use std::hint::black_box;
use std::time::Instant;

const STEP: f32 = 1.0 / 120.0;
const SECONDS: f32 = 60.0;

fn schedules(text: &str) -> Vec<Schedule> {
    let sc = parse(text).expect("scene parses");
    sc.actors.iter().enumerate().map(|(i, a)| schedule(a, i, sc.fps, 0.904).expect("schedules")).collect()
}

fn generated(n: usize) -> String {
    let mut seed = 12345u64;
    let mut rnd = move || {
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        (seed >> 11) as f32 / (1u64 << 53) as f32
    };
    let actors: Vec<String> = (0..n)
        .map(|i| {
            let mut pts = vec![format!("{{\"at\": [{:.2}, {:.2}]}}", rnd() * 80.0 - 40.0, rnd() * 80.0 - 40.0)];
            let (mut x, mut z) = (0.0f32, 0.0f32);
            for k in 0..8 {
                x += rnd() * 8.0 - 4.0;
                z += rnd() * 8.0 + 1.0;
                let (action, speed) = if k % 3 == 2 { ("run", 3.0) } else { ("walk", 1.3) };
                pts.push(format!("{{\"at\": [{x:.2}, {z:.2}], \"action\": \"{action}\", \"speed\": {speed}}}"));
            }
            format!("{{\"name\": \"a{i}\", \"model\": \"m.3ds\", \"path\": [{}]}}", pts.join(", "))
        })
        .collect();
    format!("{{\"version\": 1, \"actors\": [{}]}}", actors.join(", "))
}

fn play(s: &[Schedule]) -> f64 {
    let steps = (SECONDS / STEP) as u64;
    let t0 = Instant::now();
    let mut acc = 0.0f32;
    for k in 0..steps {
        let t = k as f32 * STEP;
        for a in s {
            let st = a.state(black_box(t));
            acc += st.pos.x + st.heading_deg;
        }
    }
    black_box(acc);
    t0.elapsed().as_secs_f64()
}

fn main() {
    let recon = schedules(include_str!("../../../examples/reconstruction.json"));
    let crowd = schedules(&generated(1000));
    println!("scene playback benchmark: 120 Hz steps over 60 s of scene time (1 core, median of runs)");
    println!("{:>26} {:>8} {:>16} {:>20}", "scene", "actors", "steps/s", "actor-steps/s");
    for (name, s, runs) in [("examples/reconstruction", &recon, 9), ("generated crowd", &crowd, 3)] {
        let mut times: Vec<f64> = (0..runs).map(|_| play(s)).collect();
        times.sort_by(f64::total_cmp);
        let t = times[times.len() / 2];
        let steps = (SECONDS / STEP) as f64;
        println!("{:>26} {:>8} {:>16.0} {:>20.0}", name, s.len(), steps / t, steps * s.len() as f64 / t);
    }
    bodies();
}

fn bodies() {
    use actorkit::motion::humanoid::Humanoid;
    use actorkit::scene::animate::{animate, Gaits};
    let m = actorkit::import::import(actorkit::import::Format::Tds, &actorkit::mannequin::tds_bytes(), &|_| None)
        .expect("mannequin imports");
    let rig = actorkit::rig::rig(&m, &Default::default()).expect("mannequin rigs");
    let h = Humanoid::new(&rig).expect("mannequin is a humanoid");
    let sc = parse(include_str!("../../../examples/reconstruction.json")).expect("scene parses");
    let s: Vec<Schedule> =
        sc.actors.iter().enumerate().map(|(i, a)| schedule(a, i, sc.fps, h.leg_length).expect("schedules")).collect();
    let median = |mut v: Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    let gaits_ms = median(
        (0..5)
            .map(|_| {
                let t0 = Instant::now();
                black_box(Gaits::new(&h).expect("gaits"));
                t0.elapsed().as_secs_f64() * 1e3
            })
            .collect(),
    );
    let g = Gaits::new(&h).expect("gaits");
    let mut frames = 0;
    let secs = median(
        (0..9)
            .map(|_| {
                let t0 = Instant::now();
                frames = s.iter().map(|a| black_box(animate(&h, &g, a, 30.0, &[])).frames()).sum();
                t0.elapsed().as_secs_f64()
            })
            .collect(),
    );
    println!("scene bodies (examples/reconstruction, 30 fps): gaits made once per rig {gaits_ms:.1} ms;");
    println!("  {frames} actor-frames animated in {:.1} ms = {:.0} actor-frames/s", secs * 1e3, frames as f64 / secs);
}
