//! BVH (Biovision hierarchy) of baked clips.
//!
//! Conventions: metres, Y up; the root has 6 channels (`Xposition Yposition Zposition Zrotation
//! Xrotation Yrotation`, the position absolute), every other joint 3 (`Zrotation Xrotation
//! Yrotation`), in degrees; a channel list is applied in its order, so a joint's local rotation
//! is Rz·Rx·Ry. Offsets are the bind pose (joint rotations are relative to it, as in the glb).
//! Leaves get an End Site at the far end of their part. Joint names are the rig report's.

use crate::motion::bake::Baked;
use crate::pose::Body;
use crate::rig::Rig;
use glam::EulerRot;
use std::fmt::Write;

pub fn write(rig: &Rig, clip: &Baked) -> String {
    let body = Body::new(rig);
    let j = &rig.skeleton.joints;
    let mut s = String::from("HIERARCHY\n");
    fn node(s: &mut String, rig: &Rig, i: usize, depth: usize) {
        let j = &rig.skeleton.joints;
        let pad = "  ".repeat(depth);
        let off = match j[i].parent {
            Some(p) => j[i].position - j[p].position,
            None => j[i].position,
        };
        let _ = writeln!(s, "{pad}{} {}", if depth == 0 { "ROOT" } else { "JOINT" }, j[i].name);
        let _ = writeln!(s, "{pad}{{");
        let _ = writeln!(s, "{pad}  OFFSET {:.6} {:.6} {:.6}", off.x, off.y, off.z);
        if depth == 0 {
            let _ = writeln!(s, "{pad}  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation");
        } else {
            let _ = writeln!(s, "{pad}  CHANNELS 3 Zrotation Xrotation Yrotation");
        }
        let kids: Vec<usize> = (0..j.len()).filter(|&k| j[k].parent == Some(i)).collect();
        for &k in &kids {
            node(s, rig, k, depth + 1);
        }
        if kids.is_empty() {
            let e = j[i].end.map(|e| e - j[i].position).unwrap_or(glam::Vec3::new(0.0, 0.05, 0.0));
            let _ =
                writeln!(s, "{pad}  End Site\n{pad}  {{\n{pad}    OFFSET {:.6} {:.6} {:.6}\n{pad}  }}", e.x, e.y, e.z);
        }
        let _ = writeln!(s, "{pad}}}");
    }
    node(&mut s, rig, 0, 0);
    // Channel data follows the hierarchy's depth-first order.
    let mut order = Vec::new();
    fn dfs(j: &[crate::rig::Joint], i: usize, out: &mut Vec<usize>) {
        out.push(i);
        for k in 0..j.len() {
            if j[k].parent == Some(i) {
                dfs(j, k, out);
            }
        }
    }
    dfs(j, 0, &mut order);
    let _ = writeln!(s, "MOTION\nFrames: {}\nFrame Time: {:.8}", clip.poses.len(), 1.0 / clip.fps);
    for p in &clip.poses {
        let mut line = format!("{:.6} {:.6} {:.6}", p.root.x, p.root.y, p.root.z);
        for &i in &order {
            let (z, x, y) = body.local(i, p.angles[i]).to_euler(EulerRot::ZXY);
            let _ = write!(line, " {:.6} {:.6} {:.6}", z.to_degrees(), x.to_degrees(), y.to_degrees());
        }
        s.push_str(&line);
        s.push('\n');
    }
    s
}
