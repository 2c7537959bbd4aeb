//! Named, published parameter sets ("presets").

use super::Parameters;

impl Parameters {
    /// The benchmark bicycle of Meijaard, Papadopoulos, Ruina & Schwab (2007), Table 1,
    /// with `lam = pi/10` exactly and `g = 9.81 m/s²`.
    pub fn benchmark() -> Self {
        Parameters {
            name: Some("benchmark".to_string()),
            w: 1.02,
            c: 0.08,
            lam: std::f64::consts::PI / 10.0,
            g: 9.81,
            rR: 0.3,
            mR: 2.0,
            IRxx: 0.0603,
            IRyy: 0.12,
            xB: 0.3,
            zB: -0.9,
            mB: 85.0,
            IBxx: 9.2,
            IByy: 11.0,
            IBzz: 2.8,
            IBxz: 2.4,
            xH: 0.9,
            zH: -0.7,
            mH: 4.0,
            IHxx: 0.05892,
            IHyy: 0.06,
            IHzz: 0.00708,
            IHxz: -0.00756,
            rF: 0.35,
            mF: 3.0,
            IFxx: 0.1405,
            IFyy: 0.28,
        }
    }

    /// The theoretical two-mass-skate bicycle of Kooijman, Meijaard, Papadopoulos, Ruina &
    /// Schwab (2011, *Science* 332:339, supplementary Table S1): wheels replaced by skates
    /// (zero radius, mass and inertia: no gyroscopic effect), zero trail, steer axis tilted
    /// 5°, and two point masses — 10 kg at (1.2, -0.4) m on the rear frame and 1 kg at
    /// (1.02, -0.2) m on the front frame, ahead of the front contact. It is self-stable above
    /// a speed although it has neither gyroscopic nor caster effects. It defines a linear
    /// model only ([`Parameters::validate_linear`]).
    pub fn two_mass_skate() -> Self {
        Parameters {
            name: Some("two-mass-skate".to_string()),
            w: 1.0,
            c: 0.0,
            lam: 5f64.to_radians(),
            g: 9.81,
            rR: 0.0,
            mR: 0.0,
            IRxx: 0.0,
            IRyy: 0.0,
            xB: 1.2,
            zB: -0.4,
            mB: 10.0,
            IBxx: 0.0,
            IByy: 0.0,
            IBzz: 0.0,
            IBxz: 0.0,
            xH: 1.02,
            zH: -0.2,
            mH: 1.0,
            IHxx: 0.0,
            IHyy: 0.0,
            IHzz: 0.0,
            IHxz: 0.0,
            rF: 0.0,
            mF: 0.0,
            IFxx: 0.0,
            IFyy: 0.0,
        }
    }

    /// The riderless bicycle of the projection-method paper (*A nonlinear model of a bicycle
    /// on three-dimensional space by the projection method*, Table 1), in benchmark form.
    /// The table gives wheels of radius 0.33 m, mass 1.5 kg and moments 0.04 (diametral) and
    /// 0.08 kg m² (polar); wheelbase 1.07 m; a 16 kg frame with moments 0.81 (x, z) and
    /// 1.62 kg m² (y) whose mass centre sits, by the paper's eq. for `x_FM`, `l_r` ahead of
    /// and `l_f - r_R` above the rear wheel centre, with `l_f` = 0.5 m and `l_r` read as the
    /// table's 1.07 m (the row "length from the rear wheel to the frame"); and a 1 kg handle
    /// with moments 0.01 kg m² whose mass centre is, by the eq. for `x_H`, `l_h` = 0.55 m
    /// along the fork and `r_h` = 0.06 m (the offset) behind the front wheel centre, the fork
    /// tilted `delta_h` = 20° from vertical. The fork line is taken as the steer axis, so
    /// `lam` = 20° and the trail follows from the offset
    /// ([`conversions::trail_from_offset`](super::conversions::trail_from_offset)). Its
    /// handle's moments are equal in x and z, so tilting them changes nothing.
    pub fn projection_method() -> Self {
        let (r, w, offset, fork, l_f, l_r) = (0.33, 1.07, 0.06, 0.55, 0.5, 1.07);
        let lam = 20f64.to_radians();
        let (s, c) = lam.sin_cos();
        // Handle mass centre: from the front wheel centre (w, -r), `fork` up the axis (up and
        // back: (-sin lam, -cos lam) in x forward, z down) and `offset` back across it
        // ((-cos lam, sin lam)).
        let x_h = w - fork * s - offset * c;
        let z_h = -r - fork * c + offset * s;
        Parameters {
            name: Some("projection-method".to_string()),
            w,
            c: super::conversions::trail_from_offset(r, lam, offset),
            lam,
            g: 9.81,
            rR: r,
            mR: 1.5,
            IRxx: 0.04,
            IRyy: 0.08,
            xB: l_r,
            zB: -l_f,
            mB: 16.0,
            IBxx: 0.81,
            IByy: 1.62,
            IBzz: 0.81,
            IBxz: 0.0,
            xH: x_h,
            zH: z_h,
            mH: 1.0,
            IHxx: 0.01,
            IHyy: 0.01,
            IHzz: 0.01,
            IHxz: 0.0,
            rF: r,
            mF: 1.5,
            IFxx: 0.04,
            IFyy: 0.08,
        }
    }

    /// A published parameter set by name: `benchmark`, `two-mass-skate` or
    /// `projection-method` (presets built from their geometry, such as `road-bike`, are in
    /// [`bicycles::preset`](crate::bicycles::preset)).
    pub fn preset(name: &str) -> Option<Self> {
        match name {
            "benchmark" => Some(Self::benchmark()),
            "two-mass-skate" => Some(Self::two_mass_skate()),
            "projection-method" => Some(Self::projection_method()),
            _ => None,
        }
    }
}
