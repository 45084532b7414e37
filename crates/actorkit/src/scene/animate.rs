//! Bodies on the schedule: each actor's body moves with its ground track exactly (where the
//! schedule or recorded input puts it, heading included), stepping with the gait of its action:
//! the steady stride of the synthesised gait, paced by the distance travelled so a step covers
//! the ground it should, and handed over between gaits at the same phase (same foot, same part
//! of the stride); standing, the stand pose; marking time and jumping, their cycles by time. A
//! change of gait cross-fades over a third of a second. Planted feet are then held where they came
//! down by the leg solver (the bake's foot locking), so turning and changing speed do not slide.

use super::format::Action;
use super::schedule::Schedule;
use crate::motion::bake::{bake, lock_feet, soles, Baked};
use crate::motion::body::{set_foot, solve_leg_turned, Humanoid};
use crate::motion::gait::{self, Gait, Options};
use crate::pose::Pose;
use crate::Result;
use glam::{Quat, Vec3};

/// One steady stride of a gait: poses with the root relative to the stride's even progress.
#[derive(Debug, Clone)]
pub struct Cycle {
    poses: Vec<Pose>,
    contact: Vec<[bool; 2]>,
    /// Ground covered by one stride (m).
    stride: f32,
    fps: f32,
    /// Phase of the left foot's mid-stance (the stride starts at its strike).
    mid_stance: f32,
}

impl Cycle {
    fn of(h: &Humanoid, g: Gait) -> Result<Cycle> {
        let clip = gait::synthesize(h, g, &Options { seconds: 6.0, ..Default::default() })?;
        let b = bake(&h.body, Some(h), &clip);
        // Left heel strikes; the stride between the two in the middle.
        let strikes: Vec<usize> = (1..b.frames()).filter(|&f| b.contact[f][0] && !b.contact[f - 1][0]).collect();
        let mid = strikes.len() / 2;
        let (a, z) = match (strikes.get(mid.saturating_sub(1)), strikes.get(mid)) {
            (Some(&a), Some(&z)) if z > a + 2 => (a, z),
            _ => (0, b.frames() - 1),
        };
        let (ra, rz) = (b.poses[a].root, b.poses[z].root);
        let travel = Vec3::new(rz.x - ra.x, 0.0, rz.z - ra.z);
        let poses = (a..z)
            .map(|f| {
                let mut p = b.poses[f].clone();
                let even = ra + travel * ((f - a) as f32 / (z - a) as f32);
                p.root = Vec3::new(p.root.x - even.x, p.root.y, p.root.z - even.z);
                p
            })
            .collect();
        let contact = b.contact[a..z].to_vec();
        let down = contact.iter().take_while(|c| c[0]).count();
        let mid_stance = down as f32 * 0.5 / contact.len().max(1) as f32;
        Ok(Cycle { poses, contact, stride: travel.length(), fps: b.fps, mid_stance })
    }

    /// The pose at phase u (strides; linear between frames) and its contacts.
    fn at(&self, u: f32) -> (Pose, [bool; 2]) {
        let n = self.poses.len();
        let x = u.rem_euclid(1.0) * n as f32;
        let i = (x as usize).min(n - 1);
        let j = (i + 1) % n;
        let s = x - i as f32;
        let (a, b) = (&self.poses[i], &self.poses[j]);
        let pose = Pose {
            root: a.root.lerp(b.root, s),
            angles: a.angles.iter().zip(&b.angles).map(|(x, y)| x.lerp(*y, s)).collect(),
        };
        (pose, self.contact[i])
    }
}

/// The gaits an actor's body uses on a schedule, made once per rig.
#[derive(Debug, Clone)]
pub struct Gaits {
    walk: Cycle,
    run: Cycle,
    mark: Cycle,
    jump: Cycle,
    stand: Pose,
}

impl Gaits {
    pub fn new(h: &Humanoid) -> Result<Gaits> {
        let mut stand =
            gait::synthesize(h, Gait::Stand, &Options { seconds: 1.0, ..Default::default() })?.keys[0].pose.clone();
        stand.root = Vec3::new(stand.root.x - h.body.bind[0].x, stand.root.y, stand.root.z - h.body.bind[0].z);
        Ok(Gaits {
            walk: Cycle::of(h, Gait::Walk)?,
            run: Cycle::of(h, Gait::Run)?,
            mark: Cycle::of(h, Gait::MarkTime)?,
            jump: Cycle::of(h, Gait::Jump)?,
            stand,
        })
    }
}

/// Turns a pose (root relative to its ground point, facing +Z) to `heading` degrees and puts it
/// at ground point (x, z).
fn place(h: &Humanoid, mut pose: Pose, ground: glam::Vec2, heading: f32) -> Pose {
    let yaw = Quat::from_rotation_y(heading.to_radians());
    let f = &h.body.frames[0];
    let q = yaw * f.rotation(pose.angles[0]);
    pose.angles[0] = f.angles_of(f.roll, q);
    let off = yaw * Vec3::new(pose.root.x, 0.0, pose.root.z);
    pose.root = Vec3::new(ground.x + off.x, pose.root.y, ground.y + off.z);
    pose
}

