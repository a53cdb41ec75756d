//! Error sources and their distributions (MONTECARLO.md §1.5, §1.6): one random variable per
//! (body, error type), addressed by a stable source id `8·body code + type` (§5.1).
//!
//! The source list is open: a topology that adds bodies (a carrier, pin holes of a planetary
//! train) adds body codes and types here; the influence map handles any body the system has.

use super::rng::UniformPair;
use std::f64::consts::TAU;

/// Which MODEL.md error a source is (the `type` of the source id).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
pub enum SourceType {
    /// Manufacturing eccentricity E (rotating vector).
    Eccentricity,
    /// Bearing runout E_b (rotating vector).
    Runout,
    /// Installation error A (vector fixed in space).
    Installation,
    /// Base pitch e_p (signed constant).
    BasePitch,
    /// Profile ξ (signed constant).
    Profile,
    /// Compound-star timing, adds to e_p of the large star's mesh (signed constant).
    Timing,
    /// Direct offset e^add of one mesh (signed constant).
    DirectOffset,
    /// Radial pin-hole position error e_r of a planet's pin (outward, fixed in the carrier,
    /// signed constant; PLANETARY.md §6.2 item 1).
    PinRadial,
    /// Tangential pin-hole position error e_t of a planet's pin (CCW, fixed in the carrier,
    /// signed constant).
    PinTangential,
}

impl SourceType {
    /// All types in id order.
    pub const ALL: [SourceType; 9] = [
        Self::Eccentricity,
        Self::Runout,
        Self::Installation,
        Self::BasePitch,
        Self::Profile,
        Self::Timing,
        Self::DirectOffset,
        Self::PinRadial,
        Self::PinTangential,
    ];

    /// Type code in the source id, below 8 (7 is reserved). A pin-hole body (of a planetary
    /// train's carrier) carries only the pin types, which reuse the codes 0 and 1 of its own body.
    pub fn code(self) -> u32 {
        match self {
            Self::PinRadial => 0,
            Self::PinTangential => 1,
            other => other as u32,
        }
    }

    /// Short name used in override keys and column names.
    pub fn short(self) -> &'static str {
        ["E", "Eb", "A", "ep", "xi", "timing", "eadd", "er", "et"][self as usize]
    }

    /// Long name for reports.
    pub fn long(self) -> &'static str {
        [
            "eccentricity",
            "bearing runout",
            "installation",
            "base pitch",
            "profile",
            "timing",
            "direct offset",
            "pin radial",
            "pin tangential",
        ][self as usize]
    }

    /// True for the vector sources (E, E_b, A).
    pub fn is_vector(self) -> bool {
        matches!(self, Self::Eccentricity | Self::Runout | Self::Installation)
    }

    /// True for the vectors that turn with their body.
    pub fn rotates(self) -> bool {
        matches!(self, Self::Eccentricity | Self::Runout)
    }

    /// Parses a short name.
    pub fn parse(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|t| t.short() == s)
    }
}

/// Gear kind of a body.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
pub enum GearKind {
    /// Ring.
    Ring,
    /// Sun.
    Sun,
    /// Small star.
    SmallStar,
    /// Large star.
    LargeStar,
    /// Planet of a planetary (topology) train: any step of any planet.
    Planet,
    /// Carrier of a planetary train: its pin holes carry the pin position errors.
    Carrier,
}

impl GearKind {
    /// The gear kinds of the star train, in table order (the kinds of `mc-design`).
    pub const ALL: [GearKind; 4] = [Self::Ring, Self::Sun, Self::SmallStar, Self::LargeStar];

    /// File name of the kind (`ring`, `sun`, `small_star`, `large_star`, `planet`, `carrier`).
    pub fn name(self) -> &'static str {
        ["ring", "sun", "small_star", "large_star", "planet", "carrier"][self as usize]
    }
}

