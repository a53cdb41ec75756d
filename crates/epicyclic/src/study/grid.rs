//! Grid expansion: point index ↔ positions on the axes ↔ overrides ↔ [`TrainSpec`].

use super::axis::parse_toml_value;
use super::{Axis, RowLayout, StudyError, SweepMethod, SweepRow};
use crate::model::{Document, TrainSpec, ValidModel};

/// The Cartesian product of axes; the first axis varies slowest (see the [module docs](super)).
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    axes: Vec<Axis>,
    len: usize,
}

impl Grid {
    /// The grid of `axes`; no path may appear twice. No axes give a single point (the base model).
    pub fn new(axes: Vec<Axis>) -> Result<Self, StudyError> {
        for (k, a) in axes.iter().enumerate() {
            if axes[..k].iter().any(|b| b.path == a.path) {
                return Err(StudyError::DuplicatePath { path: a.path.clone() });
            }
        }
        let len = axes.iter().try_fold(1usize, |n, a| n.checked_mul(a.len())).ok_or(StudyError::TooLarge)?;
        Ok(Self { axes, len })
    }

    /// The axes, in order.
    pub fn axes(&self) -> &[Axis] {
        &self.axes
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when some axis has no values.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// Position of point `index` on every axis, or `None` beyond the grid.
    pub fn positions(&self, index: usize) -> Option<Vec<usize>> {
        if index >= self.len {
            return None;
        }
        let mut rest = index;
        let mut out = vec![0; self.axes.len()];
        for (k, a) in self.axes.iter().enumerate().rev() {
            out[k] = rest % a.len();
            rest /= a.len();
        }
        Some(out)
    }

    /// The `(path, value)` overrides of point `index`, in axis order, or `None` beyond the grid.
    pub fn point(&self, index: usize) -> Option<Vec<(&str, &str)>> {
        let positions = self.positions(index)?;
        Some(self.axes.iter().zip(positions).map(|(a, i)| (a.path.as_str(), a.values[i].as_str())).collect())
    }

    /// Every point in index order.
    pub fn points(&self) -> impl Iterator<Item = (usize, Vec<(&str, &str)>)> + '_ {
        (0..self.len).filter_map(move |i| self.point(i).map(|p| (i, p)))
    }
}

/// A parameter study: a base model, a grid of overrides and the method that solves every point.
#[derive(Debug, Clone, PartialEq)]
pub struct Sweep {
    base: Document,
    grid: Grid,
    method: SweepMethod,
}

impl Sweep {
    /// A study of `grid` around `base` (a star train or a topology model). Every value of every axis is applied alone to `base` first,
    /// so an unknown path or a value of the wrong type is an error here that names the path, not a
    /// failure of every point. The method is [`Sweep::default_method`] until changed with
    /// [`Sweep::with_method`].
    pub fn new(base: impl Into<Document>, grid: Grid) -> Result<Self, StudyError> {
        let base = base.into();
        let mut variants = vec![base.clone()];
        for a in grid.axes() {
            for v in &a.values {
                let spec =
                    base.with_override(&a.path, v).map_err(|source| integer_hint(&base, a, v, source))?;
                variants.push(spec);
            }
        }
        let method = default_method(&variants);
        Ok(Self { base, grid, method })
    }

    /// The same study solved with `method`.
    pub fn with_method(mut self, method: SweepMethod) -> Self {
        self.method = method;
        self
    }

    /// The method: `exact` when the base model and every single-axis variant of it that validates
    /// is linear time-invariant, `hht` otherwise, unless set with [`Sweep::with_method`].
    pub fn method(&self) -> SweepMethod {
        self.method
    }

    /// The base model (before the grid overrides).
    pub fn base(&self) -> &Document {
        &self.base
    }

    /// The grid.
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// Number of points.
    pub fn len(&self) -> usize {
        self.grid.len()
    }

    /// True when the grid has no points.
    pub fn is_empty(&self) -> bool {
        self.grid.is_empty()
    }

    /// The star-train spec of point `index` (see [`Sweep::document`]); an error for a study of a
    /// topology model.
    pub fn spec(&self, index: usize) -> Result<TrainSpec, StudyError> {
        match self.document(index)? {
            Document::Star(spec) => Ok(spec),
            Document::Topology(_) => Err(StudyError::NotStar),
        }
    }

    /// The model of point `index`: the base with the point's overrides applied in axis order.
    pub fn document(&self, index: usize) -> Result<Document, StudyError> {
        let point = self.point(index)?;
        point.into_iter().try_fold(self.base.clone(), |spec, (path, value)| {
            spec.with_override(path, value)
                .map_err(|source| StudyError::Override { path: path.to_string(), source })
        })
    }

