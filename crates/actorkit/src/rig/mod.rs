//! Rig: [`Model`] → [`Rig`] — the automatic skeleton of paper §2, extended to closed parts.
//! A row of steps, one module each; their thresholds are the [`tuning::TUNING`] table.
//!
//! 1. `parts`: per part, open boundary loops (edge-use counting), centre, bounds; flat parts far
//!    larger than the body are scenery.
//! 2. `links`: joints where loops of two parts coincide; parts still apart meet where their
//!    surfaces touch or interpenetrate (`contact`: the centre of the contact region).
//! 3. `accessories`: small parts sitting on or inside another ride on it.
//! 4. `tree`: a maximum spanning forest of the links by strength, hung from the chest-like root
//!    (most links, nearest the centre of mass).
//! 5. `humanoid`: names, kinds and sides; the model is turned to face +Z and rigged again.
//! 6. `skeleton` (with `anatomy`): joints, bones, anatomical frames, rest angles, limits, warnings.

mod accessories;
pub mod anatomy;
pub mod boundary;
pub mod contact;
pub mod humanoid;
mod infer;
mod legged;
mod links;
pub mod nodes;
mod parts;
pub mod report;
mod skeleton;
pub mod skin;
mod stand;
mod tree;
pub mod tuning;
pub mod units;

use crate::error::{Error, Result};
use crate::model::Model;
use anatomy::{Angles, Frame, JointKind, Limits, Profile, Side};
use glam::{Quat, Vec3};
pub use nodes::BodyPlan;
use parts::{analyse, body_bounds, find_scenery};
use serde::{Deserialize, Serialize};
use skeleton::{finish, Built};
use tree::build_tree;

#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct RigOptions {
    /// Name of the part to use as root (matched against part and object names, case-insensitively).
    pub root: Option<String>,
    /// Rescale the model so that the actor is this tall (metres).
    pub height: Option<f32>,
    /// Limit profile; when absent, the bundled table for the body plan (`Profile::for_plan`: the
    /// human table of GB 10000-88 for bipeds).
    pub profile: Option<Profile>,
    /// Rig in metres: a model whose height says it is in another unit (`units::guess`) is
    /// scaled to metres first, so motions get real speeds and times. Ignored with `height`.
    pub metric: bool,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum Role {
    Body,
    Accessory,
    Scenery,
}

/// How a joint was found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum FoundBy {
    /// Coinciding open boundary loops of the two parts (the paper's method).
    Boundary,
    /// Where the surfaces touch, overlap or come closest.
    Contact,
    /// The file's own hierarchy (the parts do not meet).
    File,
    /// The root: its part's centre.
    Centre,
    /// Inside a whole-limb chunk, cut there (`infer`): knees and elbows of one-piece limbs.
    Inferred,
}

impl FoundBy {
    pub fn as_str(self) -> &'static str {
        match self {
            FoundBy::Boundary => "boundary",
            FoundBy::Contact => "contact",
            FoundBy::File => "file",
            FoundBy::Centre => "centre",
            FoundBy::Inferred => "inferred",
        }
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Joint {
    pub name: String,
    pub kind: JointKind,
    pub side: Side,
    pub parent: Option<usize>,
    /// The part this joint moves (its accessories ride along).
    pub part: usize,
    /// World position in the bind pose.
    pub position: Vec3,
    pub found_by: FoundBy,
    /// End point for a leaf: the far end of its part (top of the head, tip of a hand).
    pub end: Option<Vec3>,
    /// Axes in the parent's neutral frame.
    pub frame: Frame,
    pub limits: Limits,
    /// The bind pose's angles from neutral (radians; `limits.bend_zero` not added).
    pub rest: Angles,
    /// World rotation from the neutral pose to the bind pose of this joint's bone.
    pub rest_world: Quat,
}

/// Joints in parent-before-child order.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Skeleton {
    pub joints: Vec<Joint>,
}

impl Skeleton {
    pub fn find(&self, name: &str) -> Option<usize> {
        self.joints.iter().position(|j| j.name == name)
    }
}

#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct PartInfo {
    pub name: String,
    pub object: String,
    pub triangles: usize,
    pub open_loops: usize,
    pub role: Role,
    /// The joint that moves this part (for an accessory, its host's joint).
    pub joint: Option<usize>,
    pub centre: Vec3,
}

#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct Rig {
    /// The model as rigged: rescaled and turned to face +Z where that was asked or needed.
    pub model: Model,
    pub skeleton: Skeleton,
    pub parts: Vec<PartInfo>,
    pub height: f32,
    /// Which way the actor faces after rigging, and why.
    pub facing: String,
    pub humanoid: bool,
    /// The unit the file is most likely in (for its height and body plan).
    pub unit: units::Unit,
    /// How many legs carry the body, and each leg's joints from the body down to the foot.
    pub body_plan: BodyPlan,
    pub legs: Vec<Vec<usize>>,
    pub warnings: Vec<String>,
    pub profile: String,
}

impl Rig {
    /// The vertices of every part joint `j` moves (its accessories included; not scenery).
    pub fn points_moved_by(&self, j: usize) -> Vec<Vec3> {
        (self.parts.iter().enumerate())
            .filter(|(_, p)| p.role != Role::Scenery && p.joint == Some(j))
            .flat_map(|(i, _)| self.model.parts[i].positions.iter().copied())
            .collect()
    }
}