/// Where a source of a planetary (topology) model sits (PLANETARY.md §1.3).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
pub enum TopologyPart {
    /// Central member `member` (index in `Topology::members`).
    Member {
        /// Member index.
        member: usize,
    },
    /// Step `step` of the planets of set `set` (the planet is [`SourceBody::star`]).
    Planet {
        /// Planet-set index.
        set: usize,
        /// Step index within the set.
        step: usize,
    },
    /// The pin hole of a planet of set `set` in its carrier (the planet is [`SourceBody::star`]).
    Pin {
        /// Planet-set index.
        set: usize,
    },
}

/// A body of a topology model: its place and its body code in the source id (members in file
/// order, then per set and step the planets, then per set the pin holes: PLANETARY.md §1.3's
/// body order with the pins appended).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
pub struct TopologyBody {
    /// Where it is.
    pub part: TopologyPart,
    /// Body code of the source id.
    pub code: u32,
}

/// A body of the train as the error model sees it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, serde::Serialize)]
pub struct SourceBody {
    /// Gear kind.
    pub kind: GearKind,
    /// Star index (0-based) for stars, planet index for planets and pin holes.
    pub star: usize,
    /// The body of a planetary (topology) model; `None` for the star train.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub topology: Option<TopologyBody>,
}

impl SourceBody {
    /// A body of the star train.
    pub fn star(kind: GearKind, star: usize) -> Self {
        Self { kind, star, topology: None }
    }

    /// Body code of the source id: I → 0, S → 1, p1_i → 2 + 2(i−1), p2_i → 3 + 2(i−1); a
    /// topology body's own code.
    pub fn code(self) -> u32 {
        if let Some(t) = self.topology {
            return t.code;
        }
        match self.kind {
            GearKind::Ring => 0,
            GearKind::Sun => 1,
            GearKind::SmallStar | GearKind::Planet => 2 + 2 * self.star as u32,
            GearKind::LargeStar | GearKind::Carrier => 3 + 2 * self.star as u32,
        }
    }

    /// Label: `ring`, `sun`, `p1.2`, `p2.3` (stars from 1). A topology body's label comes from
    /// the model's names ([`Source::name`]).
    pub fn label(self) -> String {
        match self.kind {
            GearKind::Ring => "ring".into(),
            GearKind::Sun => "sun".into(),
            GearKind::SmallStar => format!("p1.{}", self.star + 1),
            GearKind::LargeStar => format!("p2.{}", self.star + 1),
            GearKind::Planet => format!("planet.{}", self.star + 1),
            GearKind::Carrier => format!("pin.{}", self.star + 1),
        }
    }
}

/// How a source's value is drawn from one uniform pair (§1.6). Every law is a scale family
/// r = R ρ (x = R ξ) with ρ, ξ independent of the bound R, and none uses rejection.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub enum Distribution {
    /// Vector uniform over the disc of radius R: r = R √u₁.
    UniformDisc,
    /// Isotropic normal, σ = R/k, truncated at R.
    Rayleigh {
        /// Truncation k.
        k: f64,
    },
    /// r = R u₁ (literature variant).
    UniformRadius,
    /// r = R (vector) or x = R (scalar).
    Fixed,
    /// ± coordinate tolerances in the star's local (e_r, e_t) frame: X = R_x(2u₁−1),
    /// Y = R_y(2u₂−1); R_x, R_y are fractions of the bound R.
    UniformBox {
        /// R_x / R.
        rx: f64,
        /// R_y / R.
        ry: f64,
        /// Star angle φ_i [rad] of the local frame.
        star_angle_rad: f64,
    },
    /// Scalar uniform on [−R, R].
    Uniform,
    /// Scalar normal, σ = R/k, truncated at ±R.
    Normal {
        /// Truncation k.
        k: f64,
    },
}

