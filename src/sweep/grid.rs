//! The parameter grid of a sweep: its axes, the numbering of its cases and
//! the slices (shards) a cluster scheduler hands to separate machines.

use crate::error::{CaseError, Error};
use crate::model::Section;

/// A parameter a sweep can vary.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Axis {
    /// m/s, `[wind] speed`.
    WindSpeed,
    /// degrees in the table (rad inside), `[ice] angle_deg`.
    IceAngle,
    /// degrees in the table, `[wind] incidence_deg`.
    Incidence,
    /// Fraction of critical, `[damping] ratio`.
    Damping,
    /// m, equivalent radial ice thickness t: ice mass ρ_i π t (d + t) per
    /// metre and iced diameter d + 2t, d the bare diameter.
    IceThickness,
    /// kg, the mass of the first `[[pendulum]]` (issue 24's device study).
    PendulumMass,
    /// Fraction of its span (0 < p < 1), the position of the first
    /// `[[pendulum]]`.
    PendulumPosition,
    /// n ≥ 0 pendulums, copies of the first `[[pendulum]]` evenly spaced
    /// at k/(n + 1), k = 1 … n, of its span, replacing every
    /// `[[pendulum]]`. Last in the grid, so that a swept mass reaches
    /// every copy.
    PendulumCount,
}

impl Axis {
    /// The axes in the order of the grid (the last varies fastest).
    pub const ALL: [Axis; 8] = [
        Axis::WindSpeed,
        Axis::IceAngle,
        Axis::Incidence,
        Axis::Damping,
        Axis::IceThickness,
        Axis::PendulumMass,
        Axis::PendulumPosition,
        Axis::PendulumCount,
    ];

