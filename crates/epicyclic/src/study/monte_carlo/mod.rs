//! Tolerance Monte Carlo (MONTECARLO.md): manufacturing and assembly tolerances become random
//! mesh errors, every random gearbox is evaluated exactly by superposing influence functions of
//! the linear model, and the load-sharing distribution is summarised against the K_γ factors.
//!
//! Pipeline (one way, no I/O):
//!
//! ```text
//! ToleranceSpec (serde, µm) ─validate(&GearTrain)→ ErrorModel (SI bounds, laws, source ids)
//!   ─InfluenceMap::new→ H_mj per source and mesh (one harmonic solve per frequency)
//!   ─MonteCarlo::chunk(c)→ Chunk of records (Philox draws, certified extrema)
//!   ─summarise / linear_shares / sobol / allocate → summaries, rankings, designs
//! ```
//!
//! A planetary (topology) train takes the same pipeline through
//! [`ToleranceSpec::validate_topology`] and [`MonteCarlo::from_topology`]: sources per central
//! gear, planet step and pin hole, influence functions from the exact periodic solve that
//! [`PlanetaryRun`](crate::PlanetaryRun) uses, stages = mesh groups, `star{i}` = planets.
//!
//! A sample is a pure function of (model, tolerances, seed, sample index, stream): results do
//! not depend on threads, chunk order or resuming (§5.2).
//!
//! ```
//! use epicyclic::study::monte_carlo::{MonteCarlo, ToleranceSpec};
//! let train = epicyclic::model::preset("paper").unwrap().validate().unwrap();
//! let tol = ToleranceSpec::from_toml_str(
//!     "[tolerances.explicit.ring]\neccentricity_um = 12.0\n[tolerances.distributions]\nvector = \"fixed\"",
//! ).unwrap();
//! let mc = MonteCarlo::new(&train, tol.validate(&train).unwrap()).unwrap();
//! let records = mc.records(0..4, 0);
//! // a single rotating source is phase-invariant (MC8): every sample gives the same LSC
//! let col = mc.layout.lsc_column(0);
//! assert!((records.value(0, col) - records.value(3, col)).abs() < 1e-9);
//! ```

mod aggregate;
mod allocate;
mod extrema;
mod facts;
mod influence;
pub mod iso;
mod planetary_influence;
mod planetary_sources;
mod rng;
mod sample;
mod sensitivity;
mod sources;
mod spec;
mod summary;
mod trig;
mod validate;

pub use aggregate::{summarise, summarise_in_passes, FINE_BINS};
pub use allocate::{
    allocate, cvar_sorted, design_cost, monotonicity, Allocation, AllocationRequest, Criterion,
    MonotonicityCheck, MonotonicityViolation, NonGearShares, Trial,
};
pub use facts::TrainFacts;
pub use influence::{check_linear, Column, InfluenceError, InfluenceMap, StageMap};
pub use planetary_influence::MAX_HARMONIC;
pub use rng::{philox4x32_10, stream, uniforms, UniformPair, RNG_LAYOUT};
pub use sample::{draw_inputs, ColumnType, RecordLayout, SampleEvaluator, CANDIDATE_LIMIT};
pub use sensitivity::{linear_shares, sobol, GroupShare, SobolIndex, SobolOutput, BOOTSTRAP_REPLICATES};
pub use sources::{Distribution, GearKind, Source, SourceBody, SourceType, TopologyBody, TopologyPart};
pub use spec::*;
pub use summary::{
    binom_cdf, clopper_pearson, k_gamma_tables, order_statistic_interval, quantile_sorted, quantile_with,
    wilks_rank, worst_case, Exceedance, Histogram, KGammaEquivalent, KGammaTable, QuantileSummary,
    StageSummary, Summary, WorstCase, HISTOGRAM_BINS, INTERVAL_LEVEL,
};
pub use validate::{flank_tolerances, gear_size, ErrorModel, Settings};

use crate::model::{GearTrain, Topology, ValidModel};
use rayon::prelude::*;