impl Distribution {
    /// Parses a name for a vector (`vector = true`) or scalar source.
    pub fn parse(name: &str, k: f64, vector: bool) -> Result<Self, String> {
        let d = match (name, vector) {
            ("uniform_disc", true) => Self::UniformDisc,
            ("rayleigh", true) => Self::Rayleigh { k },
            ("uniform_radius", true) => Self::UniformRadius,
            ("fixed", _) => Self::Fixed,
            ("uniform", false) => Self::Uniform,
            ("normal", false) => Self::Normal { k },
            _ => {
                let expected = if vector {
                    "uniform_disc, rayleigh, uniform_radius or fixed"
                } else {
                    "uniform, normal or fixed"
                };
                return Err(format!("\"{name}\" is not a {} law; expected {expected}", kind_word(vector)));
            }
        };
        if matches!(d, Self::Rayleigh { .. } | Self::Normal { .. }) && !(k.is_finite() && k > 0.0) {
            return Err(format!("truncation k = {k} must be positive"));
        }
        Ok(d)
    }

    /// E[r²]/R² (vector) or Var(x)/R² (scalar), for the exact linear variance shares (§3.4).
    pub fn second_moment_factor(self) -> f64 {
        match self {
            Self::UniformDisc => 0.5,
            Self::Rayleigh { k } => {
                let s2 = 1.0 / (k * k);
                let t = (-k * k / 2.0).exp();
                2.0 * s2 - t / (1.0 - t)
            }
            Self::UniformRadius | Self::Uniform => 1.0 / 3.0,
            Self::Fixed => 1.0,
            Self::UniformBox { rx, ry, .. } => (rx * rx + ry * ry) / 3.0,
            Self::Normal { k } => {
                // variance of a standard normal truncated to ±k, over k²
                let phi = (-k * k / 2.0).exp() / (TAU).sqrt();
                let mass = 1.0 - libm::erfc(k / std::f64::consts::SQRT_2);
                (1.0 - 2.0 * k * phi / mass) / (k * k)
            }
        }
    }

    /// The unit-bound value (R = 1) from one uniform pair: (X, Y) for vectors in the fixed frame,
    /// (x, 0) for scalars (`vector` tells a fixed vector, r = 1 at a uniform phase, from a fixed
    /// scalar, x = 1).
    pub fn unit_draw(self, u: UniformPair, vector: bool) -> (f64, f64) {
        let radial = |r: f64| {
            let (s, c) = super::trig::sin_cos_turns(u.u2);
            (r * c, r * s)
        };
        match self {
            Self::UniformDisc => radial(u.u1.sqrt()),
            Self::Rayleigh { k } => {
                let t = 1.0 - (-k * k / 2.0).exp();
                radial((-2.0 * (1.0 - u.u1 * t).ln()).sqrt() / k)
            }
            Self::UniformRadius => radial(u.u1),
            Self::Fixed if vector => radial(1.0),
            Self::Fixed => (1.0, 0.0),
            Self::UniformBox { rx, ry, star_angle_rad } => {
                let (x, y) = (rx * (2.0 * u.u1 - 1.0), ry * (2.0 * u.u2 - 1.0));
                let (s, c) = star_angle_rad.sin_cos();
                (x * c - y * s, x * s + y * c)
            }
            Self::Uniform => (2.0 * u.u1 - 1.0, 0.0),
            Self::Normal { k } => (truncated_normal(u.u1, k) / k, 0.0),
        }
    }

    /// Name as written in tolerance files.
    pub fn name(self) -> &'static str {
        match self {
            Self::UniformDisc => "uniform_disc",
            Self::Rayleigh { .. } => "rayleigh",
            Self::UniformRadius => "uniform_radius",
            Self::Fixed => "fixed",
            Self::UniformBox { .. } => "uniform_box",
            Self::Uniform => "uniform",
            Self::Normal { .. } => "normal",
        }
    }
}

fn kind_word(vector: bool) -> &'static str {
    if vector {
        "vector"
    } else {
        "scalar"
    }
}