    /// Solves point `index` (on the calling thread). A point that fails gives a row carrying the
    /// error message; only an index beyond the grid is an error.
    pub fn run_point(&self, index: usize) -> Result<SweepRow, StudyError> {
        let point = self.point(index)?;
        let values = point.iter().map(|(_, v)| v.to_string()).collect();
        let solved = match self.document(index) {
            Ok(doc) => super::point::assess_document(&doc, self.method).map_err(|e| e.to_string()),
            Err(e) => Err(e.to_string()),
        };
        let (result, warnings) = match solved {
            Ok((sharing, warnings)) => (Ok(sharing), warnings),
            Err(e) => (Err(e), Vec::new()),
        };
        Ok(SweepRow { index, values, method: self.method, result, warnings })
    }

    /// The table layout of this study's rows.
    pub fn layout(&self) -> RowLayout {
        match &self.base {
            Document::Star(_) => RowLayout::new(&self.grid, self.star_columns()),
            Document::Topology(_) => {
                let (groups, planets) = self.group_columns();
                RowLayout::with_stages(&self.grid, groups, planets)
            }
        }
    }

    /// Mesh groups and planets of a topology study: the most of either among the base model and
    /// its single-axis variants that validate (a `planet_set[0].count` axis widens the table).
    fn group_columns(&self) -> (usize, usize) {
        let variants = self.grid.axes().iter().flat_map(|a| a.values.iter().map(|v| (a.path.as_str(), v)));
        let docs = std::iter::once(Ok(self.base.clone()))
            .chain(variants.map(|(p, v)| self.base.with_override(p, v)));
        docs.filter_map(|d| match d.ok()?.validate().ok()? {
            ValidModel::Topology(t) => {
                let planets = t.planet_sets.iter().map(|s| s.angles_rad.len()).max().unwrap_or(0);
                let groups: usize =
                    t.planet_sets.iter().flat_map(|s| &s.steps).map(|st| st.meshes.len()).sum();
                Some((groups, planets))
            }
            ValidModel::Star(_) => None,
        })
        .fold((0, 0), |(g, p), (g1, p1)| (g.max(g1), p.max(p1)))
    }

    fn point(&self, index: usize) -> Result<Vec<(&str, &str)>, StudyError> {
        self.grid.point(index).ok_or(StudyError::IndexOutOfRange { index, len: self.len() })
    }

    /// The largest valid star count any point can have: the values of a `stars` axis, or the base.
    fn star_columns(&self) -> usize {
        let valid = |n: i64| (2..=64).contains(&n).then_some(n as usize);
        match self.grid.axes().iter().find(|a| a.path == "stars") {
            Some(axis) => axis
                .values
                .iter()
                .filter_map(|v| match parse_toml_value(v) {
                    Some(toml::Value::Integer(n)) => valid(n),
                    _ => None,
                })
                .max()
                .unwrap_or(0),
            None => valid(self.base.as_star().map_or(0, |s| i64::from(s.stars))).unwrap_or(0),
        }
    }
}

/// The error of a failed override; when a range gave a float to a field that takes integers,
/// says so.
fn integer_hint(base: &Document, axis: &Axis, value: &str, source: crate::model::ModelError) -> StudyError {
    let integral = value.parse::<f64>().ok().filter(|v| v.fract() == 0.0 && v.abs() < 1e15);
    let takes_integer =
        integral.is_some_and(|v| base.with_override(&axis.path, &format!("{}", v as i64)).is_ok());
    if matches!(axis.source, super::AxisSource::Linspace { .. }) && takes_integer {
        let path = &axis.path;
        let as_integers: Vec<String> = axis
            .values
            .iter()
            .map(|v| v.parse::<f64>().map_or_else(|_| v.clone(), |x| format!("{x}")))
            .collect();
        return StudyError::BadAxis {
            text: path.clone(),
            reason: format!(
                "START:STOP:COUNT gives floats but `{path}` takes integers; give a list: {path}={}",
                as_integers.join(",")
            ),
        };
    }
    StudyError::Override { path: axis.path.clone(), source }
}

/// `exact` when every variant that validates is linear time-invariant, else `hht`.
fn default_method(variants: &[Document]) -> SweepMethod {
    let lti = variants.iter().filter_map(|s| s.validate().ok()).all(|t| match &t {
        ValidModel::Star(t) => t.is_linear_time_invariant(),
        ValidModel::Topology(_) => t.assemble().is_ok_and(|s| s.is_linear_time_invariant()),
    });
    if lti {
        SweepMethod::Exact
    } else {
        SweepMethod::Hht
    }
}
