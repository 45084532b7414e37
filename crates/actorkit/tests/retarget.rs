//! Motion capture onto rigs: the shared CMU walks on the default actor and on RobotExpressive.

mod common;

use actorkit::import::bvh;
use actorkit::motion::capture_names::{read_name, Segment};
use actorkit::motion::curves;
use actorkit::motion::humanoid::Humanoid;
use actorkit::motion::retarget::{self, Options};

fn mannequin() -> actorkit::Rig {
    let m =
        actorkit::import::import(actorkit::import::Format::Tds, &actorkit::mannequin::tds_bytes(), &|_| None).unwrap();
    actorkit::rig::rig(&m, &Default::default()).unwrap()
}

#[test]
fn names_of_the_common_skeletons_say_their_segments() {
    let cases = [
        ("CC_Base_L_Thigh", Some((Segment::Thigh, Some(0)))),
        ("CC_Base_R_Calf", Some((Segment::Shin, Some(1)))),
        ("mixamorig:LeftUpLeg", Some((Segment::Thigh, Some(0)))),
        ("mixamorig:LeftLeg", Some((Segment::Shin, Some(0)))),
        ("mixamorig:RightForeArm", Some((Segment::Forearm, Some(1)))),
        ("mixamorig:RightArm", Some((Segment::UpperArm, Some(1)))),
        ("LeftFoot", Some((Segment::Foot, Some(0)))),
        ("Bip01 L Thigh", Some((Segment::Thigh, Some(0)))),
        ("Bip01 R UpperArm", Some((Segment::UpperArm, Some(1)))),
        ("lfemur", Some((Segment::Thigh, Some(0)))),
        ("rtibia", Some((Segment::Shin, Some(1)))),
        ("rhumerus", Some((Segment::UpperArm, Some(1)))),
        ("lowerback", None),
        ("lhipjoint", None),
        ("Hips", Some((Segment::Pelvis, None))),
        ("CC_Base_Spine02", Some((Segment::Spine, None))),
        ("LeftShoulder", None),
    ];
    for (name, want) in cases {
        assert_eq!(read_name(name), want, "{name}");
    }
}

/// Retargets a shared capture onto a rig and bakes it: (retargeted, baked, rig measurements, violations).
fn onto(
    rig: &actorkit::Rig,
    capture: &str,
) -> Option<(retarget::Retargeted, actorkit::motion::bake::Baked, actorkit::motion::measure::Report, usize)> {
    let b = bvh::read(&common::asset(capture)?).unwrap();
    let h = Humanoid::new(rig).unwrap();
    let r = retarget::retarget(&h, &b, &Options::default()).unwrap();
    let baked = retarget::bake(&h, &r);
    let m = actorkit::motion::measure::measure(&actorkit::motion::measure::track(&h, &baked));
    let v = actorkit::motion::measure::violations(&h.body, &baked.poses);
    Some((r, baked, m, v))
}

#[test]
fn the_cmu_walks_on_the_default_actor_plant_their_feet_and_bend_their_knees_as_captured() {
    let rig = mannequin();
    for (capture, t_pose) in [("motion/cmu_07_02_walk.bvh", false), ("motion/cmu_07_12_walk.bvh", true)] {
        let Some((r, baked, m, violations)) = onto(&rig, capture) else { return };
        // Every frame but a leading T-pose, at the capture's rate; legs, arms, spine, neck matched.
        assert_eq!(r.skipped_t_pose, t_pose, "{capture}");
        assert_eq!(baked.poses.len(), r.frames.1 - r.frames.0 + 1);
        assert!((baked.fps - 60.0).abs() < 0.01);
        let matched: Vec<&str> = r.mapping.pairs.iter().map(|(a, _)| a.as_str()).collect();
        for j in ["knee_l", "knee_r", "hip_l", "ankle_r", "elbow_l", "shoulder_r"] {
            assert!(matched.iter().any(|m| m.starts_with(j)), "{capture}: {j} not matched in {matched:?}");
        }
        assert!(r.mapping.left_out.iter().any(|n| n.contains("Index")), "fingers the rig lacks are left out");
        // The capture skates (several cm by the stance rule); the retargeted feet do not.
        assert!(r.source.max_slip_cm > 2.0, "{capture}: capture skate {}", r.source.max_slip_cm);
        assert!(m.max_slip_cm <= 1.0, "{capture}: worst slip {} cm", m.max_slip_cm);
        assert_eq!(violations, 0, "{capture}");
        // The knee bends as the captured knee does (its peak, at the actor's size).
        for k in 0..2 {
            let (got, want) = (m.knee_peak_deg[k], r.source.knee_peak_deg[k]);
            assert!((got - want).abs() < 8.0, "{capture}: knee {k} peaks at {got}°, the capture's at {want}°");
        }
        assert!(m.speed_mps > 0.8, "{capture}: {} m/s", m.speed_mps);
    }
}