/// Standard normal CDF Φ.
fn normal_cdf(x: f64) -> f64 {
    0.5 * libm::erfc(-x / std::f64::consts::SQRT_2)
}

/// x = Φ⁻¹(Φ(−k) + u(Φ(k) − Φ(−k))): a standard normal truncated to ±k from one uniform.
/// Φ⁻¹ by Halley iterations on libm's erfc from a logistic start (the same function as
/// Wichura's AS241 to round-off; a fixed iteration count keeps it deterministic).
fn truncated_normal(u: f64, k: f64) -> f64 {
    let (lo, hi) = (normal_cdf(-k), normal_cdf(k));
    let p = lo + u * (hi - lo);
    let mut x = (p / (1.0 - p)).ln() / 1.702;
    for _ in 0..8 {
        let e = normal_cdf(x) - p;
        let pdf = (-x * x / 2.0).exp() / TAU.sqrt();
        let step = e / pdf;
        x -= step / (1.0 + x * step / 2.0);
        x = x.clamp(-k, k);
    }
    x
}

/// One random error source with its bound and law.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Source {
    /// Stable id `8·body code + type`.
    pub id: u32,
    /// Id whose stream the draw is taken from (differs from `id` for correlated sources).
    pub draw_id: u32,
    /// Body.
    pub body: SourceBody,
    /// Error type.
    pub kind: SourceType,
    /// Amplitude bound R [m].
    pub bound_m: f64,
    /// Law.
    pub dist: Distribution,
    /// Where the bound comes from, e.g. `ISO 1328-1:2013 class 5: F_rT/2 = 12.5 um`.
    pub origin: String,
    /// `firm`, `modelling choice` or `check: …`.
    pub status: String,
    /// Body name of a topology model's source (`sun`, `p.2`, `pin.3`); empty for the star train,
    /// whose labels follow the gear kind.
    #[serde(skip_serializing_if = "String::is_empty")]
    pub name: String,
}

impl Source {
    /// Label `p1.2.E` (a topology model: `sun.E`, `p.2.E`, `pin.3.et`).
    pub fn label(&self) -> String {
        let body = if self.name.is_empty() { self.body.label() } else { self.name.clone() };
        format!("{body}.{}", self.kind.short())
    }

    /// Sensitivity group: (gear kind, type), all stars of a kind together.
    pub fn group(&self) -> (GearKind, SourceType) {
        (self.body.kind, self.kind)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The truncated normal inverts Φ: Φ(x) equals the target probability to 1e-15, and the
    /// median draw is 0 (symmetry).
    #[test]
    fn truncated_normal_inverts_the_cdf() {
        for &u in &[1e-9, 0.01, 0.3, 0.5, 0.77, 0.999_999] {
            let k = 3.0;
            let x = truncated_normal(u, k);
            let (lo, hi) = (normal_cdf(-k), normal_cdf(k));
            assert!((normal_cdf(x) - (lo + u * (hi - lo))).abs() < 1e-15, "u = {u}");
        }
        assert!(truncated_normal(0.5, 3.0).abs() < 1e-15);
    }

    /// Scale family: every unit draw lies within the unit bound (|v| ≤ 1, |x| ≤ 1).
    #[test]
    fn unit_draws_stay_within_the_bound() {
        let laws = [
            Distribution::UniformDisc,
            Distribution::Rayleigh { k: 3.0 },
            Distribution::UniformRadius,
            Distribution::Fixed,
            Distribution::Uniform,
            Distribution::Normal { k: 3.0 },
        ];
        for law in laws {
            for i in 0..200 {
                let u = super::super::rng::uniforms(7, i, 3, 0);
                let (x, y) =
                    law.unit_draw(u, !matches!(law, Distribution::Uniform | Distribution::Normal { .. }));
                assert!(x.hypot(y) <= 1.0 + 1e-15, "{law:?}");
            }
        }
    }
}