/// Any error of a Monte Carlo study.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MonteCarloError {
    /// Bad tolerance file or setting.
    #[error(transparent)]
    Tolerance(#[from] ToleranceError),
    /// The model cannot be studied.
    #[error(transparent)]
    Influence(#[from] InfluenceError),
}

/// A block of consecutive records, row-major (`rows × layout.width()` values, column 0 the
/// sample index as f64, exact below 2⁵³).
#[derive(Debug, Clone, PartialEq)]
pub struct Records {
    /// First sample index.
    pub start: u64,
    /// Values per row.
    pub width: usize,
    /// Row-major values.
    pub values: Vec<f64>,
}

impl Records {
    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.values.len().checked_div(self.width).unwrap_or(0)
    }

    /// Value of `row`, `column`.
    pub fn value(&self, row: usize, column: usize) -> f64 {
        self.values[row * self.width + column]
    }

    /// One column as a vector.
    pub fn column(&self, column: usize) -> Vec<f64> {
        (0..self.rows()).map(|r| self.value(r, column)).collect()
    }

    /// Appends `other` (which must follow this block).
    pub fn extend(&mut self, other: &Records) {
        self.values.extend_from_slice(&other.values);
    }
}

/// A ready-to-run study: the influence map of a train for an error model.
#[derive(Debug, Clone)]
pub struct MonteCarlo {
    /// The influence map.
    pub map: InfluenceMap,
    /// The error model it was built for.
    pub model: ErrorModel,
    /// The record layout.
    pub layout: RecordLayout,
}

impl MonteCarlo {
    /// Builds the influence map (refuses a nonlinear or time-varying model naming the field).
    pub fn new(train: &GearTrain, model: ErrorModel) -> Result<Self, MonteCarloError> {
        let map = InfluenceMap::new(train, &model)?;
        let layout = RecordLayout::new(&map);
        Ok(Self { map, model, layout })
    }

    /// Builds the influence map of a planetary (topology) train from the exact periodic solve
    /// that [`PlanetaryRun`](crate::PlanetaryRun) uses; stages are the mesh groups, `star{i}`
    /// columns the planets (refuses a nonlinear, time-varying, resting or unanchored train
    /// naming the field or the cause).
    pub fn from_topology(topology: &Topology, model: ErrorModel) -> Result<Self, MonteCarloError> {
        let map = InfluenceMap::from_topology(topology, &model)?;
        let layout = RecordLayout::new(&map);
        Ok(Self { map, model, layout })
    }

    /// [`new`](Self::new) or [`from_topology`](Self::from_topology) by the model's form.
    pub fn from_model(valid: &ValidModel, model: ErrorModel) -> Result<Self, MonteCarloError> {
        match valid {
            ValidModel::Star(train) => Self::new(train, model),
            ValidModel::Topology(topology) => Self::from_topology(topology, model),
        }
    }

    /// Seed of the study.
    pub fn seed(&self) -> u64 {
        self.model.settings.seed
    }

    /// Records of the samples `range` of `stream`, sequentially.
    pub fn records(&self, range: std::ops::Range<u64>, stream: u32) -> Records {
        let mut ev = SampleEvaluator::new(&self.map);
        let width = self.layout.width();
        let n = (range.end - range.start) as usize;
        let mut values = vec![0.0; n * width];
        for (row, s) in values.chunks_exact_mut(width).zip(range.clone()) {
            ev.sample(self.seed(), s, stream, row);
        }
        Records { start: range.start, width, values }
    }

    /// Number of chunks that hold `samples` samples.
    pub fn chunk_count(&self, samples: u64) -> usize {
        samples.div_ceil(self.model.settings.chunk_size as u64) as usize
    }

    /// Chunk `c` of a study of `samples` samples: indices [cB, min((c+1)B, samples)).
    pub fn chunk(&self, c: usize, samples: u64) -> Records {
        let b = self.model.settings.chunk_size as u64;
        let start = c as u64 * b;
        self.records(start..(start + b).min(samples), stream::MAIN)
    }

    /// Computes the chunks `chunks` in parallel (on the current rayon pool) and hands each to
    /// `sink` as it completes, in any order; stops at the first sink error.
    pub fn run<E: Send>(
        &self,
        chunks: &[usize],
        samples: u64,
        sink: &(dyn Fn(usize, Records) -> Result<(), E> + Sync),
    ) -> Result<(), E> {
        chunks.par_iter().try_for_each(|&c| sink(c, self.chunk(c, samples)))
    }

    /// All records of a study of `samples` samples, in sample order (parallel over chunks).
    pub fn run_in_memory(&self, samples: u64) -> Records {
        let chunks: Vec<usize> = (0..self.chunk_count(samples)).collect();
        let parts: Vec<Records> = chunks.par_iter().map(|&c| self.chunk(c, samples)).collect();
        let mut all = Records { start: 0, width: self.layout.width(), values: Vec::new() };
        for p in &parts {
            all.extend(p);
        }
        all
    }
}
