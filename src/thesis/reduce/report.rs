//! The reduction's report: the two modes, the coupling, the wind in the span
//! frame and the three aerodynamic damping matrices side by side.

use super::ReducedSpan;
use std::fmt;

impl fmt::Display for ReducedSpan {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(
            f,
            "{}: span {} reduced to the segment",
            self.title, self.span
        )?;
        writeln!(
            f,
            "  chord {:.3} m, mid-span node {}, span plane swung {:.3} deg by the mean wind",
            self.chord_m, self.midspan_node, self.swing_deg
        )?;
        writeln!(
            f,
            "  direction   mode  omega [rad/s]  f [Hz]    symmetry        M_eq [kg]  l_eff [m]  m_eq [kg/m]  zeta"
        )?;
        for (name, m) in [("X (y')", &self.horizontal), ("Y (-z')", &self.vertical)] {
            writeln!(
                f,
                "  {name:<10} {:>5}  {:>13.6}  {:>7.5}  {:<14}  {:>9.3}  {:>9.3}  {:>11.5}  {:.5}",
                m.mode,
                m.omega_rad_s,
                m.frequency_hz,
                format!("{:?}", m.symmetry).to_lowercase(),
                m.generalised_mass_kg,
                m.effective_length_m,
                m.mass_per_length_kg_m,
                m.damping_ratio
            )?;
        }
        writeln!(
            f,
            "  coupling length {:.4} m: velocity weights {:.5} (Y in X), {:.5} (X in Y)",
            self.coupling_length_m,
            self.coupling_length_m / self.horizontal.effective_length_m,
            self.coupling_length_m / self.vertical.effective_length_m
        )?;
        writeln!(
            f,
            "  wind {} m/s, in the span frame: incidence {:.4} deg, ice angle {:.4} deg, rho {} kg/m^3, D {} m",
            self.wind_speed_m_s, self.incidence_deg, self.theta_deg, self.air_density_kg_m3, self.diameter_m
        )?;
        let row = |c: &[[f64; 2]; 2]| {
            format!(
                "[[{:.5e}, {:.5e}], [{:.5e}, {:.5e}]]",
                c[0][0], c[0][1], c[1][0], c[1][1]
            )
        };
        writeln!(
            f,
            "  aero damping (y', z') N s/m^2: section {}",
            row(&self.section_aero_damping)
        )?;
        writeln!(
            f,
            "                                 reduced {}",
            row(&self.reduced_aero_damping)
        )?;
        write!(
            f,
            "                                 FE load {}",
            row(&self.fe_aero_damping)
        )
    }
}
