//! `epicyclic simulate`: time integration of the model, the `run` summary plus solver statistics,
//! a progress bar on stderr for runs longer than about a second, and the time series streamed to
//! `--out DIR/timeseries.csv` while it runs.

use crate::input::{InputError, ModelArgs};
use crate::output::{ensure_dir, finish, print_result_warnings, History, Summary, TimeSeriesWriter};
use crate::run_cmd::Format;
use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use epicyclic::model::{InitialState, IntegratorKind};
use epicyclic::solve::{Decimate, Flow, NullObserver, Observer, Sample};
use epicyclic::{SimulationRequest, SimulationRun};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::path::PathBuf;
use std::time::{Duration, Instant};

/// Integrator choice on the command line.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum MethodArg {
    /// HHT-α, implicit, fixed step (default).
    Hht,
    /// Dormand–Prince 5(4), explicit, adaptive (ode45).
    Dopri5,
}

/// Initial state on the command line.
#[derive(Clone, Copy, Debug, ValueEnum, PartialEq, Eq)]
pub enum InitialArg {
    /// Frozen-time static solution at t = 0.
    Static,
    /// q = q̇ = 0.
    Zero,
}

/// Arguments of `epicyclic simulate`.
#[derive(Args, Debug)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub model: ModelArgs,
    /// Integrator (default: the model's `simulation.method`).
    #[arg(long, value_enum)]
    pub method: Option<MethodArg>,
    /// End time [s] (default: the end of the window).
    #[arg(long)]
    pub t_end: Option<f64>,
    /// HHT time step [s].
    #[arg(long)]
    pub dt: Option<f64>,
    /// Dormand–Prince relative tolerance (default 1e-3, as ode45).
    #[arg(long)]
    pub rtol: Option<f64>,
    /// Dormand–Prince absolute tolerance (default 1e-6, as ode45).
    #[arg(long)]
    pub atol: Option<f64>,
    /// Dormand–Prince with this fixed step [s] (adaptivity off).
    #[arg(long)]
    pub fixed_step: Option<f64>,
    /// Load-sharing window T0:T1 [s] (default: 0.2 s and one common period).
    #[arg(long, value_name = "T0:T1")]
    pub window: Option<String>,
    /// Output interval [s].
    #[arg(long)]
    pub output_dt: Option<f64>,
    /// Initial state.
    #[arg(long, value_enum)]
    pub initial: Option<InitialArg>,
    /// Keep every K-th output sample in timeseries.csv (the load sharing still uses all).
    #[arg(long, value_name = "K", default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..))]
    pub decimate: u32,
    /// Directory for timeseries.csv (streamed) and summary.json.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Also write time-history plots (PNG and SVG) into --out.
    #[arg(long, requires = "out")]
    pub plot: bool,
    /// What to print on stdout.
    #[arg(long, value_enum, default_value_t = Format::Table)]
    pub format: Format,
}

fn bad(msg: String) -> anyhow::Error {
    InputError(msg).into()
}

fn window(text: &str) -> Result<(f64, f64)> {
    let (a, b) =
        text.split_once(':').ok_or_else(|| bad(format!("--window {text}: expected T0:T1 in seconds")))?;
    let parse =
        |s: &str| s.trim().parse::<f64>().map_err(|_| bad(format!("--window {text}: `{s}` is not a number")));
    let (t0, t1) = (parse(a)?, parse(b)?);
    if !(t0 >= 0.0 && t1 > t0) {
        return Err(bad(format!("--window {text}: need 0 ≤ T0 < T1")));
    }
    Ok((t0, t1))
}

/// Runs `epicyclic simulate`.
pub fn run(args: &SimulateArgs) -> Result<()> {
    let window_s = args.window.as_deref().map(window).transpose()?;
    if let Some(t) = args.t_end {
        if !(t > 0.0 && t.is_finite()) {
            return Err(bad(format!("--t-end {t}: must be > 0")));
        }
    }
    if let Some(spec) = args.model.topology()? {
        return crate::planetary_cmd::simulate(args, &spec, &request(args, window_s));
    }
    let (_, mut train) = args.model.load()?;
    let config = request(args, window_s).configure(&mut train).map_err(|e| bad(e.to_string()))?;
    if let Some(dir) = &args.out {
        ensure_dir(dir)?;
    }
    let system = epicyclic::assembly::assemble(&train).context("assembling the model")?;
    let mut writer = match &args.out {
        Some(dir) => {
            let w = TimeSeriesWriter::create(&dir.join("timeseries.csv"), &system)?;
            Some(Decimate::new(w, args.decimate as usize))
        }
        None => None,
    };
    let mut progress = Progress::new(config.t_end_s);
    let result = {
        let mut observer: (&mut dyn Observer, &mut Progress) = match writer.as_mut() {
            Some(w) => (w, &mut progress),
            None => (&mut NullObserver, &mut progress),
        };
        SimulationRun::new(train, config, &mut observer)
    };
    progress.finish();
    if let Some(w) = writer {
        w.inner.finish()?;
    }
    let run = result.context("time integration")?;
    report(args, &run)
}

/// The flags as a library request.
fn request(args: &SimulateArgs, window_s: Option<(f64, f64)>) -> SimulationRequest {
    SimulationRequest {
        method: args.method.map(|m| match m {
            MethodArg::Hht => IntegratorKind::Hht,
            MethodArg::Dopri5 => IntegratorKind::DormandPrince,
        }),
        t_end_s: args.t_end,
        dt_s: args.dt,
        rtol: args.rtol,
        atol: args.atol,
        fixed_step_s: args.fixed_step,
        window_s,
        output_dt_s: args.output_dt,
        initial: args.initial.map(|i| match i {
            InitialArg::Static => InitialState::FrozenStatic,
            InitialArg::Zero => InitialState::Zero,
        }),
    }
}

fn report(args: &SimulateArgs, run: &SimulationRun) -> Result<()> {
    let summary = Summary::simulation(args.model.label(), run);
    print_result_warnings(&summary);
    let plot = args.plot.then(|| History {
        system: &run.system,
        label: format!("{} ({})", args.model.label(), summary.method),
        times_s: &run.trajectory.times_s,
        forces_n: &run.trajectory.mesh_forces_n,
    });
    finish(&summary, args.out.as_deref(), plot, args.format == Format::Json)
}

/// Progress bar on stderr, shown only once a run has taken more than a second.
pub(crate) struct Progress {
    bar: ProgressBar,
    start: Instant,
    t_end: f64,
    shown: bool,
}

impl Progress {
    /// A hidden bar for a run to `t_end` [s].
    pub(crate) fn new(t_end: f64) -> Self {
        let bar = ProgressBar::with_draw_target(Some(1000), ProgressDrawTarget::hidden());
        if let Ok(style) =
            ProgressStyle::with_template("{spinner} simulated {msg} [{bar:40}] {percent}% eta {eta}")
        {
            bar.set_style(style);
        }
        Self { bar, start: Instant::now(), t_end, shown: false }
    }

    /// Removes the bar.
    pub(crate) fn finish(&self) {
        self.bar.finish_and_clear();
    }
}

impl Observer for Progress {
    fn observe(&mut self, s: &Sample<'_>) -> Flow {
        if !self.shown && self.start.elapsed() > Duration::from_secs(1) {
            self.bar.set_draw_target(ProgressDrawTarget::stderr());
            self.shown = true;
        }
        if self.shown {
            self.bar.set_position((1000.0 * s.t_s / self.t_end) as u64);
            self.bar.set_message(format!("{:.4} s", s.t_s));
        }
        Flow::Continue
    }
}
