//! `gallop thesis rod|segment` and `gallop scale`: the seed thesis's own models.

use crate::error::OutputError;
use crate::error::{Error, Result};
use crate::model::Section;
use crate::thesis::forces::QuasiSteadyCoefficients;
use crate::thesis::reduce::{self, SegmentCase};
use crate::thesis::rod::{self, RodParams, RodWindParams};
use crate::thesis::scale::{self, Model, ModelDiameter, Prototype};
use crate::thesis::segment::{self, ForceModel, SegmentParams};
use crate::thesis::study::{self, StudyGrid};
use crate::thesis::ThesisError;
use clap::{Args, Subcommand, ValueEnum};
use serde::Serialize;
use std::path::PathBuf;

#[derive(Debug, Subcommand)]
pub enum ThesisCommand {
    /// The wind-tunnel rod on four springs (thesis eq. 4.48–4.90): its four
    /// eigenvalues and frequencies, and with --wind its aerodynamic damping.
    #[command(allow_negative_numbers = true)]
    Rod {
        /// m/s, mean wind speed for the quasi-steady damping of each translation.
        #[arg(long)]
        wind: Option<f64>,
        /// Drag coefficient of the rod section (with --wind).
        #[arg(long, default_value_t = 1.95, requires = "wind")]
        cd: f64,
        /// Lift coefficient of the rod section (with --wind).
        #[arg(long, default_value_t = 0.45, requires = "wind")]
        cl: f64,
        /// 1/rad, slope dC_L/dα of the rod section (with --wind).
        #[arg(long, default_value_t = 0.0, requires = "wind")]
        dcl: f64,
        /// Structural damping ratio of each translation (with --wind).
        #[arg(long, default_value_t = 0.0, requires = "wind")]
        damping: f64,
        /// m, rod diameter (with --wind); default the 18.5 mm steel rod of Appendix II.
        #[arg(long, default_value_t = 0.0185, requires = "wind")]
        diameter: f64,
        /// Print JSON instead of a table.
        #[arg(long)]
        json: bool,
    },
    /// The thesis's 2-DOF conductor segment (eq. 2.36–2.37, 3.1–3.7) by
    /// fixed-step RK4; prints the orbit's metrics.
    #[command(allow_negative_numbers = true)]
    Segment(SegmentArgs),
    /// Chapter 3's parametric study (U, theta, beta, damping; orbits after 5,
    /// 15 and 25 s) with the segment's two force models and the
    /// finite-element span: orbit plots (PNG, SVG) and summary.csv in DIR.
    Study {
        /// Output directory (created if missing).
        #[arg(long)]
        out: PathBuf,
        /// The finite-element span (its [aero], [wind], [solver] are replaced).
        #[arg(long, default_value = "meshes/thesis-bersfort-142m.toml")]
        case: PathBuf,
    },
}

/// Which force model drives the segment.
#[derive(Debug, Clone, Copy, ValueEnum)]
pub enum SegmentForces {
    /// The thesis's forces, linearised in the velocities.
    Thesis,
    /// Full quasi-steady forces of the relative wind.
    Full,
}

#[derive(Debug, Args)]
pub struct SegmentArgs {
    /// m/s, mean wind speed U.
    #[arg(long, default_value_t = 5.0)]
    wind: f64,
    /// degrees, ice angle θ.
    #[arg(long, default_value_t = 0.0)]
    theta: f64,
    /// degrees, wind incidence β above the horizontal, in [−90, 90].
    #[arg(long, default_value_t = 0.0)]
    beta: f64,
    /// Structural damping ratio.
    #[arg(long, default_value_t = 0.0)]
    damping: f64,
    /// s, simulated time.
    #[arg(long, default_value_t = 25.0)]
    duration: f64,
    /// s, RK4 step.
    #[arg(long, default_value_t = 1e-3)]
    dt: f64,
    /// Iced conductor of section 4.5.2 (58 mm² of ice, C_D = 1.95, C_L = 0.45)
    /// instead of the bare one (C_D = 1, C_L = 0.65).
    #[arg(long)]
    iced: bool,
    /// Force model.
    #[arg(long, value_enum, default_value_t = SegmentForces::Full)]
    forces: SegmentForces,
    /// Print JSON (parameters, metrics and the sampled orbit).
    #[arg(long)]
    json: bool,
    /// Segment case file (as `gallop reduce --write-case` writes): modal
    /// masses, frequencies, damping, coupling and tabulated coefficients,
    /// with full relative-velocity forces. --duration and --dt still apply.
    #[arg(long, conflicts_with_all = ["wind", "theta", "beta", "damping", "iced", "forces"])]
    case: Option<PathBuf>,
}

