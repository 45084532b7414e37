//! The rig report: the JSON that `actorkit rig --json` prints and the studio reads.
//! Degrees, metres, Y up; the schema is documented in docs/rig-report.md.

use super::{FoundBy, Rig, Role};
use serde_json::{json, Value};

fn r4(v: f32) -> f64 {
    (v as f64 * 1e4).round() / 1e4
}

fn r2(v: f32) -> f64 {
    (v as f64 * 100.0).round() / 100.0
}

pub fn report(rig: &Rig) -> Value {
    let joints = &rig.skeleton.joints;
    let v3 = |v: glam::Vec3| json!([r4(v.x), r4(v.y), r4(v.z)]);
    let parts: Vec<Value> = rig
        .parts
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let file = &rig.model.parts[i];
            let mut o = json!({
                "name": p.name,
                "object": p.object,
                "triangles": p.triangles,
                "open_loops": p.open_loops,
                "role": match p.role { Role::Body => "body", Role::Accessory => "accessory", Role::Scenery => "scenery" },
                "joint": p.joint.map(|j| joints[j].name.clone()),
                "centre": v3(p.centre),
            });
            if let Some(h) = &file.parent_hint {
                o["file_parent"] = json!(h);
            }
            if let Some((name, at)) = &file.anchor_hint {
                o["file_bone"] = json!({"name": name, "origin": v3(*at)});
            }
            o
        })
        .collect();
    let js: Vec<Value> = joints
        .iter()
        .map(|j| {
            let mut limits = serde_json::Map::new();
            for (axis, r) in [("bend", j.limits.bend), ("askew", j.limits.askew), ("roll", j.limits.roll)] {
                if let Some([lo, hi]) = r {
                    limits.insert(axis.into(), json!([lo, hi]));
                }
            }
            let mut o = json!({
                "name": j.name,
                "kind": j.kind.as_str(),
                "side": match j.side { super::Side::Left => "left", super::Side::Right => "right", super::Side::Center => "center" },
                "parent": j.parent.map(|p| joints[p].name.clone()),
                "part": rig.parts[j.part].name,
                "position": v3(j.position),
                "found_by": j.found_by.as_str(),
                "limits": limits,
                "rest": {
                    "bend": r2(j.rest.bend.to_degrees() + j.limits.bend_zero),
                    "askew": r2(j.rest.askew.to_degrees()),
                    "roll": r2(j.rest.roll.to_degrees()),
                },
                "frame": {"bend": v3(j.frame.bend), "askew": v3(j.frame.askew), "roll": v3(j.frame.roll)},
            });
            if let Some(e) = j.end {
                o["end"] = v3(e);
            }
            o
        })
        .collect();
    let count = |f: FoundBy| joints.iter().filter(|j| j.found_by == f).count();
    json!({
        "root": joints.first().map(|j| j.name.clone()),
        "height": r4(rig.height),
        "facing": rig.facing,
        "humanoid": rig.humanoid,
        "body_plan": rig.body_plan.as_str(),
        "unit_guess": {"unit": rig.unit.name, "metres_per_unit": (rig.unit.metres as f64 * 1e6).round() / 1e6, "height_m": r4(rig.height * rig.unit.metres)},
        "legs": rig.legs.iter().map(|l| l.iter().map(|&j| joints[j].name.clone()).collect::<Vec<_>>()).collect::<Vec<_>>(),
        "limits_profile": rig.profile,
        "warnings": rig.warnings,
        "notes": rig.model.notes,
        "found": {"boundary": count(FoundBy::Boundary), "contact": count(FoundBy::Contact), "file": count(FoundBy::File), "inferred": count(FoundBy::Inferred)},
        "parts": parts,
        "joints": js,
    })
}
