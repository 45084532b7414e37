//! Memory stays bounded by the input's size (issue #11): reading a model and rigging it take at
//! most 200 bytes per input triangle beyond the input itself, plus a constant, however the
//! triangles are shaped. Measured with a counting allocator (this test binary's own).

use actorkit::import::{import, Format};
use actorkit::rig::{rig_owned, RigOptions};
use actorkit::{Model, Part};
use glam::Vec3;
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};
use std::sync::Mutex;

struct Counting;

static NOW: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(l) };
        if !p.is_null() {
            PEAK.fetch_max(NOW.fetch_add(l.size(), Relaxed) + l.size(), Relaxed);
        }
        p
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) };
        NOW.fetch_sub(l.size(), Relaxed);
    }
}

#[global_allocator]
static A: Counting = Counting;

/// The tests measure one at a time (the counters are the process's).
static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

/// Bytes allocated at the peak of `f`, beyond what was allocated before it.
fn peak_of<T>(f: impl FnOnce() -> T) -> (T, usize) {
    let before = NOW.load(Relaxed);
    PEAK.store(before, Relaxed);
    let out = f();
    (out, PEAK.load(Relaxed) - before)
}

const PER_TRIANGLE: usize = 200;
/// The rig's fixed allowance: up to a million surface samples (12 MB) whatever the model.
const CONSTANT: usize = 16 << 20;

/// `parts` closed boxes in a chain, each 2 cm into the next, subdivided `levels` times.
fn chain_of_boxes(parts: usize, levels: usize) -> Model {
    let parts = (0..parts)
        .map(|i| {
            let y = i as f32;
            let (mut positions, mut triangles) =
                actorkit::geom::box_mesh(Vec3::new(0.0, y, 0.0), Vec3::new(0.3, y + 1.02, 0.3));
            for _ in 0..levels {
                (positions, triangles) = actorkit::geom::subdivide(&positions, &triangles);
            }
            Part { name: format!("box{i}"), object: format!("box{i}"), positions, triangles, ..Default::default() }
        })
        .collect();
    Model { parts, notes: vec![] }
}

#[test]
fn rigging_takes_at_most_200_bytes_a_triangle() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    for (parts, levels) in [(40, 4), (40, 5), (10, 6)] {
        let model = chain_of_boxes(parts, levels);
        let n = model.triangle_count();
        let (rig, peak) = peak_of(|| rig_owned(model, &RigOptions::default()).expect("rigs"));
        assert_eq!(rig.skeleton.joints.len(), parts);
        println!("{n} triangles: rig peak {peak} bytes, {:.0} a triangle", peak as f64 / n as f64);
        assert!(peak <= PER_TRIANGLE * n + CONSTANT, "{n} triangles took {peak} bytes");
    }
}

#[test]
fn reading_takes_at_most_200_bytes_a_triangle() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    // An OBJ of the chain (text: the largest of the formats for its triangles).
    let model = chain_of_boxes(20, 5);
    let n = model.triangle_count();
    let mut obj = String::new();
    let mut base = 1;
    for p in &model.parts {
        obj += &format!("o {}\n", p.name);
        p.positions.iter().for_each(|v| obj += &format!("v {} {} {}\n", v.x, v.y, v.z));
        p.triangles.iter().for_each(|t| obj += &format!("f {} {} {}\n", t[0] + base, t[1] + base, t[2] + base));
        base += p.positions.len() as u32;
    }
    drop(model);
    let (read, peak) = peak_of(|| import(Format::Obj, obj.as_bytes(), &|_| None).expect("reads"));
    assert_eq!(read.triangle_count(), n);
    println!("{n} triangles: OBJ read peak {peak} bytes, {:.0} a triangle", peak as f64 / n as f64);
    assert!(peak <= PER_TRIANGLE * n + CONSTANT, "{n} triangles took {peak} bytes");
}

/// Found by fuzzing (glTF: a mutated RobotExpressive whose corrupted vertex made it 150 m tall,
/// so every part lay within reach of every other; 11 s under the fuzzer): a crowd of separate
/// triangles, each its own part, one corner far away. Each part meets at most its 64 nearest,
/// the contacts share one allowance of work, and the accessories look up each part's own links:
/// the rig ends within the memory allowed, every joint with a bounded number of children.
#[test]
fn a_crowd_of_tiny_parts_within_reach_of_each_other_meets_only_its_nearest() {
    let _one = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let parts: Vec<Part> = (0..1500)
        .map(|i| {
            let f = i as f32;
            let c = Vec3::new((f * 0.37).sin(), (f * 1.91).cos(), (f * 0.73).sin()) * 0.5;
            let far = if i == 0 { Vec3::new(0.0, 40.0, 0.0) } else { c + Vec3::Y * 0.05 };
            let positions = vec![c, c + Vec3::X * 0.05, far];
            Part {
                name: format!("t{i}"),
                object: format!("t{i}"),
                positions,
                triangles: vec![[0, 1, 2]],
                ..Default::default()
            }
        })
        .collect();
    let model = Model { parts, notes: vec![] };
    let n = model.triangle_count();
    let (rig, peak) = peak_of(|| rig_owned(model, &RigOptions::default()).expect("rigs"));
    println!("{n} one-triangle parts: rig peak {peak} bytes");
    // Found with it: each part's list of nearest kept the allocation of all its candidates
    // (64 MB here, and growing with the square of the parts).
    assert!(peak <= PER_TRIANGLE * n + CONSTANT, "{n} triangles took {peak} bytes");
    let joints = &rig.skeleton.joints;
    let most = (0..joints.len()).map(|j| joints.iter().filter(|k| k.parent == Some(j)).count()).max().unwrap();
    println!("{} joints, at most {most} children", joints.len());
    assert!(joints.len() > 100, "{} joints", joints.len());
    assert!(most <= 65, "a joint with {most} children");
}
