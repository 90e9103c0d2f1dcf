//! The aerodynamics of every span of a section.
//!
//! Spans that carry the ice (all spans when `[ice]` lists none, or when there
//! is no `[ice]` table) take the case's `[aero]` coefficients, the iced
//! reference diameter and the ice angle θ. Spans left bare by an `[ice]
//! spans` list take a bare circular conductor: C_D = [`BARE_DRAG`], no lift,
//! the bare diameter.
//!
//! The ice angle θ is measured in the static state under the mean wind: at
//! rest the angle of attack is θ + β whatever the span's mean swing. A span
//! whose plane is swung downwind by φ (rotated by φ about +x) sees, in its
//! own frame, the wind at incidence β − φ; its force model therefore uses the
//! ice angle θ + φ there ([`SpanAero::in_swung_plane`]).

use super::{Coefficients, QuasiSteady, Wind};
use crate::model::Section;

/// Drag coefficient of a bare stranded conductor (subcritical circular
/// cylinder; e.g. Blevins, *Flow-Induced Vibration*, 1990, ch. 10).
pub const BARE_DRAG: f64 = 1.0;

/// Coefficients, diameter and ice angle of one span.
#[derive(Debug, Clone)]
pub struct SpanAero {
    pub coefficients: Coefficients,
    /// m, aerodynamic reference diameter.
    pub diameter: f64,
    /// rad, ice angle θ.
    pub ice_angle: f64,
}

impl SpanAero {
    /// The force model in the global section plane (y across, z up).
    pub fn global(&self, wind: &Wind) -> QuasiSteady {
        QuasiSteady::new(
            self.coefficients.clone(),
            wind,
            self.diameter,
            self.ice_angle,
        )
    }

    /// rad, the angle of attack at rest of the untwisted section, θ + β
    /// (β the wind's incidence), whatever the span's swing.
    pub fn static_angle(&self, wind: &Wind) -> f64 {
        self.ice_angle + wind.incidence
    }

    /// The span's aerodynamics with its section turned by `twist` (rad)
    /// about +x: the ice angle becomes θ − ϑ (docs/torsion.md).
    pub fn twisted(&self, twist: f64) -> Self {
        Self {
            ice_angle: self.ice_angle - twist,
            ..self.clone()
        }
    }

    /// The span's aerodynamics with another coefficient table (a bundle's
    /// subconductor, an airflow spoiler's stretch), read the same way.
    pub fn with_coefficients(&self, coefficients: &Coefficients) -> Self {
        Self {
            coefficients: coefficients.clone(),
            ..self.clone()
        }
    }

    /// The force model in the frame of a span plane swung by `swing` (rad)
    /// about +x: its axes are the plane's normal (y') and in-plane up (z').
    pub fn in_swung_plane(&self, wind: &Wind, swing: f64) -> QuasiSteady {
        let local = Wind {
            incidence: wind.incidence - swing,
            ..*wind
        };
        QuasiSteady::new(
            self.coefficients.clone(),
            &local,
            self.diameter,
            self.ice_angle + swing,
        )
    }
}

/// The aerodynamics of each span, or `None` if the case has no `[aero]` or
/// no `[wind]` table.
pub fn span_aerodynamics(section: &Section) -> Option<Vec<SpanAero>> {
    let (coefficients, _) = (section.aero.as_ref()?, section.wind.as_ref()?);
    let bare = Coefficients::constant(BARE_DRAG, 0.0, 0.0).expect("valid constants");
    Some(
        (0..section.span_count())
            .map(|j| match &section.ice {
                Some(ice) if !ice.iced[j] => SpanAero {
                    coefficients: bare.clone(),
                    diameter: section.conductor.diameter,
                    ice_angle: 0.0,
                },
                Some(ice) => SpanAero {
                    coefficients: coefficients.clone(),
                    diameter: ice.diameter,
                    ice_angle: ice.angle,
                },
                None => SpanAero {
                    coefficients: coefficients.clone(),
                    diameter: section.conductor.diameter,
                    ice_angle: 0.0,
                },
            })
            .collect(),
    )
}