#[test]
fn reduced_keys_give_every_frame_back_within_half_a_degree() {
    let Some(bytes) = common::asset("motion/cmu_07_02_walk.bvh") else { return };
    let b = bvh::read(&bytes).unwrap();
    let rig = mannequin();
    let h = Humanoid::new(&rig).unwrap();
    let r = retarget::retarget(&h, &b, &Options::default()).unwrap();
    // Every frame keyed, as the retarget made it before reducing: rebuilt from the reduced clip's
    // own frames would prove nothing, so reduce a clip with a key on every frame here.
    let full = actorkit::clip::Clip {
        keys: (0..r.every_frame as u32)
            .map(|f| actorkit::clip::Key {
                frame: f,
                pose: r.clip.sample(&h.body, f as f32),
                contact: r.clip.contact_at(f),
            })
            .collect(),
        ..r.clip.clone()
    };
    let again = actorkit::motion::edit::reduce_keys(&full, 0.5f32.to_radians(), 0.005);
    assert!(again.keys.len() < full.keys.len());
    for k in &full.keys {
        let p = again.sample(&h.body, k.frame as f32);
        let worst = p
            .angles
            .iter()
            .zip(&k.pose.angles)
            .map(|(a, b)| (a.bend - b.bend).abs().max((a.askew - b.askew).abs()).max((a.roll - b.roll).abs()))
            .fold(0.0, f32::max);
        assert!(worst.to_degrees() <= 0.5 + 1e-3, "frame {}: {}°", k.frame, worst.to_degrees());
        assert!(p.root.distance(k.pose.root) <= 0.005 + 1e-6);
        assert_eq!(again.contact_at(k.frame), k.contact, "frame {}", k.frame);
    }
}

#[test]
fn a_capture_onto_robot_expressive_and_a_whole_limb_character_keeps_its_feet_and_its_limits() {
    // RobotExpressive (chunks per segment), the platformer character and the graveyard
    // skeleton (whole-limb chunks, their knees inferred), all rigged in metres as `retarget`
    // rigs them. (The platformer's right foot slipped 5.2 cm on the brisk walk 07_12 until its
    // swings were cleared at the bake's heights and the bake's lifts took the least change of
    // the leg: today 0.44 cm. The orc, whose feet are longer than its legs, still slips 2.2 cm
    // there, its stance foot let go out of reach and caught again.)
    let both = &["motion/cmu_07_02_walk.bvh", "motion/cmu_07_12_walk.bvh"][..];
    let cases = [
        ("gltf/RobotExpressive.glb", both),
        ("corpus/kenney_platformer_character.glb", both),
        ("corpus/kenney_graveyard_skeleton.glb", both),
    ];
    for (model, captures) in cases {
        let Some(bytes) = common::asset(model) else { return };
        let m = actorkit::import::import(actorkit::import::Format::from_file_name(model).unwrap(), &bytes, &|_| None)
            .unwrap();
        let rig = actorkit::rig::rig(&m, &actorkit::rig::RigOptions { metric: true, ..Default::default() }).unwrap();
        let h = Humanoid::new(&rig).unwrap();
        for &capture in captures {
            let Some((r, baked, m, violations)) = onto(&rig, capture) else { return };
            assert!(r.mapping.pairs.len() >= 11, "{model}: {:?}", r.mapping.pairs);
            // The knee where no limit decides: today 2.5–10.9° RMS on the whole-limb
            // characters (their feet as long as their legs are lifted clear of the floor by
            // bending hip and knee; 5.5–22.2° while each swing was lifted one way throughout,
            // the knee folding 45° past the capture's and snapping back), 2.2–3.5° on
            // RobotExpressive.
            let b = bvh::read(&common::asset(capture).unwrap()).unwrap();
            let theirs = actorkit::motion::check::trace(&actorkit::import::motion::from_bvh(&b)).unwrap();
            for (k, u) in rms_unclamped(&h, &r, &baked, &b, &theirs).into_iter().enumerate() {
                println!("{model}, {capture} leg {k}: knee RMS {:.1}° over {} frames", u.knee, u.frames);
                assert!(u.knee < 12.0, "{model}, {capture} leg {k}: knee RMS {:.1}° where no limit decides", u.knee);
            }
            // 1 cm at a person's size (1.7 m): RobotExpressive stands 4.46 m, its feet slip
            // proportionally further (1.31 cm on the brisk walk).
            let allowed = 1.0 * (rig.height / 1.7).max(1.0);
            assert!(
                m.max_slip_cm <= allowed,
                "{model}, {capture}: worst slip {} cm (allowed {allowed})",
                m.max_slip_cm
            );
            assert_eq!(violations, 0, "{model}, {capture}");
        }
    }
}

