//! Proptest strategies for physically valid bicycles, for the property tests.
//!
//! [`parameters`] perturbs every benchmark parameter within wide but physical bounds and
//! builds the inertia tensors from principal moments and a rotation, so that every generated
//! set passes [`Parameters::validate`].

use bike_core::Parameters;
use proptest::prelude::*;

/// A frame inertia tensor `(Ixx, Iyy, Izz, Ixz)` from two principal moments in the xz-plane
/// scaled by `scale`, the third satisfying the triangle inequality, and a rotation about y.
fn frame_inertia(scale: f64) -> impl Strategy<Value = (f64, f64, f64, f64)> {
    (0.2f64..1.0, 0.2f64..1.0, 0.05f64..0.95, -1.5f64..1.5).prop_map(move |(a, b, t, angle)| {
        let (i1, i3) = (a * scale, b * scale);
        // Iyy between |i1 - i3| and i1 + i3 keeps all three triangle inequalities.
        let lo = (i1 - i3).abs();
        let hi = i1 + i3;
        let i2 = lo + t * (hi - lo);
        let (s, c) = f64::sin_cos(angle);
        let ixx = i1 * c * c + i3 * s * s;
        let izz = i1 * s * s + i3 * c * c;
        let ixz = (i3 - i1) * s * c;
        (ixx, i2, izz, ixz)
    })
}

/// Physically valid parameter sets scattered around the benchmark bicycle.
pub fn parameters() -> impl Strategy<Value = Parameters> {
    let geometry = (
        0.8f64..1.4,   // w
        -0.05f64..0.2, // c
        0.0f64..0.6,   // lam
        0.25f64..0.4,  // rR
        0.25f64..0.4,  // rF
        1.0f64..4.0,   // mR
        1.0f64..4.0,   // mF
        0.6f64..1.0,   // IRyy as a fraction of 2 IRxx
        0.6f64..1.0,   // IFyy as a fraction of 2 IFxx
    );
    let frames = (
        0.1f64..0.6,   // xB as a fraction of w
        -1.2f64..-0.6, // zB
        50.0f64..110.0,
        frame_inertia(10.0),
        0.8f64..1.05, // xH as a fraction of w
        -0.9f64..-0.5,
        2.0f64..8.0,
        frame_inertia(0.1),
    );
    (geometry, frames).prop_map(
        |((w, c, lam, r_r, r_f, m_r, m_f, fr, ff), (xb, zb, mb, ib, xh, zh, mh, ih))| {
            let mut p = Parameters::benchmark();
            p.name = Some("random".into());
            p.w = w;
            p.c = c;
            p.lam = lam;
            p.rR = r_r;
            p.rF = r_f;
            p.mR = m_r;
            p.mF = m_f;
            p.IRxx = 0.5 * m_r * r_r * r_r;
            p.IRyy = fr * 2.0 * p.IRxx;
            p.IFxx = 0.5 * m_f * r_f * r_f;
            p.IFyy = ff * 2.0 * p.IFxx;
            p.xB = xb * w;
            p.zB = zb;
            p.mB = mb;
            (p.IBxx, p.IByy, p.IBzz, p.IBxz) = ib;
            p.xH = xh * w;
            p.zH = zh;
            p.mH = mh;
            (p.IHxx, p.IHyy, p.IHzz, p.IHxz) = ih;
            p
        },
    )
}
