//! Line of sight: from an actor's eyes to a point or to another actor's eyes, over time, blocked
//! by box props and by other actors' bodies (upright cylinders as tall as the actor, a fifth of
//! its height across).

use super::format::Scene;
use super::schedule::Schedule;
use glam::{Vec2, Vec3};

/// A box prop as the sight test sees it: centre, half sizes, rotation about Y (radians).
#[derive(Debug, Clone, PartialEq)]
pub struct Block {
    pub name: String,
    pub centre: Vec3,
    pub half: Vec3,
    pub yaw: f32,
}

/// The props of a scene as sight blocks: a box as itself, a model prop as its bounding box in
/// its own frame. `models[i]` is prop i's imported file (None for a box, or not loaded).
pub fn blocks(scene: &Scene, models: &[Option<crate::Model>]) -> Vec<Block> {
    scene
        .props
        .iter()
        .enumerate()
        .filter_map(|(i, p)| {
            let (offset, half) = super::props::extent(p, models.get(i).and_then(Option::as_ref))?;
            let yaw = p.rotation.to_radians();
            Some(Block {
                name: p.name.clone(),
                centre: Vec3::from_array(p.position) + glam::Quat::from_rotation_y(yaw) * offset,
                half,
                yaw,
            })
        })
        .collect()
}

/// Where the segment a → b first enters the box, as a fraction of the way (slab method in the
/// box's own frame); None if it misses.
fn hit_block(a: Vec3, b: Vec3, k: &Block) -> Option<f32> {
    let (s, c) = (crate::geom::sin(k.yaw), crate::geom::cos(k.yaw));
    // World → box frame: undo the yaw about Y.
    let local = |p: Vec3| {
        let d = p - k.centre;
        Vec3::new(c * d.x - s * d.z, d.y, s * d.x + c * d.z)
    };
    let (la, lb) = (local(a), local(b));
    let d = lb - la;
    let (mut t0, mut t1) = (0.0f32, 1.0f32);
    for i in 0..3 {
        if d[i].abs() < 1e-9 {
            if la[i].abs() > k.half[i] {
                return None;
            }
            continue;
        }
        let (u, v) = ((-k.half[i] - la[i]) / d[i], (k.half[i] - la[i]) / d[i]);
        t0 = t0.max(u.min(v));
        t1 = t1.min(u.max(v));
        if t0 > t1 {
            return None;
        }
    }
    Some(t0)
}

/// Where the segment first enters an upright cylinder (ground at y = 0), as a fraction.
fn hit_cylinder(a: Vec3, b: Vec3, centre: Vec2, radius: f32, height: f32) -> Option<f32> {
    let (pa, pb) = (Vec2::new(a.x, a.z) - centre, Vec2::new(b.x, b.z) - centre);
    let d = pb - pa;
    let (qa, qb, qc) = (d.dot(d), 2.0 * pa.dot(d), pa.dot(pa) - radius * radius);
    let ts: Vec<f32> = if qa < 1e-12 {
        if qc <= 0.0 {
            vec![0.0, 1.0]
        } else {
            vec![]
        }
    } else {
        let disc = qb * qb - 4.0 * qa * qc;
        if disc < 0.0 {
            vec![]
        } else {
            let r = disc.sqrt();
            vec![(-qb - r) / (2.0 * qa), (-qb + r) / (2.0 * qa)]
        }
    };
    if ts.len() < 2 {
        return None;
    }
    let (t0, t1) = (ts[0].max(0.0), ts[1].min(1.0));
    if t0 > t1 {
        return None;
    }
    // Inside the cylinder's height over some of [t0, t1]?
    let y = |t: f32| a.y + (b.y - a.y) * t;
    let (y0, y1) = (y(t0), y(t1));
    if y0.min(y1) > height || y0.max(y1) < 0.0 {
        return None;
    }
    Some(t0)
}

/// One actor as the sight test sees it.
#[derive(Debug, Clone)]
pub struct Figure<'a> {
    pub schedule: &'a Schedule,
    pub height: f32,
    pub eye: f32,
}

/// What an observer sees of a target at time t: visible, the distance, and what blocks it.
#[derive(Debug, Clone, PartialEq)]
pub struct Sight {
    pub visible: bool,
    pub distance: f32,
    pub blocked_by: Option<String>,
}

/// Sight from actor `from` to `target` (a point, or actor `to`'s eyes) at time t.
pub fn look(figures: &[Figure], blocks: &[Block], from: usize, to: Option<usize>, point: Vec3, t: f32) -> Sight {
    let eye = |i: usize| {
        let s = figures[i].schedule.state(t);
        Vec3::new(s.pos.x, figures[i].eye, s.pos.y)
    };
    let (a, b) = (eye(from), to.map(eye).unwrap_or(point));
    let mut first: Option<(f32, String)> = None;
    let mut consider = |hit: Option<f32>, name: &str| {
        if let Some(h) = hit {
            if h > 1e-4 && h < 1.0 - 1e-4 && first.as_ref().is_none_or(|f| h < f.0) {
                first = Some((h, name.to_string()));
            }
        }
    };
    for k in blocks {
        consider(hit_block(a, b, k), &k.name);
    }
    for (i, f) in figures.iter().enumerate() {
        if i == from || Some(i) == to {
            continue;
        }
        let p = f.schedule.state(t).pos;
        consider(hit_cylinder(a, b, p, 0.1 * f.height, f.height), &f.schedule.actor);
    }
    Sight { visible: first.is_none(), distance: a.distance(b), blocked_by: first.map(|f| f.1) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn boxes_and_cylinders_block_what_they_cross() {
        let wall =
            Block { name: "wall".into(), centre: Vec3::new(0.0, 1.0, 2.5), half: Vec3::new(1.0, 1.0, 0.1), yaw: 0.0 };
        let (a, b) = (Vec3::new(0.0, 1.6, 0.0), Vec3::new(0.0, 1.6, 5.0));
        assert!((hit_block(a, b, &wall).unwrap() - 2.4 / 5.0).abs() < 1e-5);
        assert!(hit_block(a, Vec3::new(3.0, 1.6, 5.0), &wall).is_none(), "passes beside it (x = 1.5 at the wall)");
        assert!(hit_block(Vec3::new(0.0, 2.5, 0.0), Vec3::new(0.0, 2.5, 5.0), &wall).is_none(), "passes over it");
        // Turned 90°, the same wall runs along z and no longer blocks a line along x = 0?
        let turned = Block { yaw: std::f32::consts::FRAC_PI_2, ..wall.clone() };
        assert!(hit_block(a, b, &turned).is_some(), "it now lies along the line");
        assert!(hit_block(Vec3::new(2.0, 1.6, 0.0), Vec3::new(2.0, 1.6, 5.0), &turned).is_none());
        let h = hit_cylinder(a, b, Vec2::new(0.0, 3.0), 0.2, 1.8).unwrap();
        assert!((h - 2.8 / 5.0).abs() < 1e-5, "{h}");
        assert!(hit_cylinder(a, b, Vec2::new(0.5, 3.0), 0.2, 1.8).is_none());
        assert!(
            hit_cylinder(Vec3::new(0.0, 2.0, 0.0), Vec3::new(0.0, 2.0, 5.0), Vec2::new(0.0, 3.0), 0.2, 1.8).is_none(),
            "over a head"
        );
    }
}
