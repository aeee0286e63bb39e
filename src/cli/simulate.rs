//! `wheelflat simulate`: one vehicle–track run over a flat; P1, P2, contact loss and the run's cost,
//! with the resolved inputs so that the run can be repeated, and optionally the time histories as CSV.

use super::{FlatArgs, ShapeArgs};
use crate::dynamics::params::ImpactPosition;
use crate::dynamics::{self, Control, FlatInput, FlatSource, InputMode, RunOutput, validate};
use crate::geometry::baselines::{Baseline, MODEL_NAMES};
use crate::geometry::{FlatParams, FlatSurface};
use crate::io::preset::{self, Preset};
use crate::io::run_export::write_run_csv;
use crate::io::run_record::{FlatRecord, RunInputs};
use crate::io::surface_import::SurfaceGrid;
use crate::units::{kmh_to_mps, mm_to_m, mps_to_kmh, n_to_kn, rad_to_mrad, s_to_ms};
use clap::parser::ValueSource;
use clap::{ArgMatches, Args, FromArgMatches, ValueEnum};
use serde::Serialize;
use std::io::{IsTerminal, Write};
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// The options as parsed, and which flat options were given on the command line (they override the
/// preset's flat one by one).
#[derive(Debug, Clone)]
pub struct SimulateArgs {
    pub options: SimulateOptions,
    pub given: Vec<&'static str>,
}

#[derive(Debug, Clone, Args)]
pub struct SimulateOptions {
    /// A wheelflat preset with the flat and the dynamics (version 1 files take the default dynamics);
    /// without it, the shipped CRH3C on slab track with the edge-worn 0.6 mm flat.
    #[arg(long, value_name = "FILE")]
    pub preset: Option<PathBuf>,
    /// Running speed, km/h (120: the CRH3C's speed limit for 0.5–1 mm flats, the paper's Table 4).
    #[arg(
        long = "speed-kmh",
        value_name = "V",
        default_value_t = 120.0,
        allow_negative_numbers = true
    )]
    pub speed_kmh: f64,
    /// The flat's parameters, each one given replacing the preset's.
    #[command(flatten)]
    pub flat: FlatArgs,
    #[command(flatten)]
    pub shape: ShapeArgs,
    /// A Table 1 model of the flat's depth instead of the flat (chord, trajectory, haversine,
    /// indentation, steenbergen), or none for a smooth wheel.
    #[arg(long, value_name = "NAME", conflicts_with = "surface")]
    pub model: Option<String>,
    /// A depth map as `reconstruct --out surface.csv` writes it (x_mm,y_mm,depth_mm), on a wheel of
    /// the preset's (or --wheel-radius-mm's) radius.
    #[arg(long, value_name = "FILE")]
    pub surface: Option<PathBuf>,
    /// How the flat enters the contact: the radius deviation of the section under the contact (the
    /// paper's), or the wheel centre's trajectory over a rigid rail from the geometry.
    #[arg(long, value_enum, default_value_t = Input::RadiusDeviation)]
    pub input: Input,
    /// Where the wheel lands: support, midspan, or a fraction of the span after a support (0 … 1);
    /// default the preset's run.impact_at.
    #[arg(long = "impact-at", value_name = "AT", value_parser = parse_impact_at)]
    pub impact_at: Option<ImpactPosition>,
    /// Time step, s; default the preset's solver.dt. Refused above the model's stability limit.
    #[arg(long, value_name = "S", allow_negative_numbers = true)]
    pub dt: Option<f64>,
    /// Lateral offset of the section under the contact from the centre section, mm [0].
    #[arg(long = "section-mm", value_name = "Y", allow_negative_numbers = true)]
    pub section_mm: Option<f64>,
    /// Machine-readable output.
    #[arg(long)]
    pub json: bool,
    /// Write the time histories as CSV, with the run's inputs as `#` lines on top.
    #[arg(long, value_name = "FILE")]
    pub out: Option<PathBuf>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Input {
    RadiusDeviation,
    Trajectory,
}