/// Knee flexion (°) of leg `k` at frame `f` of a trace, as the measurements read it.
fn knee_at(t: &actorkit::motion::measure::Trace, k: usize, f: usize) -> f32 {
    let (a, b) = (t.knee[k][f] - t.hip[k][f], t.ankle[k][f] - t.knee[k][f]);
    a.normalize().dot(b.normalize()).clamp(-1.0, 1.0).acos().to_degrees()
}

/// The hip's flexion (°) of leg `k` at frame `f`: the thigh forward of straight down.
fn hip_at(t: &actorkit::motion::measure::Trace, k: usize, f: usize) -> f32 {
    let th = (t.knee[k][f] - t.hip[k][f]).normalize();
    th.z.atan2(-th.y).to_degrees()
}

/// Per leg, over the frames where none of the leg's joints is at a limit (where `at_a_limit`
/// says a clamp was not needed): the RMS (°) between our knee and the capture's, between our
/// hip and the capture's, and how many frames those are; and the knee's RMS over all frames.
struct Unclamped {
    knee: f32,
    hip: f32,
    frames: usize,
    knee_all: f32,
}

fn rms_unclamped(
    h: &Humanoid,
    r: &retarget::Retargeted,
    baked: &actorkit::motion::bake::Baked,
    b: &bvh::Bvh,
    theirs: &actorkit::motion::measure::Trace,
) -> [Unclamped; 2] {
    use actorkit::motion::measure::{at_a_limit, track};
    let ours = track(h, baked);
    // Frame f of ours is frame f + first of the capture's trace (which lost a T-pose frame 0 too).
    let offset = r.frames.0 - usize::from(theirs.root.len() < b.rotations.len());
    [0, 1].map(|k| {
        let l = &h.legs[k];
        let joints: Vec<usize> = [Some(l.hip), Some(l.knee), l.ankle].into_iter().flatten().collect();
        let free: Vec<usize> =
            (0..ours.root.len()).filter(|&f| !at_a_limit(&h.body, &baked.poses[f], &joints)).collect();
        let rms = |frames: &[usize], at: &dyn Fn(&actorkit::motion::measure::Trace, usize, usize) -> f32| {
            let sq: f32 = frames.iter().map(|&f| (at(&ours, k, f) - at(theirs, k, f + offset)).powi(2)).sum();
            (sq / frames.len().max(1) as f32).sqrt()
        };
        let all: Vec<usize> = (0..ours.root.len()).collect();
        Unclamped {
            knee: rms(&free, &knee_at),
            hip: rms(&free, &hip_at),
            frames: free.len(),
            knee_all: rms(&all, &knee_at),
        }
    })
}

