//! The gait library: walk (start step, cycle, stop step — paper §3.1), run (with a flight
//! phase), mark time (stepping in place), standing jump and stand, synthesised for any humanoid
//! rig from a footstep plan and scaled to its leg length.
//!
//! Each key pose comes from the feet: a stance foot stays where it landed and rolls heel →
//! flat → toe; a swing foot travels to the next footstep, lifted so the knee reaches the gait's
//! peak flexion; the hips ride as high as the planted legs reach; a two-bone solver turns the foot
//! targets into hip and knee angles. Arms counter-swing. The root's travel is then re-derived from
//! the planted feet when the clip is baked, so edits keep the feet still.

use super::humanoid::{set_foot, solve_leg, Humanoid};
use super::shape::{foot_targets, smooth, upper_body};
pub use super::shape::{Gait, Options, Spec, WALK_CADENCE_AT_1, WALK_CADENCE_EXPONENT};
use crate::clip::{Clip, Feet, Key};
use crate::{Error, Result};
use glam::Vec3;

/// The clip of a gait on a humanoid rig.
pub fn synthesize(h: &Humanoid, gait: Gait, o: &Options) -> Result<Clip> {
    synthesize_with(h, gait, Spec::of(gait), o)
}

/// [`synthesize`] with the numbers of a stepping gait given (a walk at some speed:
/// [`Spec::walk_at`]).
pub fn synthesize_with(h: &Humanoid, gait: Gait, spec: Spec, o: &Options) -> Result<Clip> {
    if !(o.fps.is_finite() && o.fps > 0.0 && o.seconds.is_finite() && o.seconds > 0.0 && o.key_every >= 1) {
        return Err(Error::Input("a gait needs a positive frame rate, length and key spacing".into()));
    }
    crate::clip::check_length(o.seconds, o.fps)?;
    match gait {
        Gait::Stand => Ok(stand(h, o)),
        Gait::Jump => jump(h, o),
        _ => super::footsteps::stepping(h, gait, spec, o),
    }
}

fn stand(h: &Humanoid, o: &Options) -> Clip {
    let mut pose = h.body.rest_pose();
    upper_body(h, &mut pose, [0.0, 0.0], 12.0, 0.0);
    let feet: [Vec3; 2] = [0, 1].map(|k| foot_targets(h, &h.legs[k], h.legs[k].heel, 0.0, true).0);
    pose.root.y -= 0.004 * h.leg_length; // knees just off locked
    for k in 0..2 {
        let leg = h.legs[k].clone();
        solve_leg(h, &mut pose, &leg, feet[k]);
        set_foot(h, &mut pose, &leg, Vec3::Z);
    }
    let last = (o.seconds * o.fps).round().max(1.0) as u32;
    let mut c = Clip::new("stand", o.fps);
    c.planted = true;
    for f in [0, last] {
        c.keys.push(Key { frame: f, pose: pose.clone(), contact: Feet::all(2) });
    }
    c
}

fn jump(h: &Humanoid, o: &Options) -> Result<Clip> {
    let l = h.leg_length;
    let g = 9.81f32;
    let rise = 0.22 * l;
    let flight = 2.0 * (2.0 * rise / g).sqrt();
    // Stand, crouch, take off, fly, land, absorb, recover, stand.
    let times = [0.0, 0.45, 0.75, 0.75 + flight * 0.5, 0.75 + flight, 0.75 + flight + 0.25, 0.75 + flight + 0.7];
    let end = o.seconds.max(times[6] + 0.2);
    let root0 = h.body.bind[0];
    let stand_y = root0.y - 0.004 * l;
    let heights = [
        stand_y,
        stand_y - 0.28 * l,
        stand_y + 0.03 * l,
        stand_y + 0.03 * l + rise,
        stand_y + 0.03 * l,
        stand_y - 0.22 * l,
        stand_y,
    ];
    let arms = [0.0, -45.0, 150.0, 120.0, 60.0, -20.0, 0.0];
    let feet_pitch = [0.0, 0.0, -20.0, -25.0, -15.0, 0.0, 0.0];
    let mut clip = Clip::new("jump", o.fps);
    clip.planted = true;
    let n = (end * o.fps).round() as u32;
    let mut frames: Vec<u32> = (0..=n).step_by(o.key_every as usize).collect();
    if *frames.last().unwrap() != n {
        frames.push(n);
    }
    for &f in &frames {
        let t = f as f32 / o.fps;
        let i = times.iter().rposition(|&x| x <= t).unwrap_or(0).min(times.len() - 2);
        let u = smooth((t - times[i]) / (times[i + 1] - times[i]));
        let lerp = |v: &[f32; 7]| v[i] + (v[i + 1] - v[i]) * u;
        let in_air = t > times[2] && t < times[4];
        let y = if in_air {
            // Ballistic between take-off and landing.
            let s = (t - times[2]) / flight;
            heights[2] + 4.0 * rise * s * (1.0 - s)
        } else {
            lerp(&heights)
        };
        let mut pose = h.body.rest_pose();
        pose.root = Vec3::new(root0.x, y, root0.z);
        let a = lerp(&arms);
        upper_body(h, &mut pose, [a, a], 20.0, 0.0);
        let p = lerp(&feet_pitch).to_radians();
        for k in 0..2 {
            let leg = h.legs[k].clone();
            let (mut target, dir) = foot_targets(h, &leg, leg.toe, p, false);
            if in_air {
                // Tuck: the feet come up under the body.
                let s = (t - times[2]) / flight;
                target.y += 0.25 * l * crate::geom::sin(std::f32::consts::PI * s) + (y - heights[2]);
            }
            solve_leg(h, &mut pose, &leg, target);
            set_foot(h, &mut pose, &leg, dir);
        }
        let pose = h.body.clamp(&pose).0;
        clip.keys.push(Key { frame: f, pose, contact: [!in_air, !in_air].into() });
    }
    Ok(clip)
}
