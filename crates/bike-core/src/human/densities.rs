//! The densities of the body's parts in Yeadon's model: three published sets, as Yeadon
//! (1990-ii) tabulates them and yeadon's `Human.segmental_densities` gives them (kg/m³).
//!
//! - Dempster, W. T. (1955) *Space requirements of the seated operator*, WADC-TR-55-159,
//!   Wright-Patterson Air Force Base: yeadon's default;
//! - Chandler, R. F., Clauser, C. E., McConville, J. T., Reynolds, H. M., Young, J. W.
//!   (1975) *Investigation of inertial properties of the human body*, AMRL-TR-74-137;
//! - Clauser, C. E., McConville, J. T., Young, J. W. (1969) *Weight, volume, and center of
//!   mass of segments of the human body*, AMRL-TR-69-70.

/// The parts of the body that have their own density.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BodyPart {
    /// The neck and head (solids s5, s6, s7).
    HeadNeck,
    /// The shoulders (solid s4, from the shoulder joint centres to the acromion).
    Shoulders,
    /// The thorax (solids s2, s3).
    Thorax,
    /// The abdomen and pelvis (solids s0, s1).
    AbdomenPelvis,
    /// The upper arms (a0, a1, b0, b1).
    UpperArm,
    /// The forearms (a2, a3, b2, b3).
    Forearm,
    /// The hands (a4–a6, b4–b6).
    Hand,
    /// The thighs (j0–j2, k0–k2).
    Thigh,
    /// The lower legs (j3, j4, k3, k4).
    LowerLeg,
    /// The feet (j5–j8, k5–k8).
    Foot,
}

crate::named!(BodyPart, "body part", [
    HeadNeck => "head-neck",
    Shoulders => "shoulders",
    Thorax => "thorax",
    AbdomenPelvis => "abdomen-pelvis",
    UpperArm => "upper-arm",
    Forearm => "forearm",
    Hand => "hand",
    Thigh => "thigh",
    LowerLeg => "lower-leg",
    Foot => "foot",
]);

/// A published set of the parts' densities (Yeadon 1990-ii; yeadon's `density_set`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum DensitySet {
    /// Dempster (1955), yeadon's default.
    #[default]
    Dempster,
    /// Chandler et al. (1975).
    Chandler,
    /// Clauser et al. (1969).
    Clauser,
}

crate::named!(DensitySet, "density set", [
    Dempster => "dempster",
    Chandler => "chandler",
    Clauser => "clauser",
]);

impl DensitySet {
    /// The density of `part`, kg/m³.
    pub fn density(self, part: BodyPart) -> f64 {
        self.densities()[part as usize]
    }

    /// The densities of the parts in the order of [`BodyPart`] (head-neck, shoulders,
    /// thorax, abdomen-pelvis, upper arm, forearm, hand, thigh, lower leg, foot), kg/m³.
    pub fn densities(self) -> [f64; 10] {
        match self {
            DensitySet::Dempster => [
                1110.0, 1040.0, 920.0, 1010.0, 1070.0, 1130.0, 1160.0, 1050.0, 1090.0, 1100.0,
            ],
            DensitySet::Chandler => [
                1056.0, 853.0, 853.0, 853.0, 1005.0, 1052.0, 1080.0, 1020.0, 1078.0, 1091.0,
            ],
            DensitySet::Clauser => [
                1070.0, 1019.0, 1019.0, 1019.0, 1056.0, 1089.0, 1109.0, 1044.0, 1085.0, 1084.0,
            ],
        }
    }
}