#[test]
fn onto_robot_expressive_the_knee_follows_the_capture_where_no_limit_decides() {
    // RobotExpressive's foot is one rigid piece reaching 0.70 m (66 % of its leg) ahead of its
    // ankle, with a person's ankle limits: at push-off and in early swing its toe can only be
    // kept out of the floor at the ankle's limit and by swinging hip and knee further (one way
    // for each swing, the least bend), and in terminal stance, held on its far toe, the knee
    // bends more than the capture's. Over the frames no limit decides, today 2.3–3.5° RMS
    // (3.0–7.0° until a foot let go late in its stance was lifted by the least change of the
    // leg, not as a swing — its knee went from 8° to 60° in a frame — and a heel about to land
    // was cleared by the ankle alone where that is least: a bend took the knee 21° past the
    // capture's for a frame), the hip 1.3–2.2°; over all frames 3.9–4.9° (17.8° before the
    // swings were lifted by hip and knee together).
    let Some(bytes) = common::asset("gltf/RobotExpressive.glb") else { return };
    let m = actorkit::import::import(actorkit::import::Format::Gltf, &bytes, &|_| None).unwrap();
    let rig = actorkit::rig::rig(&m, &actorkit::rig::RigOptions { metric: true, ..Default::default() }).unwrap();
    let h = Humanoid::new(&rig).unwrap();
    for capture in ["motion/cmu_07_02_walk.bvh", "motion/cmu_07_12_walk.bvh"] {
        let Some((r, baked, _, _)) = onto(&rig, capture) else { return };
        let b = bvh::read(&common::asset(capture).unwrap()).unwrap();
        // The capture's cadence as `check` reads it (at a person's size; scaled to a 4.46 m
        // giant, the 2 cm stance rule found no step in 07_12).
        let theirs = actorkit::motion::check::trace(&actorkit::import::motion::from_bvh(&b)).unwrap();
        let cadence = actorkit::motion::measure::measure(&theirs).cadence_spm;
        assert!(
            (r.source.cadence_spm / cadence - 1.0).abs() < 0.01,
            "{capture}: {} against {cadence}",
            r.source.cadence_spm
        );
        for (k, u) in rms_unclamped(&h, &r, &baked, &b, &theirs).into_iter().enumerate() {
            let n = baked.poses.len();
            println!(
                "{capture} leg {k}: knee RMS {:.1}°, hip {:.1}° over {} of {n} frames, knee {:.1}° over all",
                u.knee, u.hip, u.frames, u.knee_all
            );
            assert!(u.frames * 10 >= n * 7, "{capture} leg {k}: {} frames free of limits", u.frames);
            assert!(u.hip < 3.0, "{capture} leg {k}: hip RMS {:.1}° where no limit decides", u.hip);
            assert!(u.knee < 4.0, "{capture} leg {k}: knee RMS {:.1}° where no limit decides", u.knee);
            assert!(u.knee_all < 6.5, "{capture} leg {k}: knee RMS {:.1}° over all frames", u.knee_all);
        }
        // The cycle curves as `check --against` reads them, every frame counted: today knee
        // 4.0 / 3.8° and 5.0 / 5.1°, hip 2.7 / 3.7° and 2.3 / 2.4°. (20–31° knee until a foot
        // let go late in its stance was no longer set down again after 8 frames — at the
        // capture's 60 frames/s, before its stance ended, a second step — and the measure took
        // a heel lifting off mid-stance as no step at all.)
        let track = actorkit::motion::measure::track(&h, &baked);
        let (a, c) = (curves::of(&track).unwrap(), curves::of(&theirs).unwrap());
        let cmp = curves::compare(&a, &c);
        println!("{capture}: curves knee {:?}, hip {:?}", cmp.knee_rms, cmp.hip_rms);
        for k in 0..2 {
            assert!(cmp.knee_rms[k] < 5.5, "{capture} leg {k}: knee curve RMS {}°", cmp.knee_rms[k]);
            assert!(cmp.hip_rms[k] < 4.0, "{capture} leg {k}: hip curve RMS {}°", cmp.hip_rms[k]);
        }
        // Its steps as the capture's: a foot let go early in its stance steps again (116 steps
        // a minute on 07_02 against 109.9, until the root settled over the newest foot).
        let ours = actorkit::motion::measure::measure(&track);
        let off = (ours.cadence_spm / r.source.cadence_spm - 1.0).abs();
        assert!(off < 0.02, "{capture}: cadence {} against {}", ours.cadence_spm, r.source.cadence_spm);
    }
}