impl From<Input> for InputMode {
    fn from(input: Input) -> Self {
        match input {
            Input::RadiusDeviation => InputMode::RadiusDeviation,
            Input::Trajectory => InputMode::Trajectory,
        }
    }
}

/// The flat options by their argument ids, in the order of [`FlatParams`].
const FLAT_OPTIONS: [(&str, &str); 6] = [
    ("depth_mm", "--depth-mm"),
    ("alpha", "--alpha"),
    ("beta", "--beta"),
    ("gamma", "--gamma"),
    ("wheel_radius_mm", "--wheel-radius-mm"),
    ("rail_radius_mm", "--rail-radius-mm"),
];

impl FromArgMatches for SimulateArgs {
    fn from_arg_matches(matches: &ArgMatches) -> Result<Self, clap::Error> {
        let given = FLAT_OPTIONS
            .iter()
            .filter(|(id, _)| matches.value_source(id) == Some(ValueSource::CommandLine))
            .map(|&(_, flag)| flag)
            .collect();
        Ok(Self {
            options: SimulateOptions::from_arg_matches(matches)?,
            given,
        })
    }

    fn update_from_arg_matches(&mut self, matches: &ArgMatches) -> Result<(), clap::Error> {
        *self = Self::from_arg_matches(matches)?;
        Ok(())
    }
}

impl Args for SimulateArgs {
    fn augment_args(cmd: clap::Command) -> clap::Command {
        preset_defaults(SimulateOptions::augment_args(cmd))
    }
    fn augment_args_for_update(cmd: clap::Command) -> clap::Command {
        preset_defaults(SimulateOptions::augment_args_for_update(cmd))
    }
}

/// The flat options' own defaults are not used here (the preset's flat is): --help says so.
fn preset_defaults(cmd: clap::Command) -> clap::Command {
    FLAT_OPTIONS.iter().fold(cmd, |cmd, (id, _)| {
        cmd.mut_arg(*id, |arg| {
            let help = arg.get_help().map(|h| h.to_string()).unwrap_or_default();
            arg.hide_default_value(true)
                .help(format!("{help} [default: the preset's]"))
        })
    })
}

fn parse_impact_at(text: &str) -> Result<ImpactPosition, String> {
    match text {
        "support" => Ok(ImpactPosition::Support),
        "midspan" => Ok(ImpactPosition::Midspan),
        _ => {
            let fraction: f64 = text
                .parse()
                .map_err(|_| format!("'{text}' is not support, midspan or a fraction of the span"))?;
            let at = ImpactPosition::Fraction { fraction };
            validate::impact_at(at).map_err(|e| e.to_string())?;
            Ok(at)
        }
    }
}

/// What a run reports, in the units engineers read.
#[derive(Debug, Serialize)]
struct Report<'a> {
    p1_kn: f64,
    p1_time_ms: f64,
    min_force_kn: f64,
    contact_loss_ms: f64,
    static_load_kn: f64,
    p2_kn: f64,
    p2_jenkins_kn: Option<f64>,
    p2_cutoff_hz: f64,
    dip_angle_mrad: f64,
    dofs: usize,
    steps: usize,
    dt_s: f64,
    dt_limit_s: f64,
    simulated_s: f64,
    wall_s: f64,
    inputs: &'a RunInputs,
}

