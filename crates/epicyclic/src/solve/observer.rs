//! Observers: what a time integrator hands its output to. Solvers never do I/O; an in-memory
//! trajectory, a file writer or a progress bar is an [`Observer`] handed to the solver, so a sweep
//! of thousands of runs can stream rows without holding full histories.

/// One output sample.
#[derive(Debug, Clone, Copy)]
pub struct Sample<'a> {
    /// Time t [s].
    pub t_s: f64,
    /// Displacements q [m].
    pub q: &'a [f64],
    /// Velocities q̇ [m/s].
    pub v: &'a [f64],
    /// Dynamic mesh forces by their laws [N].
    pub mesh_forces_n: &'a [f64],
}

/// What the observer wants next.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Flow {
    /// Keep integrating.
    Continue,
    /// Stop the run now (the run returns [`StopReason::ObserverStopped`](super::StopReason)).
    Stop,
}

/// Receives every output sample of a run.
pub trait Observer {
    /// Called at each output time, in increasing order.
    fn observe(&mut self, sample: &Sample<'_>) -> Flow;
}

impl<O: Observer + ?Sized> Observer for &mut O {
    fn observe(&mut self, sample: &Sample<'_>) -> Flow {
        (**self).observe(sample)
    }
}

/// Both observers see every sample; the run stops when either asks.
impl<A: Observer, B: Observer> Observer for (A, B) {
    fn observe(&mut self, sample: &Sample<'_>) -> Flow {
        let a = self.0.observe(sample);
        let b = self.1.observe(sample);
        if a == Flow::Stop || b == Flow::Stop {
            Flow::Stop
        } else {
            Flow::Continue
        }
    }
}

/// Discards everything.
pub struct NullObserver;

impl Observer for NullObserver {
    fn observe(&mut self, _: &Sample<'_>) -> Flow {
        Flow::Continue
    }
}

/// In-memory trajectory of mesh forces (and optionally displacements) from `from_s` on.
#[derive(Debug, Clone, Default)]
pub struct Trajectory {
    /// First time kept [s].
    pub from_s: f64,
    /// Keep displacements too.
    pub keep_displacements: bool,
    /// Sample times [s].
    pub times_s: Vec<f64>,
    /// Mesh forces per sample [N].
    pub mesh_forces_n: Vec<Vec<f64>>,
    /// Displacements per sample [m] (empty unless kept).
    pub displacements: Vec<Vec<f64>>,
}

impl Trajectory {
    /// Keeps mesh forces of samples with t ≥ `from_s`.
    pub fn from_time(from_s: f64) -> Self {
        Self { from_s, ..Self::default() }
    }
}

impl Observer for Trajectory {
    fn observe(&mut self, s: &Sample<'_>) -> Flow {
        // a relative slack so that a sample meant to fall exactly on from_s is kept
        if s.t_s >= self.from_s - 1e-9 * self.from_s.abs().max(1e-3) {
            self.times_s.push(s.t_s);
            self.mesh_forces_n.push(s.mesh_forces_n.to_vec());
            if self.keep_displacements {
                self.displacements.push(s.q.to_vec());
            }
        }
        Flow::Continue
    }
}

/// Passes every `stride`-th sample to the inner observer.
pub struct Decimate<O> {
    /// Inner observer.
    pub inner: O,
    /// Keep one sample in `stride`.
    pub stride: usize,
    count: usize,
}

impl<O> Decimate<O> {
    /// Decimates by `stride` (≥ 1).
    pub fn new(inner: O, stride: usize) -> Self {
        Self { inner, stride: stride.max(1), count: 0 }
    }
}

impl<O: Observer> Observer for Decimate<O> {
    fn observe(&mut self, s: &Sample<'_>) -> Flow {
        let keep = self.count % self.stride == 0;
        self.count += 1;
        if keep {
            self.inner.observe(s)
        } else {
            Flow::Continue
        }
    }
}