#[test]
fn the_knee_follows_the_captured_curve_frame_by_frame() {
    use actorkit::import::motion::from_bvh;
    use actorkit::motion::check::trace;
    let rig = mannequin();
    for capture in ["motion/cmu_07_02_walk.bvh", "motion/cmu_07_12_walk.bvh"] {
        let Some((r, baked, _, _)) = onto(&rig, capture) else { return };
        let b = bvh::read(&common::asset(capture).unwrap()).unwrap();
        let theirs = trace(&from_bvh(&b)).unwrap();
        let h = Humanoid::new(&rig).unwrap();
        let ours = actorkit::motion::measure::track(&h, &baked);
        // Frame f of ours is frame f + first of the capture's trace (which lost a T-pose frame 0 too).
        let skip = usize::from(theirs.root.len() < b.rotations.len());
        let offset = r.frames.0 - skip;
        for k in 0..2 {
            let n = ours.root.len();
            let sq: f32 = (0..n).map(|f| (knee_at(&ours, k, f) - knee_at(&theirs, k, f + offset)).powi(2)).sum();
            let rms = (sq / n as f32).sqrt();
            println!("{capture} leg {k}: knee RMS {rms:.1}° frame by frame");
            // Today 0.8–2.4° (6.9–9.5° before the pelvis took up what the hips' limits leave
            // out, the soles stayed above the floor, a swinging toe was tipped up at the
            // ankle (a skimming foot else lifted at the hip or the knee), the body moved toward a
            // lone stance foot out of the hip's reach instead of the foot letting go, the
            // capture's pelvis moved the rig's hips, the swings were cleared at the heights the
            // bake gives, a foot let go was lifted by the least change of the leg, and the
            // root settled over the newest foot down); the aim is 3°.
            assert!(rms < 2.5, "{capture} leg {k}: knee RMS {rms:.1}° frame by frame");
        }
        // As `check --against` compares them: the curves over the gait cycle, phase aligned
        // (today knee 1.3–3.0°, hip 1.6–2.3°: 2.5–3.2° until a swinging leg took the
        // capture's thigh and shank directions, not its scaled ankle place), and the cadence
        // (within 1.5 %).
        use actorkit::motion::curves;
        let (a, c) = (curves::of(&ours).unwrap(), curves::of(&theirs).unwrap());
        let cmp = curves::compare(&a, &c);
        println!("{capture}: {cmp:?}");
        assert!(cmp.knee_rms.iter().chain(&cmp.hip_rms).all(|r| *r < 3.0), "{capture}: {cmp:?}");
        // The ankle follows less closely (today 9.0–13.9°): the rig's foot is one rigid piece
        // reaching past the capture's toe joint, tipped up where its toe would meet the floor.
        assert!(cmp.ankle_rms.unwrap().iter().all(|r| *r < 14.0), "{capture}: {cmp:?}");
        let (m, source) = (actorkit::motion::measure::measure(&ours), actorkit::motion::measure::measure(&theirs));
        let off = (m.cadence_spm / source.cadence_spm - 1.0).abs();
        assert!(off < 0.02, "{capture}: cadence {} against {}", m.cadence_spm, source.cadence_spm);
        // The knee turns no faster than the capture's (either knee's fastest), give or take: a
        // lift that snapped it (straight up from a foot let go, 30° in a frame: 1816°/s) shows
        // here. Today 884 / 855°/s against 934 (walk), 1307 / 1050 against 1146 (brisk walk).
        let theirs = source.knee_speed_dps[0].max(source.knee_speed_dps[1]);
        for (k, ours) in m.knee_speed_dps.into_iter().enumerate() {
            println!("{capture} leg {k}: the knee's fastest turn {ours:.0}°/s, the capture's {theirs:.0}°/s");
            assert!(ours < 1.25 * theirs, "{capture} leg {k}: knee at {ours:.0}°/s, the capture's at {theirs:.0}°/s");
        }
    }
}