pub fn run(args: &SimulateArgs, out: &mut dyn Write) -> anyhow::Result<()> {
    let o = &args.options;
    let (inputs, flat) = resolve(args)?;
    let sim = inputs.preset.simulation();
    let output = run_with_progress(&sim, &flat, kmh_to_mps(o.speed_kmh))?;
    if let Some(path) = &o.out {
        write_run_csv(path, &inputs, &output.histories)?;
    }
    let s = &output.summary;
    let report = Report {
        p1_kn: n_to_kn(s.p1),
        p1_time_ms: s_to_ms(s.p1_time),
        min_force_kn: n_to_kn(s.min_force),
        contact_loss_ms: s_to_ms(s.contact_loss),
        static_load_kn: n_to_kn(s.static_load),
        p2_kn: n_to_kn(s.p2),
        p2_jenkins_kn: s.p2_jenkins.map(n_to_kn),
        p2_cutoff_hz: sim.run.p2_cutoff_hz,
        dip_angle_mrad: rad_to_mrad(s.dip_angle),
        dofs: s.dofs,
        steps: s.steps,
        dt_s: s.dt,
        dt_limit_s: s.dt_limit,
        simulated_s: s.simulated,
        wall_s: s.wall,
        inputs: &inputs,
    };
    if o.json {
        serde_json::to_writer_pretty(&mut *out, &report)?;
        writeln!(out)?;
    } else {
        text_report(&report, out)?;
    }
    Ok(())
}

/// The run the options describe: the preset with the command line's changes, and the flat.
fn resolve(args: &SimulateArgs) -> anyhow::Result<(RunInputs, FlatInput)> {
    let o = &args.options;
    let base = match &o.preset {
        Some(path) => Preset::load(path)?,
        None => preset::default_dynamics(),
    };
    anyhow::ensure!(
        validate::speed(kmh_to_mps(o.speed_kmh)).is_ok(),
        "--speed-kmh {} is outside (0, {}] km/h",
        o.speed_kmh,
        mps_to_kmh(validate::MAX_SPEED)
    );
    let mut sim = base.simulation();
    if let Some(dt) = o.dt {
        sim.solver.dt = dt;
    }
    if let Some(at) = o.impact_at {
        sim.run.impact_at = at;
    }
    validate::simulation(&sim)?;
    let params = flat_params(&base.params(), args);
    let section_mm = o.section_mm.unwrap_or(0.0);
    anyhow::ensure!(
        section_mm.is_finite(),
        "--section-mm {section_mm} is not a finite number"
    );
    let (source, record) = flat_source(args, &params)?;
    let resolved = Preset::new(&base.name, &base.description, &params).with_simulation(&sim);
    let inputs = RunInputs {
        wheelflat_version: RunInputs::this_version(),
        preset: resolved,
        flat: record,
        input: o.input.into(),
        section_mm,
        speed_kmh: o.speed_kmh,
    };
    let flat = FlatInput {
        source,
        mode: o.input.into(),
        lateral_offset: mm_to_m(section_mm),
    };
    Ok((inputs, flat))
}

/// The preset's flat with each flat option given on the command line in its place.
fn flat_params(base: &FlatParams, args: &SimulateArgs) -> FlatParams {
    let (flat, shape) = (&args.options.flat, &args.options.shape);
    let given = |flag: &str| args.given.contains(&flag);
    let pick = |flag: &str, option: f64, preset: f64| if given(flag) { option } else { preset };
    FlatParams {
        depth: pick("--depth-mm", mm_to_m(flat.depth_mm), base.depth),
        alpha: pick("--alpha", flat.alpha, base.alpha),
        beta: pick("--beta", shape.beta, base.beta),
        gamma: pick("--gamma", shape.gamma, base.gamma),
        wheel_radius: pick("--wheel-radius-mm", mm_to_m(flat.wheel_radius_mm), base.wheel_radius),
        rail_radius: pick("--rail-radius-mm", mm_to_m(flat.rail_radius_mm), base.rail_radius),
    }
}

