//! The file's unit, guessed from how tall the actor is for its body plan: a humanoid 764 units
//! tall is more likely 764 mm than 764 m. Used to put motions in metres (`RigOptions::metric`)
//! and to tell the user; the rig itself keeps the file's units.

use super::nodes::BodyPlan;

/// A length unit: its name and metres per unit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Unit {
    pub name: &'static str,
    pub metres: f32,
}

/// A unit travels by its name (one of [`UNITS`]).
impl serde::Serialize for Unit {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.name)
    }
}

impl<'de> serde::Deserialize<'de> for Unit {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Unit, D::Error> {
        let name = String::deserialize(d)?;
        UNITS
            .into_iter()
            .find(|u| u.name == name)
            .ok_or_else(|| serde::de::Error::custom(format!("unknown unit \"{name}\"")))
    }
}

pub const METRE: Unit = Unit { name: "m", metres: 1.0 };
/// The units files come in, metres first (kept whenever it is plausible).
pub const UNITS: [Unit; 4] = [
    METRE,
    Unit { name: "cm", metres: 0.01 },
    Unit { name: "mm", metres: 0.001 },
    Unit { name: "inch", metres: 0.0254 },
];

/// Plausible heights (m) and a typical one per body plan: people and humanoid robots stand
/// 0.3–3 m (1.7), birds 0.1–3 (0.5), four-legged animals 0.1–6.5 (a giraffe; 1.0), insects and
/// spiders 1 mm–2 m (a giant prop; 0.02).
fn plausible(plan: BodyPlan, humanoid: bool) -> Option<([f32; 2], f32)> {
    match plan {
        BodyPlan::Biped if humanoid => Some(([0.3, 3.0], 1.7)),
        BodyPlan::Biped => Some(([0.1, 3.0], 0.5)),
        BodyPlan::Quadruped => Some(([0.1, 6.5], 1.0)),
        BodyPlan::Hexapod | BodyPlan::Octopod | BodyPlan::Multiped => Some(([0.001, 2.0], 0.02)),
        BodyPlan::None => None,
    }
}

/// The unit a model `height` file units tall is most likely in: metres when that height is
/// plausible for its plan (or there is no plan to judge by), else the unit that makes it
/// plausible and nearest the typical height; metres when none does.
pub fn guess(height: f32, plan: BodyPlan, humanoid: bool) -> Unit {
    let Some(([lo, hi], typical)) = plausible(plan, humanoid) else { return METRE };
    let fits = |u: &Unit| (lo..=hi).contains(&(height * u.metres));
    if fits(&METRE) || !(height > 0.0 && height.is_finite()) {
        return METRE;
    }
    let off = |u: &Unit| libm::logf(height * u.metres / typical).abs();
    UNITS.iter().filter(|u| fits(u)).min_by(|a, b| off(a).total_cmp(&off(b))).copied().unwrap_or(METRE)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn heights_in_other_units_are_recognised() {
        assert_eq!(guess(1.75, BodyPlan::Biped, true).name, "m");
        assert_eq!(guess(1750.0, BodyPlan::Biped, true).name, "mm");
        assert_eq!(guess(175.0, BodyPlan::Biped, true).name, "cm");
        assert_eq!(guess(68.0, BodyPlan::Biped, true).name, "inch");
        // A 4.5 m robot fits no unit better: metres stay.
        assert_eq!(guess(4.5, BodyPlan::Biped, true).name, "m");
        assert_eq!(guess(855.0, BodyPlan::None, false).name, "m");
        assert_eq!(guess(40.0, BodyPlan::Hexapod, false).name, "mm");
    }
}