/// Rigs a model. Fails only on input it cannot use (no body, an unknown `--root` name, a bad
/// height); everything else it notices becomes a warning in the rig.
pub fn rig(model: &Model, opts: &RigOptions) -> Result<Rig> {
    rig_owned(model.clone(), opts)
}

/// [`rig`] for a model the caller hands over (no copy: the rig keeps it).
pub fn rig_owned(model: Model, opts: &RigOptions) -> Result<Rig> {
    rig_reporting(model, opts, &mut |_| {})
}

/// [`rig_owned`], naming each step as it starts (`loops`, `contacts`, `whole-limb joints`,
/// `facing`, `anatomy`): a page shows them while a large model rigs.
pub fn rig_reporting(model: Model, opts: &RigOptions, progress: &mut dyn FnMut(&str)) -> Result<Rig> {
    if !opts.metric || opts.height.is_some() {
        return rig_as_is(model, opts, progress);
    }
    let kept = model.clone();
    let r = rig_as_is(model, opts, progress)?;
    if r.unit.metres == 1.0 {
        return Ok(r);
    }
    let mut metres = kept;
    metres.scale(r.unit.metres);
    // The rig is in metres now (its own unit guess says so); the warning keeps what was read.
    progress("in metres");
    let mut rigged = rig_as_is(metres, opts, progress)?;
    rigged.warnings.insert(
        0,
        format!(
            "the model is {:.3} units tall: read as {} and rigged in metres ({:.3} m)",
            r.height, r.unit.name, rigged.height
        ),
    );
    Ok(rigged)
}

/// [`rig_owned`] in the file's own units.
fn rig_as_is(mut model: Model, opts: &RigOptions, progress: &mut dyn FnMut(&str)) -> Result<Rig> {
    if model.parts.is_empty() {
        return Err(Error::Input("the model has no parts".into()));
    }
    progress("loops");
    let mut geo = analyse(&model);
    let mut scenery = find_scenery(&geo);
    if scenery.iter().all(|s| *s) {
        return Err(Error::Input("the model holds only scenery".into()));
    }
    let height = scale_to_height(&mut model, &mut geo, &scenery, opts.height)?;
    let mut hints = Vec::new();
    let mut contacts = links::ContactCache::default();
    progress("contacts");
    let mut tree = build_tree(&model, &geo, &scenery, height, opts, &hints, &mut contacts)?;
    // Whole-limb chunks: cut them at the joints they lack and rig the pieces.
    let splits = infer::plan(&model, &geo, &tree);
    if !splits.is_empty() {
        progress("whole-limb joints");
        hints = infer::apply(&mut model, &splits);
        for s in &splits {
            contacts.forget(s.part);
        }
        scenery.resize(model.parts.len(), false);
        geo = analyse(&model);
        tree = build_tree(&model, &geo, &scenery, height, opts, &hints, &mut contacts)?;
    }
    let mut facing = "+Z (as in the file; no facing cue)".to_string();
    if let Some((f, cue)) = tree.naming.facing.clone() {
        let quarters = if f == Vec3::Z {
            0
        } else if f == -Vec3::Z {
            2
        } else if f == Vec3::X {
            3
        } else {
            1
        };
        let was = axis_name(f);
        if quarters != 0 {
            progress("facing");
            model.turn_y(quarters);
            for h in hints.iter_mut().flatten() {
                h.at = h.at.map(|p| crate::model::turned_y(p, quarters));
            }
            contacts.turn(quarters);
            geo = analyse(&model);
            tree = build_tree(&model, &geo, &scenery, height, opts, &hints, &mut contacts)?;
            facing = format!("+Z (from the {cue}; the file faced {was}, turned to +Z)");
        } else {
            facing = format!("+Z (from the {cue})");
        }
    }
    // A leg posed off the ground (resting on the other) stands before the anatomy reads it.
    stand::stand_legs(&mut model, &mut geo, &mut tree, &scenery);
    let profile = opts.profile.clone().unwrap_or_else(|| Profile::for_plan(tree.naming.plan, tree.naming.humanoid));
    progress("anatomy");
    Ok(finish(Built { model, geo, scenery, tree, height }, profile, facing))
}

/// The actor's height: the body's vertical extent, or `target` metres after rescaling the model
/// to it (then `geo` is measured again); a flat model's largest extent.
fn scale_to_height(model: &mut Model, geo: &mut Vec<parts::Geo>, scenery: &[bool], target: Option<f32>) -> Result<f32> {
    let mut height = body_bounds(geo, scenery).size().y;
    if let Some(target) = target {
        if !(target.is_finite() && target > 0.0) {
            return Err(Error::Input(format!("height must be a positive number of metres, not {target}")));
        }
        if height <= 0.0 {
            return Err(Error::Input("the model is flat, so it cannot be scaled to a height".into()));
        }
        model.scale(target / height);
        *geo = analyse(model);
        height = target;
    }
    if height <= 0.0 {
        height = body_bounds(geo, scenery).size().max_element();
    }
    if height <= 0.0 {
        return Err(Error::Input("the model has no extent".into()));
    }
    Ok(height)
}

fn axis_name(f: Vec3) -> &'static str {
    match (f.x, f.z) {
        (x, _) if x > 0.5 => "+X",
        (x, _) if x < -0.5 => "-X",
        (_, z) if z < -0.5 => "-Z",
        _ => "+Z",
    }
}