/// Which of the gaits a frame uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Use {
    Walk,
    Run,
    Mark,
    Jump,
    Stand,
}

impl Use {
    /// Walking and running share a phase (0 = left heel strike), so one hands over to the other
    /// with the same foot in the same part of its stride. (Marking time keeps the feet side by
    /// side, so setting off from it starts afresh, as from standing.)
    fn travels(self) -> bool {
        matches!(self, Use::Walk | Use::Run)
    }
}

/// Whether the heading changes at t by more than 5°/s (looked at over 0.1 s either side).
fn turning(sched: &Schedule, t: f32) -> bool {
    let (a, b) = (sched.state((t - 0.1).max(0.0)).heading_deg, sched.state(t + 0.1).heading_deg);
    let d = (b - a + 180.0).rem_euclid(360.0) - 180.0;
    d.abs() > 5.0 * 0.2
}

/// Where foot `k` is in a pose, set down on the ground: its ankle (or heel) and its sole points
/// (heel, toe), lowered or raised so the lower sole point is on the ground.
fn foot_at(h: &Humanoid, pose: &Pose, k: usize) -> [Vec3; 3] {
    let sole = soles(h, pose)[k];
    let end = h.legs[k].ankle.map(|a| h.body.fk(pose)[a].pos).unwrap_or(sole[0]);
    let down = Vec3::Y * (h.ground - sole[0].y.min(sole[1].y));
    [end + down, sole[0] + down, sole[1] + down]
}

/// Puts foot `k` back where it was (`at`, from [`foot_at`]) with the leg solver, lowering the
/// hips first if the leg cannot reach that far from where they are.
fn stand_on(h: &Humanoid, pose: &mut Pose, k: usize, at: [Vec3; 3]) {
    let leg = &h.legs[k];
    let d = at[0] - h.body.fk(pose)[leg.hip].pos;
    let reach = 0.995 * (leg.thigh + leg.shank);
    let across = Vec3::new(d.x, 0.0, d.z).length();
    if across < reach {
        pose.root.y -= (-d.y - (reach * reach - across * across).sqrt()).clamp(0.0, 0.1 * h.leg_length);
    }
    let roll = pose.angles[leg.hip].roll;
    solve_leg_turned(h, pose, leg, at[0], roll);
    set_foot(h, pose, leg, (at[2] - at[1]).normalize_or_zero());
    *pose = h.body.clamp(pose).0;
}