fn flat_source(args: &SimulateArgs, params: &FlatParams) -> anyhow::Result<(FlatSource, FlatRecord)> {
    let o = &args.options;
    if let Some(file) = &o.surface {
        // The file is the whole flat; only the wheel radius, which it does not hold, comes from outside.
        if let Some(flag) = args.given.iter().find(|&&f| f != "--wheel-radius-mm") {
            anyhow::bail!("{flag} does not apply with --surface (the file is the flat)");
        }
        let grid = SurfaceGrid::load(file, params.wheel_radius)?;
        let record = FlatRecord::Surface { file: file.clone() };
        return Ok((FlatSource::Geometry(Arc::new(grid)), record));
    }
    let surface = FlatSurface::new(params)?;
    let Some(name) = &o.model else {
        return Ok((FlatSource::Geometry(Arc::new(surface)), FlatRecord::Model));
    };
    anyhow::ensure!(
        o.section_mm.is_none(),
        "--section-mm applies only to the flat itself or a --surface, not to --model"
    );
    if name == "none" {
        return Ok((FlatSource::None, FlatRecord::None));
    }
    let model = Baseline::comparable(name, &surface)
        .ok_or_else(|| anyhow::anyhow!("unknown model '{name}': use {} or none", MODEL_NAMES.join(", ")))?;
    Ok((
        FlatSource::Baseline(model),
        FlatRecord::Baseline { model: name.clone() },
    ))
}

/// A progress line on a terminal's stderr for runs longer than this.
const QUIET_FOR: Duration = Duration::from_secs(1);

/// Runs the simulation, with a watcher that shows its progress on stderr when that is a terminal and
/// the run takes longer than [`QUIET_FOR`].
fn run_with_progress(
    sim: &dynamics::Simulation,
    flat: &FlatInput,
    speed: f64,
) -> Result<RunOutput, dynamics::DynamicsError> {
    let control = Control::default();
    if !std::io::stderr().is_terminal() {
        return dynamics::simulate(sim, flat, speed, &control);
    }
    let done = AtomicBool::new(false);
    std::thread::scope(|scope| {
        let watcher = scope.spawn(|| {
            let start = Instant::now();
            let mut shown = false;
            while !done.load(Ordering::Relaxed) {
                std::thread::park_timeout(Duration::from_millis(100));
                if !done.load(Ordering::Relaxed) && start.elapsed() > QUIET_FOR {
                    eprint!("\rsimulating: {:3.0} %", 100.0 * control.progress());
                    shown = true;
                }
            }
            if shown {
                eprint!("\r{:20}\r", "");
            }
        });
        let result = dynamics::simulate(sim, flat, speed, &control);
        done.store(true, Ordering::Relaxed);
        watcher.thread().unpark();
        result
    })
}

fn text_report(r: &Report<'_>, out: &mut dyn Write) -> std::io::Result<()> {
    let i = r.inputs;
    let flat = match &i.flat {
        FlatRecord::Model => {
            let p = &i.preset;
            format!(
                "d = {} mm, α = {}, β = {}, γ = {}",
                p.depth_mm, p.alpha, p.beta, p.gamma
            )
        }
        FlatRecord::Baseline { model } => format!("{model} of d = {} mm", i.preset.depth_mm),
        FlatRecord::Surface { file } => file.display().to_string(),
        FlatRecord::Reconstruction => "the explorer's reconstruction".to_string(),
        FlatRecord::None => "none (smooth wheel)".to_string(),
    };
    let jenkins = r.p2_jenkins_kn.map_or("–".to_string(), |p| format!("{p:.1} kN"));
    writeln!(
        out,
        "run           {} at {} km/h, flat {flat}",
        i.preset.name, i.speed_kmh
    )?;
    writeln!(out, "P1            {:8.1} kN at {:.2} ms", r.p1_kn, r.p1_time_ms)?;
    writeln!(out, "min force     {:8.1} kN", r.min_force_kn)?;
    writeln!(out, "contact loss  {:8.3} ms", r.contact_loss_ms)?;
    writeln!(out, "static load   {:8.1} kN", r.static_load_kn)?;
    writeln!(
        out,
        "P2            {:8.1} kN ({} Hz low-pass; Jenkins {jenkins})",
        r.p2_kn, r.p2_cutoff_hz
    )?;
    writeln!(out, "dip angle 2α  {:8.2} mrad", r.dip_angle_mrad)?;
    writeln!(
        out,
        "model         {} DOFs, {} steps of {:.3e} s (limit {:.3e} s), {:.3} s simulated in {:.2} s",
        r.dofs, r.steps, r.dt_s, r.dt_limit_s, r.simulated_s, r.wall_s
    )?;
    Ok(())
}
