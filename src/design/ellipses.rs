//! Design galloping ellipses: the room a galloping conductor is assumed to
//! take, drawn around its static position, by the rules of CIGRE TB 322,
//! AESO, REA (Davison) and Toye as open re-implementations state them
//! (docs/ellipses.md, with the sources and where they differ).
//!
//! Every ellipse is given in the plane across the line (y downwind, z up)
//! by its full major and minor axes, its tilt from vertical and its offset
//! B: the length of the major axis below the conductor's static position.
//! The centre is then (major/2 − B) from the conductor along the major
//! axis, upward.

use serde::Serialize;

/// m, one foot: the constant of the REA and Toye rules, which were stated
/// in feet.
pub const FOOT: f64 = 0.3048;

/// A design rule.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Method {
    /// CIGRE TB 322: Lilien–Havard amplitude, single loop.
    Cigre,
    /// AESO: the CIGRE amplitude, narrower, tilted ±5°.
    Aeso,
    /// REA Bulletin 1724E-200 / Davison: single loop from the sag.
    Rea,
    /// Toye: double loop, at a quarter of the span.
    Toye,
}

impl Method {
    /// Every rule, in the order reports list them.
    pub const ALL: [Method; 4] = [Method::Cigre, Method::Aeso, Method::Rea, Method::Toye];

    /// The rule's name in reports and on the command line.
    pub fn name(self) -> &'static str {
        match self {
            Method::Cigre => "cigre",
            Method::Aeso => "aeso",
            Method::Rea => "rea",
            Method::Toye => "toye",
        }
    }

    /// The rules `cigre | aeso | rea | toye | all` selects, or why the
    /// text names none.
    pub fn select(text: &str) -> Result<Vec<Method>, String> {
        if text == "all" {
            return Ok(Self::ALL.to_vec());
        }
        Self::ALL
            .into_iter()
            .find(|m| m.name() == text)
            .map(|m| vec![m])
            .ok_or_else(|| format!("unknown method `{text}` (cigre, aeso, rea, toye or all)"))
    }

    /// Fraction of the span, along the line from its left support, where
    /// the rule's ellipse stands: the antinode of its loop.
    pub fn station(self) -> f64 {
        match self {
            Method::Toye => 0.25,
            _ => 0.5,
        }
    }
}

/// What a rule needs of a span, SI.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpanData {
    /// m, the mid-span sag f of the static state (in the span's plane).
    pub sag: f64,
    /// m, the bare conductor diameter D (one subconductor's on a bundle).
    pub diameter: f64,
    /// Whether the wire is a bundle: the CIGRE and AESO amplitudes then
    /// take the bundle fit ([`cigre_bundle_amplitude`]).
    pub bundle: bool,
    /// m, the horizontal span length L.
    pub length: f64,
    /// rad, the swing of the span's plane from vertical under the mean
    /// wind, positive when the conductor is blown toward +y.
    pub swing: f64,
}

/// One design ellipse, m and rad.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ellipse {
    pub method: Method,
    /// m, the peak-to-peak galloping amplitude the rule assumes: its
    /// major axis.
    pub amplitude: f64,
    /// m, full major axis.
    pub major: f64,
    /// m, full minor axis.
    pub minor: f64,
    /// m, B: how far the major axis reaches below the static position.
    pub offset: f64,
    /// rad, the major axis from vertical (+z), positive when its upper end
    /// leans downwind (+y).
    pub tilt: f64,
    /// The rule draws the ellipse twice, tilted by +`tilt` and −`tilt`
    /// (AESO).
    pub mirrored: bool,
}

impl Ellipse {
    /// m, (y, z) of the centre from the conductor's static position, for
    /// the tilt `sign · tilt`.
    pub fn centre(&self, sign: f64) -> [f64; 2] {
        let c = 0.5 * self.major - self.offset;
        let (s, k) = (sign * self.tilt).sin_cos();
        [c * s, c * k]
    }

    /// m, (y, z) of the point at parameter `t` (rad, 0 at the upper end
    /// of the major axis) round the ellipse about the conductor at `at`,
    /// tilted by `sign · tilt`.
    pub fn point(&self, at: [f64; 2], sign: f64, t: f64) -> [f64; 2] {
        let [cy, cz] = self.centre(sign);
        let (s, k) = (sign * self.tilt).sin_cos();
        // u along the major axis (up), v along the minor.
        let (u, v) = (0.5 * self.major * t.cos(), 0.5 * self.minor * t.sin());
        [at[0] + cy + u * s + v * k, at[1] + cz + u * k - v * s]
    }

    /// `n` points (y, z) round the ellipse about the conductor at `at`,
    /// tilted by `sign · tilt`, the first repeated at the end.
    pub fn outline(&self, at: [f64; 2], sign: f64, n: usize) -> Vec<(f64, f64)> {
        (0..=n)
            .map(|i| {
                let [y, z] = self.point(at, sign, std::f64::consts::TAU * i as f64 / n as f64);
                (y, z)
            })
            .collect()
    }

    /// (u/a)² + (v/b)² − 1 of the point `p` (y, z), with (u, v) its
    /// offset from the centre along the major and minor axes and a, b the
    /// half axes: negative inside the ellipse about `at` tilted by
    /// `sign · tilt`; +∞ for a flat ellipse, which has no inside.
    fn level(&self, at: [f64; 2], sign: f64, p: [f64; 2]) -> f64 {
        let (a, b) = (0.5 * self.major, 0.5 * self.minor);
        if a <= 0.0 || b <= 0.0 {
            return f64::INFINITY;
        }
        let [cy, cz] = self.centre(sign);
        let (dy, dz) = (p[0] - at[0] - cy, p[1] - at[1] - cz);
        let (s, k) = (sign * self.tilt).sin_cos();
        let (u, v) = (dy * s + dz * k, dy * k - dz * s);
        (u / a).powi(2) + (v / b).powi(2) - 1.0
    }

