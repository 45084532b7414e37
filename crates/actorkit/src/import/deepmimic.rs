//! DeepMimic motion clips (the humanoid3d character's reference motions, as PyBullet ships
//! them): JSON `{"Loop": "wrap" | "none", "Frames": [[…], …]}`, each frame 44 numbers — its
//! duration (s), the root's position (x, y, z; Y up, facing +X, right +Z) and rotation (w, x, y, z),
//! then chest, neck, right hip (quaternions), right knee (radians), right ankle, right shoulder
//! (quaternions), right elbow (radians), and the same for the left. Read for the legs, the only
//! joints measured against. Every number is checked; nothing is sized by a count in the file.

use crate::error::{Error, Result};
use glam::{Quat, Vec3};

const FMT: &str = "DeepMimic motion";

/// Numbers in one frame, and where each leg's joints start among them (hip quaternion, knee
/// angle, ankle quaternion): right, then left.
const FRAME_LEN: usize = 44;
const RIGHT_LEG: usize = 16;
const LEFT_LEG: usize = 30;

/// One frame's legs. Index 0 is the left leg, 1 the right (as actorkit's traces).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame {
    pub root: Vec3,
    pub root_rot: Quat,
    pub hip: [Quat; 2],
    /// Knee rotation about the character's lateral axis (radians; flexion is negative).
    pub knee: [f32; 2],
    pub ankle: [Quat; 2],
}

#[derive(Debug, Clone, PartialEq)]
pub struct DeepMimic {
    /// The clip repeats (its last frame is its first moved on by one cycle).
    pub looped: bool,
    /// Seconds per frame (the first frame's duration).
    pub dt: f32,
    pub frames: Vec<Frame>,
}

#[derive(serde::Deserialize)]
#[serde(rename_all = "PascalCase")]
struct File {
    #[serde(default)]
    r#loop: Option<String>,
    frames: Vec<Vec<f64>>,
}

pub fn read(bytes: &[u8]) -> Result<DeepMimic> {
    let file: File = serde_json::from_slice(bytes).map_err(|e| {
        Error::format(FMT, format!("not a clip: {e} (expected {{\"Loop\": …, \"Frames\": [[44 numbers], …]}})"))
    })?;
    if file.frames.len() < 2 {
        return Err(Error::format(FMT, "a clip needs at least two frames"));
    }
    let frames = (file.frames.iter().enumerate())
        .map(|(i, f)| frame(f).map_err(|e| Error::format(FMT, format!("frame {i}: {e}"))))
        .collect::<Result<Vec<_>>>()?;
    let dt = file.frames[0][0] as f32;
    if !(dt.is_finite() && dt > 1e-4) {
        return Err(Error::format(FMT, format!("frame 0: a duration of {dt} s")));
    }
    crate::clip::check_length(dt * frames.len() as f32, 1.0 / dt)?;
    Ok(DeepMimic { looped: file.r#loop.as_deref() == Some("wrap"), dt, frames })
}

fn frame(v: &[f64]) -> std::result::Result<Frame, String> {
    if v.len() != FRAME_LEN {
        return Err(format!("{} numbers, not {FRAME_LEN}", v.len()));
    }
    if let Some(j) = v.iter().position(|x| !x.is_finite() || x.abs() > 1e6) {
        return Err(format!("number {j} is {}", v[j]));
    }
    let n = |i: usize| v[i] as f32;
    let quat = |i: usize| -> std::result::Result<Quat, String> {
        let q = Quat::from_xyzw(n(i + 1), n(i + 2), n(i + 3), n(i));
        let len = q.length();
        if len < 1e-3 {
            return Err(format!("the quaternion at number {i} is zero"));
        }
        Ok(q / len)
    };
    let leg =
        |at: usize| -> std::result::Result<(Quat, f32, Quat), String> { Ok((quat(at)?, n(at + 4), quat(at + 5)?)) };
    let (r, l) = (leg(RIGHT_LEG)?, leg(LEFT_LEG)?);
    Ok(Frame {
        root: Vec3::new(n(1), n(2), n(3)),
        root_rot: quat(4)?,
        hip: [l.0, r.0],
        knee: [l.1, r.1],
        ankle: [l.2, r.2],
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame_text(knee: f32) -> String {
        let mut v = vec![0.0f32; FRAME_LEN];
        v[0] = 0.0333;
        v[2] = 0.85;
        for q in [4, 8, 12, 16, 21, 25, 30, 35, 39] {
            v[q] = 1.0;
        }
        v[20] = knee;
        v[34] = 2.0 * knee;
        format!("[{}]", v.iter().map(|x| x.to_string()).collect::<Vec<_>>().join(","))
    }

    #[test]
    fn reads_the_legs_of_each_frame() {
        let text = format!("{{\"Loop\": \"wrap\", \"Frames\": [{}, {}]}}", frame_text(-0.5), frame_text(-1.0));
        let d = read(text.as_bytes()).unwrap();
        assert!(d.looped);
        assert!((d.dt - 0.0333).abs() < 1e-6);
        assert_eq!(d.frames.len(), 2);
        assert_eq!(d.frames[1].knee, [-2.0, -1.0], "left (from number 34), right (number 20)");
        assert!((d.frames[0].root.y - 0.85).abs() < 1e-6);
        assert_eq!(d.frames[0].hip[0], Quat::IDENTITY);
    }

    #[test]
    fn a_short_frame_or_a_bad_number_is_one_clear_error() {
        let short = "{\"Frames\": [[0.03, 1, 2], [0.03, 1, 2]]}";
        let e = read(short.as_bytes()).unwrap_err().to_string();
        assert!(e.contains("frame 0") && e.contains("3 numbers, not 44"), "{e}");
        let text = format!("{{\"Frames\": [{}, {}]}}", frame_text(-0.5), frame_text(-0.5).replace("0.85", "1e300"));
        let e = read(text.as_bytes()).unwrap_err().to_string();
        assert!(e.contains("frame 1") && e.contains("number 2"), "{e}");
        assert!(read(b"{\"Frames\": []}").is_err());
        assert!(read(b"not json").unwrap_err().to_string().contains("not a clip"));
    }
}