    /// The column of the results table, with its unit.
    pub fn column(self) -> &'static str {
        match self {
            Axis::WindSpeed => "wind_speed_m_s",
            Axis::IceAngle => "ice_angle_deg",
            Axis::Incidence => "incidence_deg",
            Axis::Damping => "damping_ratio",
            Axis::IceThickness => "ice_thickness_m",
            Axis::PendulumMass => "pendulum_mass_kg",
            Axis::PendulumPosition => "pendulum_position",
            Axis::PendulumCount => "pendulum_count",
        }
    }

    /// The axis whose table column is `name`.
    pub fn from_column(name: &str) -> Option<Axis> {
        Axis::ALL.into_iter().find(|a| a.column() == name)
    }

    /// A label for plots: quantity and unit.
    pub fn label(self) -> &'static str {
        match self {
            Axis::WindSpeed => "mean wind speed U [m/s]",
            Axis::IceAngle => "ice angle θ [°]",
            Axis::Incidence => "wind incidence β [°]",
            Axis::Damping => "structural damping ratio ζ [1]",
            Axis::IceThickness => "radial ice thickness t [m]",
            Axis::PendulumMass => "pendulum mass [kg]",
            Axis::PendulumPosition => "pendulum position [fraction of the span]",
            Axis::PendulumCount => "pendulums on the span [1]",
        }
    }

    /// Whether the case has what this axis varies, else the error naming the
    /// missing table.
    pub fn check(self, section: &Section) -> Result<(), CaseError> {
        let why = format!("a sweep over {} needs", self.column());
        match self {
            Axis::WindSpeed | Axis::Incidence if section.wind.is_none() => {
                Err(section.missing("wind", &format!("{why} a [wind] table")))
            }
            Axis::IceAngle | Axis::IceThickness if section.ice.is_none() => Err(section.missing(
                "ice",
                &format!("{why} an [ice] table (which spans are iced)"),
            )),
            // One subconductor's ice thickness would set the chain's ice
            // mass and the bundle's reference diameter (docs/bundles.md).
            Axis::IceThickness if section.bundle.is_some() => Err(CaseError::Invalid {
                path: section.label.clone(),
                key: "conductor.bundle".into(),
                reason: format!("{why} a single conductor: not yet applied to a bundle"),
            }),
            Axis::PendulumMass | Axis::PendulumPosition | Axis::PendulumCount
                if section.pendulums.is_empty() =>
            {
                Err(section.missing("pendulum", &format!("{why} a [[pendulum]] to vary")))
            }
            _ => Ok(()),
        }
    }

    /// Sets the parameter to `value` (the table's units) in `section`.
    ///
    /// # Errors
    /// [`CaseError::Invalid`] naming the key if the value is physically
    /// impossible (negative speed, damping outside [0, 1), |β| ≥ 90°, ...).
    pub fn apply(self, section: &mut Section, value: f64) -> Result<(), CaseError> {
        self.check(section)?;
        let invalid = |key: &str, reason: String| CaseError::Invalid {
            path: section.label.clone(),
            key: key.into(),
            reason,
        };
        if !value.is_finite() {
            return Err(invalid(self.column(), format!("{value} is not finite")));
        }
        let bare_diameter = section.conductor.diameter;
        match self {
            Axis::WindSpeed if value < 0.0 => Err(invalid(
                "wind.speed",
                format!("{value} m/s: the speed must not be negative"),
            )),
            Axis::Incidence if value.abs() >= 90.0 => Err(invalid(
                "wind.incidence_deg",
                format!("{value}°: the incidence must lie in (-90°, 90°)"),
            )),
            Axis::Damping if !(0.0..1.0).contains(&value) => Err(invalid(
                "damping.ratio",
                format!("{value}: the ratio must lie in [0, 1)"),
            )),
            Axis::IceThickness if value < 0.0 => Err(invalid(
                "ice.thickness",
                format!("{value} m: the thickness must not be negative"),
            )),
            Axis::PendulumMass if value <= 0.0 => Err(invalid(
                "pendulum[1].mass",
                format!("{value} kg: the mass must be positive"),
            )),
            Axis::PendulumPosition if !(value > 0.0 && value < 1.0) => Err(invalid(
                "pendulum[1].position",
                format!("{value}: the position must lie strictly between 0 and 1"),
            )),
            Axis::PendulumCount
                if !(value >= 0.0
                    && value.fract() == 0.0
                    && value < section.elements_per_span as f64) =>
            {
                Err(invalid(
                    "pendulum",
                    format!(
                        "{value} pendulums: the count must be a whole number from 0 to {} (one \
                         fewer than the span's elements)",
                        section.elements_per_span - 1
                    ),
                ))
            }
            Axis::WindSpeed => {
                section.wind.as_mut().expect("checked").speed = value;
                Ok(())
            }
            Axis::Incidence => {
                section.wind.as_mut().expect("checked").incidence = value.to_radians();
                Ok(())
            }
            Axis::IceAngle => {
                section.ice.as_mut().expect("checked").angle = value.to_radians();
                Ok(())
            }
            Axis::Damping => {
                section.damping_ratio = value;
                Ok(())
            }
            Axis::IceThickness => {
                let ice = section.ice.as_mut().expect("checked");
                ice.mass_per_length =
                    ice.density * std::f64::consts::PI * value * (bare_diameter + value);
                ice.diameter = bare_diameter + 2.0 * value;
                Ok(())
            }
            Axis::PendulumMass => {
                section.pendulums[0].mass = value;
                Ok(())
            }
            Axis::PendulumPosition => {
                section.pendulums[0].position = value;
                Ok(())
            }
            Axis::PendulumCount => {
                let (first, n) = (section.pendulums[0], value as usize);
                section.pendulums = (1..=n)
                    .map(|k| crate::model::DetuningPendulum {
                        position: k as f64 / (n + 1) as f64,
                        ..first
                    })
                    .collect();
                Ok(())
            }
        }
    }
}

/// The axes of a sweep with their values, in [`Axis::ALL`] order; the
/// cases are their Cartesian product, numbered with the last axis fastest.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    pub axes: Vec<(Axis, Vec<f64>)>,
}

impl Grid {
    /// A grid over the given axes (any order; each at most once, with at
    /// least one value).
    ///
    /// # Panics
    /// If an axis repeats or has no value.
    pub fn new(mut axes: Vec<(Axis, Vec<f64>)>) -> Self {
        axes.sort_by_key(|(a, _)| Axis::ALL.iter().position(|b| b == a));
        assert!(
            axes.windows(2).all(|w| w[0].0 != w[1].0),
            "Grid::new: an axis repeats"
        );
        assert!(
            axes.iter().all(|(_, v)| !v.is_empty()),
            "Grid::new: an axis without values"
        );
        Self { axes }
    }