/// Arguments of `gallop reduce`.
#[derive(Debug, Args)]
pub struct ReduceArgs {
    /// Case file (TOML) with `[aero]` and `[wind]`, see docs/case-format.md.
    case: PathBuf,
    /// 1-based span to reduce.
    #[arg(long, default_value_t = 1)]
    span: usize,
    /// Print JSON (SI units) instead of a table.
    #[arg(long)]
    json: bool,
    /// Write the reduced model as a case for `gallop thesis segment --case`.
    #[arg(long)]
    write_case: Option<PathBuf>,
}

/// Arguments of `gallop scale`; without any, the Appendix II cases.
#[derive(Debug, Args)]
pub struct ScaleArgs {
    /// m, prototype span.
    #[arg(long, requires = "model_length")]
    span: Option<f64>,
    /// m, prototype conductor diameter.
    #[arg(long, default_value_t = 0.03556, requires = "span")]
    diameter: f64,
    /// kg/m, prototype mass per length.
    #[arg(long, default_value_t = 2.375, requires = "span")]
    mass_per_length: f64,
    /// kg/m³, prototype material density.
    #[arg(long, default_value_t = 2700.0, requires = "span")]
    density: f64,
    /// rad/s, prototype horizontal natural frequency.
    #[arg(long, default_value_t = 39.02, requires = "span")]
    omega_x: f64,
    /// rad/s, prototype vertical natural frequency.
    #[arg(long, default_value_t = 39.02, requires = "span")]
    omega_y: f64,
    /// m, model length.
    #[arg(long)]
    model_length: Option<f64>,
    /// m, model diameter (or give --distortion).
    #[arg(long, conflicts_with = "distortion", requires = "span")]
    model_diameter: Option<f64>,
    /// Diameter distortion factor ϑ, D_model = ϑ Δ_l D_prototype.
    #[arg(long, requires = "span")]
    distortion: Option<f64>,
    /// kg/m³, model material density.
    #[arg(long, default_value_t = scale::STEEL_DENSITY_KG_M3, requires = "span")]
    model_density: f64,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

fn print<T: Serialize + std::fmt::Display>(value: &T, json: bool) -> Result<()> {
    if json {
        let text = serde_json::to_string_pretty(value).map_err(OutputError::from)?;
        println!("{text}");
    } else {
        println!("{value}");
    }
    Ok(())
}

/// Runs `gallop thesis ...`.
pub fn run(command: ThesisCommand) -> Result<()> {
    match command {
        ThesisCommand::Rod {
            wind,
            cd,
            cl,
            dcl,
            damping,
            diameter,
            json,
        } => {
            let params = RodParams::appendix_ii();
            let modes = rod::rod_modes(&params)?;
            match wind {
                None => print(&modes, json),
                Some(speed) => {
                    if !dcl.is_finite() {
                        return Err(Error::Usage(format!("--dcl {dcl}: must be finite")));
                    }
                    let mut coefficients =
                        QuasiSteadyCoefficients::constant(1.25, diameter, cd, cl)?;
                    coefficients.dcl_dalpha = dcl;
                    let response = rod::rod_wind_response(
                        &params,
                        &RodWindParams {
                            wind_speed_m_s: speed,
                            coefficients,
                            structural_damping_ratio: damping,
                        },
                    )?;
                    if !json {
                        println!("{modes}");
                    }
                    print(&response, json)
                }
            }
        }
        ThesisCommand::Study { out, case } => {
            let report = study::run_study(&StudyGrid::chapter_3(), &case, &out)?;
            println!(
                "{} rows in {}, {} plots in {}, {:.1} s",
                report.rows.len(),
                report.summary_csv.display(),
                report.plots.len(),
                out.join("plots").display(),
                report.elapsed_s
            );
            Ok(())
        }
        ThesisCommand::Segment(a) => {
            if let Some(path) = &a.case {
                let case = SegmentCase::from_file(path, a.duration, a.dt)?;
                let mut p = case.params;
                p.sample_every = ((a.duration / a.dt / 2000.0).ceil() as usize).max(1);
                if !a.json {
                    println!("{}", case.title);
                }
                return print(
                    &segment::simulate_segment_with(&p, &case.aero)
                        .map_err(ThesisError::into_error)?,
                    a.json,
                );
            }
            let mut p = if a.iced {
                SegmentParams::iced_theta90()
            } else {
                SegmentParams::default()
            };
            p.wind_speed_m_s = a.wind;
            p.theta_deg = a.theta;
            p.beta_deg = a.beta;
            p.damping_ratio = a.damping;
            p.duration_s = a.duration;
            p.dt_s = a.dt;
            p.force_model = match a.forces {
                SegmentForces::Thesis => ForceModel::ThesisLinearised,
                SegmentForces::Full => ForceModel::RelativeVelocity,
            };
            // Keep the printed orbit to about 2000 samples.
            p.sample_every = ((a.duration / a.dt / 2000.0).ceil() as usize).max(1);
            print(
                &segment::simulate_segment(&p).map_err(ThesisError::into_error)?,
                a.json,
            )
        }
    }
}

/// Runs `gallop scale`.
pub fn run_scale(a: ScaleArgs) -> Result<()> {
    let results = match (a.span, a.model_length) {
        (Some(span), Some(length)) => {
            let prototype = Prototype {
                span_m: span,
                diameter_m: a.diameter,
                mass_per_length_kg_m: a.mass_per_length,
                density_kg_m3: a.density,
                omega_x_rad_s: a.omega_x,
                omega_y_rad_s: a.omega_y,
            };
            let diameter = match (a.model_diameter, a.distortion) {
                (Some(d), None) => ModelDiameter::Diameter(d),
                (None, Some(f)) => ModelDiameter::DistortionFactor(f),
                _ => {
                    return Err(Error::Usage(
                        "give the model's size by --model-diameter or --distortion".into(),
                    ))
                }
            };
            let model = Model {
                length_m: length,
                diameter,
                density_kg_m3: a.model_density,
            };
            vec![scale::scale_model(&prototype, &model, None)?]
        }
        (None, None) => scale::appendix_ii_cases()?,
        _ => {
            return Err(Error::Usage(
                "give both --span and --model-length for a custom model, or neither for the thesis's Appendix II cases".into(),
            ))
        }
    };
    if a.json {
        let text = serde_json::to_string_pretty(&results).map_err(OutputError::from)?;
        println!("{text}");
    } else {
        for r in &results {
            println!("{r}");
        }
    }
    Ok(())
}

/// m, upward mid-span displacement from the mean-wind equilibrium at which a
/// written segment case starts (the default `[initial] amplitude` of a case).
const WRITTEN_START_M: f64 = 0.01;

/// Runs `gallop reduce`.
pub fn run_reduce(a: ReduceArgs) -> Result<()> {
    let section = Section::from_file(&a.case)?;
    if a.span == 0 {
        return Err(Error::Usage("spans are numbered from 1".into()));
    }
    if let Some(path) = &a.write_case {
        crate::output::check_not_input(path, &a.case)?;
    }
    let reduced = reduce::reduce_span(&section, a.span - 1)?;
    if let Some(path) = &a.write_case {
        // Duration and step are given to `gallop thesis segment`, not stored;
        // the segment starts at its mean-wind equilibrium, displaced upward.
        let text = reduced
            .segment_case(1.0, 1e-3, [0.0, WRITTEN_START_M])
            .to_toml();
        crate::output::write_text(path, &text)?;
    }
    print(&reduced, a.json)?;
    if let (Some(path), false) = (&a.write_case, a.json) {
        println!("segment case written to {}", path.display());
    }
    Ok(())
}