#[test]
fn a_map_matches_what_the_names_do_not_say() {
    let Some(bytes) = common::asset("motion/cmu_07_02_walk.bvh") else { return };
    // The left calf (and the share bone at its knee) under names that say nothing.
    let text = String::from_utf8(bytes)
        .unwrap()
        .replace("CC_Base_L_Calf", "Bone7")
        .replace("CC_Base_L_KneeShareBone", "Bone8");
    let b = bvh::read(text.as_bytes()).unwrap();
    let rig = mannequin();
    let h = Humanoid::new(&rig).unwrap();
    // The names miss a calf: the skeleton's shape finds it.
    let r = retarget::retarget(&h, &b, &Options::default()).unwrap();
    assert!(r.mapping.pairs.contains(&("knee_l".into(), "Bone7".into())), "{:?}", r.mapping.pairs);
    // A map overrules both: the knee follows the share bone beside the calf.
    let map = vec![("knee_l".to_string(), "Bone8".to_string())];
    let r = retarget::retarget(&h, &b, &Options { map, ..Default::default() }).unwrap();
    assert!(r.mapping.pairs.contains(&("knee_l".into(), "Bone8".into())), "{:?}", r.mapping.pairs);
    // A capture with no legs to find, by name or by shape: one clear error.
    let armless = "HIERARCHY\nROOT a\n{\n OFFSET 0 1 0\n CHANNELS 6 Xposition Yposition Zposition Zrotation Yrotation Xrotation\n JOINT b\n {\n  OFFSET 0 0.5 0\n  CHANNELS 3 Zrotation Yrotation Xrotation\n  End Site\n  {\n   OFFSET 0 0.2 0\n  }\n }\n}\nMOTION\nFrames: 2\nFrame Time: 0.0333\n0 1 0 0 0 0 0 0 0\n0 1 0 0 0 0 0 0 0\n";
    let Err(e) = retarget::retarget(&h, &bvh::read(armless.as_bytes()).unwrap(), &Options::default()) else {
        panic!("a capture without legs retargets")
    };
    assert!(e.to_string().contains("legs were not recognised"), "{e}");
    for (rig_joint, capture, want) in [
        ("knee_l", "Nothing", "the capture has no joint \"Nothing\""),
        ("kneecap", "Bone7", "the rig has no joint \"kneecap\""),
    ] {
        let o = Options { map: vec![(rig_joint.into(), capture.into())], ..Default::default() };
        let Err(e) = retarget::retarget(&h, &b, &o) else { panic!("{rig_joint} → {capture} accepted") };
        assert!(e.to_string().contains(want), "{e}");
    }
}

#[test]
fn a_captured_clip_blends_with_a_walk_and_is_entered_from_one() {
    let rig = mannequin();
    let Some((r, _, _, _)) = onto(&rig, "motion/cmu_07_12_walk.bvh") else { return };
    let h = Humanoid::new(&rig).unwrap();
    let mut capture = r.clip.clone();
    capture.name = "capture".into();
    // The capture is at 60 frames/s: the walk made at the same rate, 6 s long (the studio's
    // default) against the capture's 2.2 s: the blend ends as soon after the last common foot
    // strike as the shorter clip does (it once squeezed the walk's further steps into the
    // capture's last frames: 1.15 cm of slip).
    let req = |spec: &str| actorkit::motion::spec::Request {
        spec: spec.into(),
        options: actorkit::motion::gait::Options { fps: capture.fps, seconds: 6.0, key_every: 2 },
        interp: actorkit::clip::Interp::Linear,
        amplitude: Vec::new(),
        inbetweens: None,
    };
    for (spec, transitions) in [("@capture:50+walk:50", 0), ("@capture:60+walk:40", 0), ("walk,@capture", 1)] {
        let made = actorkit::motion::spec::make_using(&h, &req(spec), std::slice::from_ref(&capture)).unwrap();
        assert_eq!(made.transitions.len(), transitions, "{spec}");
        let baked = actorkit::motion::bake::bake(&h.body, Some(&h), &made.clip);
        let m = actorkit::motion::measure::measure(&actorkit::motion::measure::track(&h, &baked));
        // 1.5 cm: in the 50/50 blend a foot held out of reach lets go late in its stance and
        // is set down again a few frames before its keys lift it (1.40 cm; 1.0 before the
        // capture's contacts followed its sloping floor). Left open in #14's notes.
        assert!(m.max_slip_cm <= 1.5, "{spec}: worst slip {} cm {:?}", m.max_slip_cm, m.slip_cm);
        assert_eq!(actorkit::motion::measure::violations(&h.body, &baked.poses), 0, "{spec}");
        assert!(m.speed_mps > 0.5, "{spec}: {} m/s", m.speed_mps);
    }
    let Err(e) = actorkit::motion::spec::make_using(&h, &req("@nothing,walk"), &[capture]) else {
        panic!("an unknown clip")
    };
    assert!(e.to_string().contains("no clip \"nothing\""), "{e}");
}