    /// Number of cases (1 for a grid without axes: the case itself).
    pub fn len(&self) -> usize {
        self.axes.iter().map(|(_, v)| v.len()).product()
    }

    /// Whether the grid has no case (never: an empty product is one case).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The parameter values of case `index`, one per axis.
    ///
    /// # Panics
    /// If `index` is not below [`Self::len`].
    pub fn point(&self, index: usize) -> Vec<f64> {
        assert!(index < self.len(), "Grid::point: case {index} out of range");
        let mut rest = index;
        let mut values: Vec<f64> = self
            .axes
            .iter()
            .rev()
            .map(|(_, v)| {
                let x = v[rest % v.len()];
                rest /= v.len();
                x
            })
            .collect();
        values.reverse();
        values
    }

    /// `base` with case `index`'s parameters set.
    ///
    /// # Errors
    /// As [`Axis::apply`].
    pub fn case(&self, base: &Section, index: usize) -> Result<Section, Error> {
        let mut section = base.clone();
        for ((axis, _), value) in self.axes.iter().zip(self.point(index)) {
            axis.apply(&mut section, value)?;
        }
        Ok(section)
    }

    /// A one-line description, `wind_speed_m_s=[2, 3, …] (19) × …`, that
    /// identifies the grid in result files (shards of one sweep share it).
    pub fn describe(&self) -> String {
        if self.axes.is_empty() {
            return "the case as given (1 case)".into();
        }
        let axes: Vec<String> = self
            .axes
            .iter()
            .map(|(a, v)| {
                let values: Vec<String> = v.iter().map(|x| x.to_string()).collect();
                format!("{}=[{}]", a.column(), values.join(" "))
            })
            .collect();
        format!("{} ({} cases)", axes.join(" x "), self.len())
    }
}

/// The slice K of N of a grid: cases K−1, K−1+N, K−1+2N, …, so that every
/// shard gets cases from the whole grid (cheap and expensive alike).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// 1-based.
    pub index: usize,
    pub count: usize,
}

impl Shard {
    /// The whole grid.
    pub const ALL: Shard = Shard { index: 1, count: 1 };

    /// The case indices of this shard in a grid of `cases`.
    pub fn cases(self, cases: usize) -> impl Iterator<Item = usize> {
        (self.index - 1..cases).step_by(self.count)
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.index, self.count)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn last_axis_varies_fastest() {
        let g = Grid::new(vec![
            (Axis::IceAngle, vec![0.0, 90.0, 180.0]),
            (Axis::WindSpeed, vec![5.0, 10.0]),
        ]);
        assert_eq!(g.axes[0].0, Axis::WindSpeed);
        assert_eq!(g.len(), 6);
        assert_eq!(g.point(0), vec![5.0, 0.0]);
        assert_eq!(g.point(2), vec![5.0, 180.0]);
        assert_eq!(g.point(3), vec![10.0, 0.0]);
        assert_eq!(g.point(5), vec![10.0, 180.0]);
    }

    #[test]
    fn shards_partition_the_grid() {
        let cases = 23;
        let mut seen = vec![0; cases];
        for k in 1..=4 {
            for i in (Shard { index: k, count: 4 }).cases(cases) {
                seen[i] += 1;
            }
        }
        assert!(seen.iter().all(|&s| s == 1));
    }

    #[test]
    fn ice_thickness_sets_mass_and_diameter() {
        let path = std::path::Path::new("meshes/three-span-section.toml");
        let mut section = Section::from_file(path).unwrap();
        Axis::IceThickness.apply(&mut section, 0.01).unwrap();
        let ice = section.ice.as_ref().unwrap();
        let d = section.conductor.diameter;
        // Glaze at the default density round the bare conductor.
        let area = std::f64::consts::PI / 4.0 * ((d + 0.02).powi(2) - d * d);
        assert!((ice.mass_per_length - crate::model::case::GLAZE_ICE_DENSITY * area).abs() < 1e-12);
        assert!((ice.diameter - (d + 0.02)).abs() < 1e-15);
        let err = Axis::Damping.apply(&mut section, 1.0).unwrap_err();
        assert!(err.to_string().contains("damping.ratio"), "{err}");
    }
}