    /// The tilt signs the rule draws: ±1 for a mirrored pair, else +1.
    fn signs(&self) -> &'static [f64] {
        if self.mirrored {
            &[1.0, -1.0]
        } else {
            &[1.0]
        }
    }
}

/// A rule's ellipse around a conductor's static position (y, z), m.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placed {
    pub ellipse: Ellipse,
    pub at: [f64; 2],
}

/// How two placed ellipses (of two wires, one rule) stand to each other.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Separation {
    /// They share area (one's outline enters the other, or one holds the
    /// other); for a mirrored rule, either tilt of either.
    pub overlap: bool,
    /// m, the least distance between the two outlines; 0 when they overlap.
    pub gap: f64,
}

/// Samples round an outline before the closest one is refined.
const OUTLINE_SAMPLES: usize = 360;

/// The separation of ellipses `a` and `b`: whether any of their drawn
/// outlines (both tilts of a mirrored rule) overlap, and the least gap
/// between the outlines otherwise. Each search samples the parameter t
/// round an outline and refines the least sample (golden section).
pub fn separation(a: &Placed, b: &Placed) -> Separation {
    let tau = std::f64::consts::TAU;
    let mut gap = f64::INFINITY;
    for &sa in a.ellipse.signs() {
        for &sb in b.ellipse.signs() {
            let on_a = |t: f64| a.ellipse.point(a.at, sa, t);
            let on_b = |t: f64| b.ellipse.point(b.at, sb, t);
            // One outline entering the other (or lying inside it) makes
            // its level there negative.
            let enters =
                |f: &dyn Fn(f64) -> f64| super::clearance::least(f, tau, OUTLINE_SAMPLES).1 < 0.0;
            if enters(&|t| b.ellipse.level(b.at, sb, on_a(t)))
                || enters(&|t| a.ellipse.level(a.at, sa, on_b(t)))
            {
                return Separation {
                    overlap: true,
                    gap: 0.0,
                };
            }
            let to_b = |p: [f64; 2]| {
                super::clearance::least(
                    |t| {
                        let q = on_b(t);
                        (p[0] - q[0]).hypot(p[1] - q[1])
                    },
                    tau,
                    OUTLINE_SAMPLES,
                )
                .1
            };
            gap = gap.min(super::clearance::least(|t| to_b(on_a(t)), tau, OUTLINE_SAMPLES).1);
        }
    }
    Separation {
        overlap: false,
        gap,
    }
}

/// m, the peak-to-peak amplitude of a single conductor by Lilien & Havard
/// (CIGRE TB 322; EPRI Orange Book 2nd ed., eq. 4.5-16):
/// A = D · 80 · ln(8f / (50 D)); 0 where the fit turns negative
/// (f < 50 D / 8, a sag outside its data).
pub fn cigre_amplitude(sag: f64, diameter: f64) -> f64 {
    (80.0 * diameter * (8.0 * sag / (50.0 * diameter)).ln()).max(0.0)
}

/// m, the peak-to-peak amplitude of a bundle by Lilien & Havard (CIGRE
/// TB 322; EPRI Orange Book 2nd ed., eq. 4.5-17), D one subconductor's
/// diameter: A = D · 170 · ln(8f / (500 D)); 0 where the fit turns negative.
pub fn cigre_bundle_amplitude(sag: f64, diameter: f64) -> f64 {
    (170.0 * diameter * (8.0 * sag / (500.0 * diameter)).ln()).max(0.0)
}

/// m, the major axis of Toye's double loop: the sag of each of two loops
/// hanging from the supports and the mid-span point with the span's
/// stretched length, √((3a/8)(L + 8f²/(3L) − 2a)) with a = √((L/2)² + f²),
/// plus a foot; 0 + a foot where the loops would be taut.
pub fn toye_major(sag: f64, length: f64) -> f64 {
    let a = (0.25 * length * length + sag * sag).sqrt();
    let slack = length + 8.0 * sag * sag / (3.0 * length) - 2.0 * a;
    (0.375 * a * slack).max(0.0).sqrt() + FOOT
}

/// The ellipse of rule `method` for a span.
pub fn ellipse(method: Method, span: &SpanData) -> Ellipse {
    // 0 − x, not −x: a calm span's tilt is +0, never printed as −0.
    let half_swing = 0.0 - 0.5 * span.swing;
    let amplitude = if span.bundle {
        cigre_bundle_amplitude
    } else {
        cigre_amplitude
    };
    let (major, minor, offset, tilt, mirrored) = match method {
        Method::Cigre => {
            let a = amplitude(span.sag, span.diameter);
            (a, 0.4 * a, 0.3 * a, 0.0, false)
        }
        Method::Aeso => {
            let a = amplitude(span.sag, span.diameter);
            (a, 0.2 * a, 0.25 * a, 5f64.to_radians(), true)
        }
        Method::Rea => {
            let major = 1.25 * span.sag + FOOT;
            (major, 0.4 * major, 0.25 * span.sag, half_swing, false)
        }
        Method::Toye => {
            let major = toye_major(span.sag, span.length);
            // The sources' 1.104 (m^½) is 2 √0.3048 to 0.02 %: a rule
            // 2 √(major − 1) in feet, converted (docs/ellipses.md).
            let minor = 1.104 * (major - FOOT).sqrt();
            (major, minor, 0.2 * major, half_swing, false)
        }
    };
    Ellipse {
        method,
        amplitude: major,
        major,
        minor,
        offset,
        tilt,
        mirrored,
    }
}