/// Issue #14's mapping by topology: the CMU walks with every joint renamed `j0`, `j1`, … read by
/// the skeleton's shape (legs reaching the ground, the spine climbing, arms reaching sideways,
/// sides from where the feet point) as by the names, and retarget to the same clip.
#[test]
fn a_capture_with_meaningless_names_is_read_by_its_shape_as_by_its_names() {
    use actorkit::motion::capture_shape::shape_of_motion;
    let h = Humanoid::new(&mannequin()).unwrap();
    for capture in ["motion/cmu_07_02_walk.bvh", "motion/cmu_07_12_walk.bvh"] {
        let Some(bytes) = common::asset(capture) else { return };
        let named = bvh::read(&bytes).unwrap();
        let shape = shape_of_motion(&actorkit::import::motion::from_bvh(&named));
        // The joint that starts each limb segment (the first so labelled down the hierarchy,
        // as the retarget takes it): by shape the one the names say. (The trunk's labels differ
        // in detail: by shape the root is the pelvis; the retarget below takes the same from both.)
        let by_name: Vec<_> = named.joints.iter().map(|j| read_name(&j.name)).collect();
        let first = |l: &[Option<(Segment, Option<usize>)>], seg: Segment, side: usize| {
            l.iter().position(|x| *x == Some((seg, Some(side))))
        };
        use Segment::*;
        for seg in [Thigh, Shin, Foot, UpperArm, Forearm, Hand] {
            for side in 0..2 {
                let want = first(&by_name, seg, side);
                assert!(want.is_some(), "{capture}: {seg:?} {side} by name");
                assert_eq!(first(&shape, seg, side), want, "{capture}: {seg:?} side {side}");
            }
        }
        let mut anonymous = named.clone();
        anonymous.joints.iter_mut().enumerate().for_each(|(i, j)| j.name = format!("j{i}"));
        let (a, b) = (retarget::retarget(&h, &named, &Options::default()).unwrap(), {
            retarget::retarget(&h, &anonymous, &Options::default()).unwrap()
        });
        let index = |n: &str, bvh: &bvh::Bvh| bvh.joints.iter().position(|j| j.name == n).unwrap();
        let pairs = |r: &retarget::Retargeted, bvh: &bvh::Bvh| -> Vec<(String, usize)> {
            r.mapping.pairs.iter().map(|(rig, c)| (rig.clone(), index(c, bvh))).collect()
        };
        assert_eq!(pairs(&a, &named), pairs(&b, &anonymous), "{capture}");
        // The same clip, up to a toe read at its share bone (the same place) and the head at
        // the face's root bone (the same place, the same turns), frame by frame (the keys kept
        // may differ by one where a frame is near the 0.5° the reduction allows).
        assert_eq!(a.every_frame, b.every_frame, "{capture}");
        let mut worst = 0.0f32;
        for f in 0..a.every_frame {
            let (x, y) = (a.clip.sample(&h.body, f as f32), b.clip.sample(&h.body, f as f32));
            // (Within 2 mm: the capture's ground is read from its toes.)
            assert!(x.root.distance(y.root) < 2e-3, "{capture} frame {f}: {} {}", x.root, y.root);
            for (p, q) in x.angles.iter().zip(&y.angles) {
                worst = worst.max((p.bend - q.bend).abs()).max((p.askew - q.askew).abs()).max((p.roll - q.roll).abs());
            }
        }
        println!("{capture}: by shape within {:.3}° of by name", worst.to_degrees());
        // Each clip is within 0.5° of its every frame (the keys reduced), and a leg eases from
        // the capture's ankle place (stance) to its thigh and shank (swing) by the contacts,
        // which the toe's share bone may move by a frame (a fifteenth of the ease): 1.5°
        // between the two (1.02° today).
        assert!(worst.to_degrees() < 1.5, "{capture}: {:.2}° apart", worst.to_degrees());
    }
}
