//! What `actorkit animate --motion SPEC` makes: one motion (`walk`), a sequence with generated
//! transitions (`walk,run,walk`), or a blend (`walk:60+run:40`); then amplitude factors,
//! in-between count and interpolation applied.

use super::edit::{self, Clamp, Transition};
use super::footfalls;
use super::gait::{self, Gait};
use super::humanoid::Humanoid;
use super::legged::Legged;
use crate::clip::{Clip, Interp};
use crate::pose::Body;
use crate::{Error, Result};

#[derive(Debug, Clone)]
pub struct Request {
    pub spec: String,
    pub options: gait::Options,
    pub interp: Interp,
    /// (joint name, kind or "all"; factor).
    pub amplitude: Vec<(String, f32)>,
    pub inbetweens: Option<u32>,
}

#[derive(Debug, Clone)]
pub struct Made {
    pub clip: Clip,
    pub transitions: Vec<Transition>,
    pub clamps: Vec<Clamp>,
}

fn gait_of(name: &str) -> Result<Gait> {
    Gait::parse(name.trim())
        .ok_or_else(|| Error::Input(format!("unknown motion \"{name}\": use walk, run, jump, mark-time or stand")))
}

/// A humanoid's motion.
pub fn make(h: &Humanoid, r: &Request) -> Result<Made> {
    make_using(h, r, &[])
}

/// [`make`] where `@NAME` in the spec is one of `clips` (a captured clip blended with a walk,
/// `@capture:50+walk:50`, or entered from a walk, `walk,@capture`).
pub fn make_using(h: &Humanoid, r: &Request, clips: &[Clip]) -> Result<Made> {
    make_with(&h.body, r, &|name| named(clips, name).unwrap_or_else(|| gait::synthesize(h, gait_of(name)?, &r.options)))
}

/// A many-legged body's motion (its gaits by name: `walk,trot,gallop`; `@NAME` one of `clips`).
pub fn make_legged(g: &Legged, r: &Request, clips: &[Clip]) -> Result<Made> {
    make_with(&g.body, r, &|name| {
        named(clips, name).unwrap_or_else(|| footfalls::synthesize(g, name.trim(), &r.options))
    })
}

/// `@NAME`: the clip of that name (None: not a clip reference).
fn named(clips: &[Clip], name: &str) -> Option<Result<Clip>> {
    let n = name.trim().strip_prefix('@')?;
    Some(
        clips
            .iter()
            .find(|c| c.name == n)
            .cloned()
            .ok_or_else(|| Error::Input(format!("no clip \"{n}\" to use in the motion"))),
    )
}

/// The motion of a request, each named motion made by `synthesize`.
fn make_with(body: &Body, r: &Request, synthesize: &dyn Fn(&str) -> Result<Clip>) -> Result<Made> {
    let spec = r.spec.trim();
    let mut transitions = Vec::new();
    let mut clip = if spec.contains('+') {
        let mut parts = Vec::new();
        for p in spec.split('+') {
            let (name, w) = p
                .split_once(':')
                .ok_or_else(|| Error::Input(format!("blend part \"{p}\" needs a weight: walk:60+run:40")))?;
            let w: f32 = w
                .trim()
                .trim_end_matches('%')
                .parse()
                .map_err(|_| Error::Input(format!("blend weight \"{w}\" is not a number")))?;
            parts.push((synthesize(name)?, w / 100.0));
        }
        let refs: Vec<(&Clip, f32)> = parts.iter().map(|(c, w)| (c, *w)).collect();
        edit::blend(body, &refs)?
    } else {
        let names: Vec<&str> = spec.split(',').collect();
        let mut clip = synthesize(names[0])?;
        for name in &names[1..] {
            let next = synthesize(name)?;
            // Leave the current motion two thirds in, enter the next in its middle half.
            let at = (clip.last_frame() as f32 * if transitions.is_empty() { 0.66 } else { 0.85 }) as u32;
            let at = at.max(clip.last_frame().saturating_sub(next.last_frame()) / 2);
            let last = next.last_frame();
            let (c, t) = edit::transition_within(body, &clip, at, &next, last / 4..=last * 3 / 4)?;
            clip = c;
            transitions.push(t);
        }
        clip
    };
    clip.interp = r.interp;
    let mut clamps = Vec::new();
    for (what, t) in &r.amplitude {
        let joints = edit::select(body, what)?;
        let (c, mut cl) = edit::amplitude(body, &clip, &joints, *t)?;
        clip = c;
        clamps.append(&mut cl);
    }
    if let Some(n) = r.inbetweens {
        clip = edit::set_inbetweens(&clip, n);
    }
    Ok(Made { clip, transitions, clamps })
}
