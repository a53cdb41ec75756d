//! `epicyclic simulate`: time integration of the model, the `run` summary plus solver statistics,
//! a progress bar on stderr for runs longer than about a second, and the time series streamed to
//! `--out DIR/timeseries.csv` while it runs.

use crate::input::{InputError, ModelArgs};
use crate::output::{ensure_dir, finish, History, Summary, TimeSeriesWriter};
use crate::run_cmd::Format;
use anyhow::{Context, Result};
use clap::{Args, ValueEnum};
use epicyclic::model::InitialState;
use epicyclic::solve::{Decimate, Flow, Method, NullObserver, Observer, Sample};
use epicyclic::{sim_config, SimulationRun};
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
    let (_, mut train) = args.model.load()?;
    if let Some(w) = &args.window {
        train.simulation.window_s = window(w)?;
    }
    let mut config = sim_config(&train);
    apply_overrides(args, &mut config)?;
    if let Some(t) = args.t_end {
        if !(t > 0.0 && t.is_finite()) {
            return Err(bad(format!("--t-end {t}: must be > 0")));
        }
        config.t_end_s = t;
        let (t0, t1) = train.simulation.window_s;
        train.simulation.window_s = (t0.min(t), t1.min(t));
    }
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
    progress.bar.finish_and_clear();
    if let Some(w) = writer {
        w.inner.finish()?;
    }
    let run = result.context("time integration")?;
    report(args, &run)
}

fn apply_overrides(args: &SimulateArgs, config: &mut epicyclic::solve::SimConfig) -> Result<()> {
    if let Some(dt) = args.output_dt {
        config.output_dt_s = dt;
    }
    if let Some(init) = args.initial {
        config.initial = match init {
            InitialArg::Static => InitialState::FrozenStatic,
            InitialArg::Zero => InitialState::Zero,
        };
    }
    let (dt0, alpha0, rtol0, atol0) = match config.method {
        Method::Hht { dt_s, alpha } => (dt_s, alpha, 1e-3, 1e-6),
        Method::DormandPrince { rtol, atol, .. } => (1e-4, -0.05, rtol, atol),
    };
    let method = args.method.unwrap_or(match config.method {
        Method::Hht { .. } => MethodArg::Hht,
        Method::DormandPrince { .. } => MethodArg::Dopri5,
    });
    config.method = match method {
        MethodArg::Hht => Method::Hht { dt_s: args.dt.unwrap_or(dt0), alpha: alpha0 },
        MethodArg::Dopri5 => Method::DormandPrince {
            rtol: args.rtol.unwrap_or(rtol0),
            atol: args.atol.unwrap_or(atol0),
            fixed_step_s: args.fixed_step,
            max_step_s: None,
        },
    };
    if let (MethodArg::Hht, Some(dt), None) = (method, args.dt, args.output_dt) {
        // a new step without a new output interval: sample at the step points
        config.output_dt_s = dt;
    }
    Ok(())
}

fn method_name(m: &Method) -> String {
    match m {
        Method::Hht { dt_s, alpha } => format!("HHT-α (α = {alpha}, Δt = {dt_s:e} s)"),
        Method::DormandPrince { rtol, atol, fixed_step_s: None, .. } => {
            format!("Dormand–Prince 5(4) (rtol = {rtol:e}, atol = {atol:e})")
        }
        Method::DormandPrince { fixed_step_s: Some(h), .. } => {
            format!("Dormand–Prince 5(4), fixed step {h:e} s")
        }
    }
}

fn report(args: &SimulateArgs, run: &SimulationRun) -> Result<()> {
    let window = run.train.simulation.window_s;
    let samples = run.sharing.as_ref().map(|s| s.window_s).ok();
    let count = run.trajectory.times_s.iter().filter(|&&t| t < window.1).count();
    let mut summary = Summary::new(
        args.model.label(),
        &format!("time integration, {}", method_name(&run.config.method)),
        &run.train,
        run.sharing.as_ref().map_err(|e| e.to_string()),
        samples.unwrap_or(window),
        count,
    );
    summary.solver = Some(run.outcome);
    if let Ok(sharing) = &run.sharing {
        summary.warn(epicyclic::validity::tension_warnings(&run.system, sharing));
    }
    let plot = args.plot.then(|| History {
        system: &run.system,
        label: format!("{} ({})", args.model.label(), summary.method),
        times_s: &run.trajectory.times_s,
        forces_n: &run.trajectory.mesh_forces_n,
    });
    finish(&summary, args.out.as_deref(), plot, args.format == Format::Json)
}

/// Progress bar on stderr, shown only once a run has taken more than a second.
struct Progress {
    bar: ProgressBar,
    start: Instant,
    t_end: f64,
    shown: bool,
}

impl Progress {
    fn new(t_end: f64) -> Self {
        let bar = ProgressBar::with_draw_target(Some(1000), ProgressDrawTarget::hidden());
        if let Ok(style) =
            ProgressStyle::with_template("{spinner} simulated {msg} [{bar:40}] {percent}% eta {eta}")
        {
            bar.set_style(style);
        }
        Self { bar, start: Instant::now(), t_end, shown: false }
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
