//! BVH reader: the hierarchy (offsets, channel lists, End Sites) and the motion, as local
//! rotations per frame. Any channel order is accepted; counts from the file are checked against
//! the numbers actually present before anything is sized by them.

use crate::error::{Error, Result};
use glam::{Quat, Vec3};

const FMT: &str = "BVH";

#[derive(Debug, Clone, PartialEq)]
pub struct BvhJoint {
    pub name: String,
    pub parent: Option<usize>,
    pub offset: Vec3,
    pub channels: Vec<String>,
    /// Offset of the End Site, for a leaf.
    pub end: Option<Vec3>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Bvh {
    pub joints: Vec<BvhJoint>,
    pub frame_time: f32,
    /// Per frame: root position (if the root has position channels) and each joint's local rotation.
    pub root: Vec<Vec3>,
    pub rotations: Vec<Vec<Quat>>,
}

struct Tokens<'a> {
    words: Vec<(&'a str, usize)>,
    at: usize,
}

impl<'a> Tokens<'a> {
    fn next(&mut self) -> Result<(&'a str, usize)> {
        let w = self.words.get(self.at).copied().ok_or_else(|| Error::format(FMT, "the file ends too early"))?;
        self.at += 1;
        Ok(w)
    }
    fn expect(&mut self, want: &str) -> Result<()> {
        let (w, off) = self.next()?;
        if w != want {
            return Err(Error::format(FMT, format!("expected \"{want}\", found \"{w}\"")).at(off as u64));
        }
        Ok(())
    }
    fn number(&mut self) -> Result<f32> {
        let (w, off) = self.next()?;
        let v: f32 = w.parse().map_err(|_| Error::format(FMT, format!("\"{w}\" is not a number")).at(off as u64))?;
        if !v.is_finite() {
            return Err(Error::format(FMT, format!("\"{w}\" is not a finite number")).at(off as u64));
        }
        Ok(v)
    }
}

/// A BVH file: its HIERARCHY (joints, offsets, channels), then its MOTION (one line of channel
/// values per frame).
pub fn read(bytes: &[u8]) -> Result<Bvh> {
    let text =
        std::str::from_utf8(bytes).map_err(|e| Error::format(FMT, "not a BVH text file").at(e.valid_up_to() as u64))?;
    let mut t = Tokens { words: words(text), at: 0 };
    t.expect("HIERARCHY").map_err(|_| Error::format(FMT, "not a BVH file: it does not start with HIERARCHY").at(0))?;
    let joints = hierarchy(&mut t)?;
    let (frame_time, root, rotations) = motion(&mut t, &joints)?;
    Ok(Bvh { joints, frame_time, root, rotations })
}

/// The text's words with their byte offsets.
fn words(text: &str) -> Vec<(&str, usize)> {
    let mut words = Vec::new();
    let mut start = None;
    for (i, c) in text.char_indices() {
        match (c.is_whitespace(), start) {
            (false, None) => start = Some(i),
            (true, Some(s)) => {
                words.push((&text[s..i], s));
                start = None;
            }
            _ => {}
        }
    }
    if let Some(s) = start {
        words.push((&text[s..], s));
    }
    words
}

/// The joints up to MOTION, parents first.
fn hierarchy(t: &mut Tokens) -> Result<Vec<BvhJoint>> {
    let mut joints: Vec<BvhJoint> = Vec::new();
    let mut stack: Vec<usize> = Vec::new();
    loop {
        let (w, off) = t.next()?;
        match w {
            "ROOT" | "JOINT" => {
                let (name, _) = t.next()?;
                t.expect("{")?;
                t.expect("OFFSET")?;
                let offset = Vec3::new(t.number()?, t.number()?, t.number()?);
                t.expect("CHANNELS")?;
                let n = t.number()? as usize;
                if n > 6 {
                    return Err(
                        Error::format(FMT, format!("joint \"{name}\" has {n} channels; 6 at most")).at(off as u64)
                    );
                }
                let mut channels = Vec::new();
                for _ in 0..n {
                    channels.push(t.next()?.0.to_string());
                }
                joints.push(BvhJoint { name: name.into(), parent: stack.last().copied(), offset, channels, end: None });
                stack.push(joints.len() - 1);
            }
            "End" => {
                t.expect("Site")?;
                t.expect("{")?;
                t.expect("OFFSET")?;
                let e = Vec3::new(t.number()?, t.number()?, t.number()?);
                t.expect("}")?;
                if let Some(&j) = stack.last() {
                    joints[j].end = Some(e);
                }
            }
            "}" => {
                stack.pop().ok_or_else(|| Error::format(FMT, "unbalanced \"}\"").at(off as u64))?;
            }
            "MOTION" => break,
            other => return Err(Error::format(FMT, format!("unexpected \"{other}\" in the hierarchy")).at(off as u64)),
        }
    }
    if joints.is_empty() {
        return Err(Error::format(FMT, "the hierarchy has no joints"));
    }
    Ok(joints)
}

/// The frame time, and every frame's root position and joint rotations (the channels' order).
fn motion(t: &mut Tokens, joints: &[BvhJoint]) -> Result<(f32, Vec<Vec3>, Vec<Vec<Quat>>)> {
    t.expect("Frames:")?;
    let frames = t.number()? as usize;
    t.expect("Frame")?;
    t.expect("Time:")?;
    let frame_time = t.number()?;
    if frame_time <= 0.0 {
        return Err(Error::format(FMT, "Frame Time must be positive"));
    }
    let per_frame: usize = joints.iter().map(|j| j.channels.len()).sum();
    let available = t.words.len() - t.at;
    if frames.checked_mul(per_frame).is_none_or(|need| need > available) {
        return Err(Error::format(
            FMT,
            format!(
                "{frames} frames of {per_frame} channels need {} numbers but the file has {available}",
                frames.saturating_mul(per_frame)
            ),
        ));
    }
    let mut root = Vec::with_capacity(frames);
    let mut rotations = Vec::with_capacity(frames);
    for _ in 0..frames {
        let mut rot = Vec::with_capacity(joints.len());
        let mut pos = joints[0].offset;
        for (k, j) in joints.iter().enumerate() {
            let mut q = Quat::IDENTITY;
            for c in &j.channels {
                let v = t.number()?;
                match c.as_str() {
                    "Xrotation" => q *= Quat::from_rotation_x(v.to_radians()),
                    "Yrotation" => q *= Quat::from_rotation_y(v.to_radians()),
                    "Zrotation" => q *= Quat::from_rotation_z(v.to_radians()),
                    "Xposition" if k == 0 => pos.x = v,
                    "Yposition" if k == 0 => pos.y = v,
                    "Zposition" if k == 0 => pos.z = v,
                    _ => {}
                }
            }
            rot.push(q);
        }
        root.push(pos);
        rotations.push(rot);
    }
    Ok((frame_time, root, rotations))
}