/// The body's animation along a schedule at `fps`.
pub fn animate(h: &Humanoid, g: &Gaits, sched: &Schedule, fps: f32) -> Baked {
    let n = (sched.end() * fps).ceil() as usize + 1;
    let mut poses = Vec::with_capacity(n);
    let mut contact = Vec::with_capacity(n);
    let fade = (fps / 3.0).max(1.0);
    let mut prev: Option<(Use, Pose)> = None;
    let mut since_change = f32::INFINITY;
    // Contacts of the last frame before a change, and which feet a change's fade holds down.
    let (mut last_c, mut keep) = ([true, true], [false, false]);
    // Stopping into a stand: the foot that stays while the other steps, and its sole points.
    let mut stay: Option<(usize, [Vec3; 3])> = None;
    // Then the foot that stayed, stepping to its place.
    let mut stepping: Option<usize> = None;
    // Handing over between walking and running: the gait left, its phase and distance then.
    let mut handover: Option<(&Cycle, f32, f32)> = None;
    // Where (m), when (s) and at which phase the current gait began.
    let (mut d0, mut t0, mut u0, mut phase) = (0.0, 0.0, 0.0, 0.0);
    let run_above = 1.9 * (h.leg_length / 0.9).sqrt();
    for f in 0..n {
        let t = f as f32 / fps;
        let st = sched.state(t);
        let now = match st.action {
            Action::Walk if st.speed <= run_above => Use::Walk,
            Action::Walk | Action::Run => Use::Run,
            Action::MarkTime => Use::Mark,
            Action::Jump => Use::Jump,
            // Turning on the spot steps round: marking time, the planted feet held and turned.
            Action::Stand if turning(sched, t) => Use::Mark,
            Action::Stand => Use::Stand,
        };
        let cycle = match now {
            Use::Walk => Some(&g.walk),
            Use::Run => Some(&g.run),
            Use::Mark => Some(&g.mark),
            Use::Jump => Some(&g.jump),
            Use::Stand => None,
        };
        let was = prev.as_ref().map(|p| p.0);
        if was != Some(now) {
            if was.is_some() {
                since_change = 0.0;
            }
            // Walking into running or back, the gait left goes on (at the same phase) through
            // the fade, so a foot is held where both have it down.
            handover = match was {
                Some(Use::Walk) if now.travels() => Some((&g.walk, phase, st.travelled)),
                Some(Use::Run) if now.travels() => Some((&g.run, phase, st.travelled)),
                _ => None,
            };
            (d0, t0) = (st.travelled, t);
            // Setting off (or landing) the body is over its left foot: the left mid-stance.
            u0 = match (was, cycle) {
                (Some(w), _) if w.travels() && now.travels() => phase,
                (_, Some(c)) if now != Use::Mark => c.mid_stance,
                _ => 0.0,
            };
        }
        // Walking and running are paced by the ground covered, marking time and jumping by time.
        let (local, c) = match (now, cycle) {
            (Use::Walk | Use::Run, Some(cy)) => {
                phase = u0 + (st.travelled - d0) / cy.stride.max(1e-6);
                cy.at(phase)
            }
            (_, Some(cy)) => {
                phase = u0 + (t - t0) * cy.fps / cy.poses.len() as f32;
                cy.at(phase)
            }
            _ => (g.stand.clone(), [true, true]),
        };
        // A new gait fades in from the last pose, a third of a second. Setting off from standing,
        // a foot down before and in the new gait stays held. Stopping (a walk or run into a stand
        // or marking time) and any change out of marking time take two steps: the foot nearer its
        // place in the new pose stays, the hips low enough for its leg to reach it, while the
        // other steps; then it steps to its place in a stand, or takes up its part in the gait.
        // Between walking and running, a foot is held where both gaits have it down (above).
        // Otherwise (into or out of a jump) no foot is held and the foot locking lifts any that
        // skims the ground.
        if since_change == 0.0 {
            let sets_off = was == Some(Use::Stand) && now != Use::Stand;
            // Stopping, or changing between marking time and anything but standing still.
            let stops = match was {
                Some(w) if w.travels() => matches!(now, Use::Stand | Use::Mark),
                Some(Use::Mark) => true,
                _ => false,
            };
            (stay, stepping) = (None, None);
            keep = if sets_off {
                last_c
            } else if let (true, Some((_, last)), Some(at)) = (stops, &prev, poses.last()) {
                // (Out of a run's flight, with no foot down, either may land and stay.)
                let (a, b) = (soles(h, last), soles(h, &local));
                let may = |k: usize| last_c[k] || !last_c.contains(&true);
                let off = |k: usize| if may(k) { (a[k][0] - b[k][0]).with_y(0.0).length() } else { f32::INFINITY };
                let k = if off(0) <= off(1) { 0 } else { 1 };
                stay = Some((k, foot_at(h, at, k)));
                [k == 0, k == 1]
            } else {
                [false, false]
            };
        } else if let (Some((k, _)), true) = (stay, since_change >= fade) {
            // The other foot is down beside it: now this one steps to its place (or, into a
            // gait, takes up its part in it).
            (since_change, stay, stepping, keep) = (0.0, None, Some(k), [k == 1, k == 0]);
        }
        let fading = prev.is_some() && since_change < fade;
        let (local, c) = match &prev {
            Some((_, last)) if since_change < fade => {
                let w = (since_change + 1.0) / (fade + 1.0);
                (
                    Pose {
                        root: last.root.lerp(local.root, w),
                        angles: last.angles.iter().zip(&local.angles).map(|(x, y)| x.lerp(*y, w)).collect(),
                    },
                    match handover {
                        Some((old, u, d)) => {
                            let was_down = old.at(u + (st.travelled - d) / old.stride.max(1e-6)).1;
                            [c[0] && was_down[0], c[1] && was_down[1]]
                        }
                        None => match (stepping, now) {
                            // The foot that stepped first stands and the other steps to its
                            // place; into marking time or a gait, each takes up its part.
                            (Some(_), Use::Stand) => keep,
                            (Some(_), _) => c,
                            _ => [0, 1].map(|k| (c[k] || stay.is_some()) && keep[k]),
                        },
                    },
                )
            }
            _ => (local, c),
        };
        since_change += 1.0;
        if since_change > fade {
            last_c = c;
        }
        let mut local = local;
        let mut placed = h.body.clamp(&place(h, local.clone(), st.pos, st.heading_deg)).0;
        if fading && stay.is_none() && c.contains(&true) {
            // The foot kept down stays on the ground: blending angles alone would push it into
            // the floor or lift it off, so the hips ride down or up with it instead.
            let so = soles(h, &placed);
            let low = (0..2).filter(|&k| c[k]).map(|k| so[k][0].y.min(so[k][1].y)).fold(f32::INFINITY, f32::min);
            placed.root.y += h.ground - low;
        }
        if let (true, Some((k, at))) = (fading, stay) {
            stand_on(h, &mut placed, k, at);
            // The fade goes on from the pose as held.
            let leg = &h.legs[k];
            for j in [Some(leg.hip), Some(leg.knee), leg.ankle].into_iter().flatten() {
                local.angles[j] = placed.angles[j];
            }
            local.root.y = placed.root.y;
        }
        prev = Some((now, local));
        poses.push(placed);
        contact.push(c);
    }
    lock_feet(h, &mut poses, &contact);
    Baked { name: sched.actor.clone(), fps, poses, contact }
}
