//! Tolerance spec → error model: ISO values, bounds in SI (M2), laws (M4), correlation groups.

use super::iso::{self, FlankTolerances, GearSize, Iso492Class};
use super::sources::{Distribution, GearKind, Source, SourceBody, SourceType};
use super::spec::*;
use crate::gear::Flank;
use crate::model::{BodyModel, GearTrain};

pub(super) const UM: f64 = 1e-6;

/// The validated error model: every source with its SI bound and law, and the run settings.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ErrorModel {
    /// Sources in id order (zero bounds dropped).
    pub sources: Vec<Source>,
    /// Flank tolerances per gear kind that a class was given for (reported with their status).
    pub gear_tables: Vec<(GearKind, FlankTolerances)>,
    /// Validated settings.
    pub settings: Settings,
}

/// Validated `[monte_carlo]` settings.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Settings {
    /// Samples.
    pub samples: u64,
    /// Seed.
    pub seed: u64,
    /// Quantile probabilities.
    pub quantiles: Vec<f64>,
    /// Exceedance threshold.
    pub threshold: f64,
    /// Confidence γ.
    pub confidence: f64,
    /// Correlation groups.
    pub correlation: Correlation,
    /// Chunk size B.
    pub chunk_size: usize,
}

pub(super) fn check_settings(s: &SettingsSpec) -> Result<Settings, ToleranceError> {
    let err = |f: &str, m: String| ToleranceError::new(format!("monte_carlo.{f}"), m);
    if s.samples == 0 {
        return Err(err("samples", "0 samples; expected at least 1".into()));
    }
    for (i, &p) in s.quantiles.iter().enumerate() {
        if !(p > 0.0 && p < 1.0) {
            return Err(err(&format!("quantiles[{i}]"), format!("{p} is not a probability in (0, 1)")));
        }
    }
    if !(s.confidence > 0.0 && s.confidence < 1.0) {
        return Err(err("confidence", format!("{} is not in (0, 1)", s.confidence)));
    }
    if !(s.threshold.is_finite()) {
        return Err(err("threshold", format!("{} is not a finite LSC", s.threshold)));
    }
    if s.chunk_size == 0 || s.chunk_size > 1 << 20 {
        return Err(err("chunk_size", format!("{} samples per chunk; expected 1 to 1048576", s.chunk_size)));
    }
    Ok(Settings {
        samples: s.samples,
        seed: s.seed,
        quantiles: s.quantiles.clone(),
        threshold: s.threshold,
        confidence: s.confidence,
        correlation: s.correlation,
        chunk_size: s.chunk_size,
    })
}

/// A bound R with where it came from.
#[derive(Debug, Clone)]
pub(crate) struct Bound {
    pub(crate) bound_m: f64,
    pub(crate) origin: String,
    pub(crate) status: String,
    pub(crate) dist: Option<Distribution>,
}

pub(super) fn bound(um: f64, origin: String, status: &str) -> Bound {
    Bound { bound_m: um * UM, origin, status: status.to_string(), dist: None }
}

pub(super) fn check_um(field: &str, v: f64) -> Result<f64, ToleranceError> {
    if (0.0..10_000.0).contains(&v) {
        Ok(v)
    } else {
        Err(ToleranceError::new(field, format!("{v} um; expected a bound from 0 to 10000 um")))
    }
}

/// Model of one gear kind (the first star stands for all). The planetary kinds, which a star
/// train has not, stand for its stars (validation of a star train never gives them).
fn model_of(train: &GearTrain, kind: GearKind) -> &BodyModel {
    match kind {
        GearKind::Ring => &train.ring,
        GearKind::Sun => &train.sun,
        GearKind::SmallStar | GearKind::Planet => &train.small_stars[0],
        GearKind::LargeStar | GearKind::Carrier => &train.large_stars[0],
    }
}

/// Stage index of a kind's mesh: ring and small star mesh in stage 1, large star and sun in 2.
fn stage_of(kind: GearKind) -> usize {
    match kind {
        GearKind::Ring | GearKind::SmallStar | GearKind::Planet => 0,
        GearKind::LargeStar | GearKind::Sun | GearKind::Carrier => 1,
    }
}

/// ISO size of one gear kind (mm, deg).
pub fn gear_size(train: &GearTrain, kind: GearKind) -> GearSize {
    let gear = &model_of(train, kind).gear;
    GearSize {
        diameter_mm: 2.0 * gear.pitch_radius_m() * 1e3,
        module_mm: gear.form.normal_module_m * 1e3,
        face_width_mm: train.stages[stage_of(kind)].mesh.face_width_m * 1e3,
        teeth: gear.teeth,
        helix_deg: gear.form.helix_angle_rad.to_degrees(),
    }
}

/// Transverse drive-flank pressure angle α_t of a kind's stage [rad].
fn alpha_t(train: &GearTrain, kind: GearKind) -> f64 {
    model_of(train, kind).gear.form.transverse_pressure_angle_rad(Flank::Drive)
}

/// Flank tolerances of a kind at class/grade `class` of `standard`.
pub fn flank_tolerances(
    train: &GearTrain,
    kind: GearKind,
    standard: GearStandard,
    class: u8,
) -> Result<FlankTolerances, ToleranceError> {
    let size = gear_size(train, kind);
    let table = match standard {
        GearStandard::Iso2013 => iso::iso1328_2013(size, class),
        GearStandard::Iso1995 => iso::iso1328_1995(size, class),
    };
    table.map_err(|e| {
        ToleranceError::new(format!("tolerances.gears.{}", kind.name()), format!("{class}: {}", e.0))
    })
}

/// Bounds (E, e_p, ξ) of a gear kind from its flank tolerances (M2), in µm with origins.
pub(crate) fn gear_bounds(
    train: &GearTrain,
    kind: GearKind,
    t: &FlankTolerances,
) -> [(SourceType, Bound); 3] {
    let cos_a = alpha_t(train, kind).cos();
    let ed = &t.edition;
    let (fr, fp, fh) = (&t.runout, &t.single_pitch, &t.profile_slope);
    [
        (
            SourceType::Eccentricity,
            bound(
                fr.rounded_um / 2.0,
                format!("{ed}: {}/2 = {:.2} um", fr.symbol, fr.rounded_um / 2.0),
                fr.status,
            ),
        ),
        (
            SourceType::BasePitch,
            bound(
                fp.rounded_um * cos_a,
                format!("{ed}: {} cos(alpha_t) = {:.3} um", fp.symbol, fp.rounded_um * cos_a),
                "modelling choice (f_pb = f_pt cos alpha_t)",
            ),
        ),
        (
            SourceType::Profile,
            bound(
                fh.rounded_um / 2.0,
                format!("{ed}: {}/2 = {:.2} um", fh.symbol, fh.rounded_um / 2.0),
                "modelling choice (mean offset of the slope deviation)",
            ),
        ),
    ]
}

pub(super) fn bearing_bound(field: &str, b: &BearingSpec) -> Result<Bound, ToleranceError> {
    match (b.runout_um, b.iso492_class) {
        (Some(k), None) => {
            if b.bore_mm.is_some() || b.rotating_ring.is_some() {
                return Err(ToleranceError::new(
                    field,
                    "bore_mm and rotating_ring go with iso492_class, not runout_um",
                ));
            }
            let k = check_um(&format!("{field}.runout_um"), k)?;
            Ok(bound(k / 2.0, format!("runout K = {k} um TIR: K/2"), "firm"))
        }
        (None, Some(class)) => {
            let bore = b.bore_mm.ok_or_else(|| {
                ToleranceError::new(format!("{field}.bore_mm"), "missing; iso492_class needs the bore")
            })?;
            if b.rotating_ring == Some(RotatingRing::Outer) {
                return Err(ToleranceError::new(
                    format!("{field}.rotating_ring"),
                    "\"outer\" needs K_ea, whose ISO 492 tables are not carried yet; give runout_um",
                ));
            }
            let k = iso::iso492_kia_um(class, bore)
                .map_err(|e| ToleranceError::new(format!("{field}.iso492_class"), e.0))?;
            let name = match class {
                Iso492Class::Normal => "Normal",
                Iso492Class::P6 => "P6",
                Iso492Class::P5 => "P5",
                Iso492Class::P4 => "P4",
                Iso492Class::P2 => "P2",
            };
            Ok(bound(
                k / 2.0,
                format!("ISO 492 {name}, bore {bore} mm: K_ia = {k} um, K/2"),
                "check: K_ia table from bearing makers' reproductions of ISO 492",
            ))
        }
        (Some(_), Some(_)) => Err(ToleranceError::new(field, "give runout_um or iso492_class, not both")),
        (None, None) => Err(ToleranceError::new(field, "empty; give runout_um or iso492_class")),
    }
}

impl ToleranceSpec {
    /// Validates against `train` into an [`ErrorModel`].
    pub fn validate(&self, train: &GearTrain) -> Result<ErrorModel, ToleranceError> {
        let settings = check_settings(&self.monte_carlo)?;
        super::planetary_sources::refuse_planetary_fields(&self.tolerances)?;
        let t = &self.tolerances;
        let defaults = &t.distributions;
        let vector = Distribution::parse(&defaults.vector, defaults.k, true)
            .map_err(|m| ToleranceError::new("tolerances.distributions.vector", m))?;
        let scalar = Distribution::parse(&defaults.scalar, defaults.k, false)
            .map_err(|m| ToleranceError::new("tolerances.distributions.scalar", m))?;
        let (kind_bounds, gear_tables) = kind_bounds(self, train)?;
        let n = train.star_count();
        let mut sources = Vec::new();
        for body in bodies(n) {
            for (kind, b) in &kind_bounds[body.kind as usize] {
                let default = if kind.is_vector() { vector } else { scalar };
                let mut dist = b.dist.unwrap_or(default);
                if let Distribution::UniformBox { rx, ry, .. } = dist {
                    dist =
                        Distribution::UniformBox { rx, ry, star_angle_rad: train.star_angles_rad[body.star] };
                }
                let id = 8 * body.code() + kind.code();
                sources.push(Source {
                    id,
                    draw_id: id,
                    body,
                    kind: *kind,
                    bound_m: b.bound_m,
                    dist,
                    origin: b.origin.clone(),
                    status: b.status.clone(),
                    name: String::new(),
                });
            }
        }
        apply_overrides(&mut sources, &t.overrides, n, defaults.k)?;
        apply_correlation(&mut sources, settings.correlation);
        sources.retain(|s| s.bound_m > 0.0);
        sources.sort_by_key(|s| s.id);
        Ok(ErrorModel { sources, gear_tables, settings })
    }
}

fn bodies(n: usize) -> Vec<SourceBody> {
    let mut v = vec![SourceBody::star(GearKind::Ring, 0), SourceBody::star(GearKind::Sun, 0)];
    for i in 0..n {
        v.push(SourceBody::star(GearKind::SmallStar, i));
        v.push(SourceBody::star(GearKind::LargeStar, i));
    }
    v
}

type KindBounds = Vec<Vec<(SourceType, Bound)>>;

/// Bounds per gear kind from classes, bearings, positions and explicit values (in that order of
/// precedence, the later winning).
fn kind_bounds(
    spec: &ToleranceSpec,
    train: &GearTrain,
) -> Result<(KindBounds, Vec<(GearKind, FlankTolerances)>), ToleranceError> {
    let t = &spec.tolerances;
    let mut out: KindBounds = vec![Vec::new(); 4];
    let set = |out: &mut KindBounds, kind: GearKind, ty: SourceType, b: Bound| {
        let list = &mut out[kind as usize];
        list.retain(|(t, _)| *t != ty);
        list.push((ty, b));
    };
    let classes = [t.gears.ring, t.gears.sun, t.gears.small_star, t.gears.large_star];
    let mut tables = Vec::new();
    for (kind, class) in GearKind::ALL.into_iter().zip(classes) {
        if let Some(class) = class {
            let table = flank_tolerances(train, kind, t.gears.standard, class)?;
            for (ty, b) in gear_bounds(train, kind, &table) {
                set(&mut out, kind, ty, b);
            }
            tables.push((kind, table));
        }
    }
    let bearings = [&t.bearings.ring, &t.bearings.sun, &t.bearings.small_star, &t.bearings.large_star];
    for (kind, b) in GearKind::ALL.into_iter().zip(bearings) {
        if let Some(b) = b {
            let b = bearing_bound(&format!("tolerances.bearings.{}", kind.name()), b)?;
            set(&mut out, kind, SourceType::Runout, b);
        }
    }
    for (kind, b) in position_bounds(&t.position)? {
        set(&mut out, kind, SourceType::Installation, b);
    }
    let explicit = [&t.explicit.ring, &t.explicit.sun, &t.explicit.small_star, &t.explicit.large_star];
    for (kind, e) in GearKind::ALL.into_iter().zip(explicit) {
        if let Some(e) = e {
            for (ty, b) in explicit_bounds(train, kind, e)? {
                set(&mut out, kind, ty, b);
            }
        }
    }
    Ok((out, tables))
}

fn position_bounds(p: &PositionSpec) -> Result<Vec<(GearKind, Bound)>, ToleranceError> {
    let mut v = Vec::new();
    let zone = |field: &str, t: f64| -> Result<Bound, ToleranceError> {
        let t = check_um(&format!("tolerances.position.{field}"), t)?;
        Ok(bound(t / 2.0, format!("position zone diameter {t} um: t/2"), "firm"))
    };
    if let Some(t) = p.ring_seat_um {
        v.push((GearKind::Ring, zone("ring_seat_um", t)?));
    }
    if let Some(t) = p.sun_seat_um {
        v.push((GearKind::Sun, zone("sun_seat_um", t)?));
    }
    match (p.star_pin_um, p.star_pin_box_um) {
        (Some(_), Some(_)) => {
            return Err(ToleranceError::new(
                "tolerances.position.star_pin_box_um",
                "give star_pin_um or star_pin_box_um, not both",
            ))
        }
        (Some(t), None) => {
            let b = zone("star_pin_um", t)?;
            v.push((GearKind::SmallStar, b.clone()));
            v.push((GearKind::LargeStar, b));
        }
        (None, Some([tr, tt])) => {
            let tr = check_um("tolerances.position.star_pin_box_um[0]", tr)?;
            let tt = check_um("tolerances.position.star_pin_box_um[1]", tt)?;
            let r = tr.hypot(tt);
            if r > 0.0 {
                let mut b =
                    bound(r, format!("star pin ±{tr} um radial, ±{tt} um tangential (uniform_box)"), "firm");
                b.dist = Some(Distribution::UniformBox { rx: tr / r, ry: tt / r, star_angle_rad: 0.0 });
                v.push((GearKind::SmallStar, b.clone()));
                v.push((GearKind::LargeStar, b));
            }
        }
        (None, None) => {}
    }
    Ok(v)
}

fn explicit_bounds(
    train: &GearTrain,
    kind: GearKind,
    e: &ExplicitBodySpec,
) -> Result<Vec<(SourceType, Bound)>, ToleranceError> {
    let star = matches!(kind, GearKind::SmallStar | GearKind::LargeStar);
    let allowed = |ty: SourceType| match ty {
        SourceType::Timing => kind == GearKind::LargeStar,
        SourceType::DirectOffset => star,
        _ => true,
    };
    let timing_cos = (kind == GearKind::LargeStar).then(|| alpha_t(train, GearKind::LargeStar).cos());
    explicit_entries(kind, e, allowed, "timing: large_star; extra_error_um: stars", timing_cos)
}

/// The explicit bounds of one body kind: each given field whose type `allowed` admits (a field
/// it refuses is an error naming the field with `rule`), the timing arc projected with
/// `timing_cos` = cos α_t2.
pub(super) fn explicit_entries(
    kind: GearKind,
    e: &ExplicitBodySpec,
    allowed: impl Fn(SourceType) -> bool,
    rule: &str,
    timing_cos: Option<f64>,
) -> Result<Vec<(SourceType, Bound)>, ToleranceError> {
    let entries = [
        (SourceType::Eccentricity, e.eccentricity_um, "eccentricity_um"),
        (SourceType::Runout, e.runout_um, "runout_um"),
        (SourceType::Installation, e.installation_um, "installation_um"),
        (SourceType::BasePitch, e.base_pitch_um, "base_pitch_um"),
        (SourceType::Profile, e.profile_um, "profile_um"),
        (SourceType::Timing, e.timing_um, "timing_um"),
        (SourceType::DirectOffset, e.extra_error_um, "extra_error_um"),
    ];
    let mut v = Vec::new();
    for (ty, value, name) in entries {
        let Some(value) = value else { continue };
        let field = format!("tolerances.explicit.{}.{name}", kind.name());
        if !allowed(ty) {
            return Err(ToleranceError::new(field, format!("not a source of this body kind ({rule})")));
        }
        let um = check_um(&field, value)?;
        let (um, origin) = match (ty, timing_cos) {
            (SourceType::Timing, Some(c)) => {
                (um * c, format!("explicit timing arc {value} um: T_t cos(alpha_t2) = {:.3} um", um * c))
            }
            _ => (um, format!("explicit {um} um")),
        };
        v.push((ty, bound(um, origin, "explicit")));
    }
    Ok(v)
}

/// Parses an override key `BODY.TYPE` into the matching sources' predicate.
/// (gear kind, star if one star is meant) and error type of an override key.
type OverrideTarget = (Option<(GearKind, Option<usize>)>, SourceType);

fn override_targets(key: &str, n: usize) -> Result<OverrideTarget, String> {
    let (body, ty) = key.rsplit_once('.').ok_or_else(|| "expected BODY.TYPE, e.g. \"p1.2.E\"".to_string())?;
    let ty = SourceType::parse(ty)
        .filter(|t| !matches!(t, SourceType::PinRadial | SourceType::PinTangential))
        .ok_or_else(|| format!("unknown error type \"{ty}\"; expected E, Eb, A, ep, xi, timing or eadd"))?;
    let kind = match body {
        "ring" => (GearKind::Ring, None),
        "sun" => (GearKind::Sun, None),
        "small_star" => (GearKind::SmallStar, None),
        "large_star" => (GearKind::LargeStar, None),
        _ => {
            let (k, i) = body.split_once('.').ok_or_else(|| format!("unknown body \"{body}\""))?;
            let kind = match k {
                "p1" => GearKind::SmallStar,
                "p2" => GearKind::LargeStar,
                _ => {
                    return Err(format!(
                        "unknown body \"{body}\"; expected ring, sun, small_star, large_star, p1.I or p2.I"
                    ))
                }
            };
            let i: usize = i.parse().map_err(|_| format!("star \"{i}\" is not a number"))?;
            if i == 0 || i > n {
                return Err(format!("star {i} does not exist; the model has stars 1 to {n}"));
            }
            (kind, Some(i - 1))
        }
    };
    Ok((Some(kind), ty))
}

fn apply_overrides(
    sources: &mut Vec<Source>,
    overrides: &std::collections::BTreeMap<String, OverrideSpec>,
    n: usize,
    default_k: f64,
) -> Result<(), ToleranceError> {
    for (key, o) in overrides {
        let field = format!("tolerances.overrides.\"{key}\"");
        let (target, ty) = override_targets(key, n).map_err(|m| ToleranceError::new(&field, m))?;
        let Some((kind, star)) = target else { continue };
        let stars: Vec<usize> = match (kind, star) {
            (GearKind::Ring | GearKind::Sun, _) => vec![0],
            (_, Some(i)) => vec![i],
            (_, None) => (0..n).collect(),
        };
        for s in stars {
            let body = SourceBody::star(kind, s);
            let id = 8 * body.code() + ty.code();
            let pos = match sources.iter().position(|x| x.id == id) {
                Some(p) => p,
                None => {
                    sources.push(Source {
                        id,
                        draw_id: id,
                        body,
                        kind: ty,
                        bound_m: 0.0,
                        dist: if ty.is_vector() { Distribution::UniformDisc } else { Distribution::Uniform },
                        origin: String::new(),
                        status: "explicit".into(),
                        name: String::new(),
                    });
                    sources.len() - 1
                }
            };
            override_source(&mut sources[pos], o, &field, default_k)?;
        }
    }
    Ok(())
}

/// Applies one override entry (`tolerances.overrides."KEY"` = `field`) to its source: an explicit
/// bound in µm and/or a distribution (shape parameter `k`, else `default_k`).
pub(super) fn override_source(
    src: &mut Source,
    o: &OverrideSpec,
    field: &str,
    default_k: f64,
) -> Result<(), ToleranceError> {
    if let Some(b) = o.bound_um {
        let um = check_um(&format!("{field}.bound_um"), b)?;
        src.bound_m = um * UM;
        src.origin = format!("override {um} um");
        src.status = "explicit".into();
    }
    if let Some(d) = &o.dist {
        src.dist = Distribution::parse(d, o.k.unwrap_or(default_k), src.kind.is_vector())
            .map_err(|m| ToleranceError::new(format!("{field}.dist"), m))?;
    }
    Ok(())
}

/// Correlation groups: the large star's source draws from the small star's stream (§1.6).
fn apply_correlation(sources: &mut [Source], c: Correlation) {
    let types: &[SourceType] = match c {
        Correlation::Independent => &[],
        Correlation::StarAxis => &[SourceType::Installation],
        Correlation::StarBearing => &[SourceType::Runout],
        Correlation::StarAxisAndBearing => &[SourceType::Installation, SourceType::Runout],
    };
    for s in sources.iter_mut() {
        if s.body.kind == GearKind::LargeStar && types.contains(&s.kind) {
            let partner = SourceBody::star(GearKind::SmallStar, s.body.star);
            s.draw_id = 8 * partner.code() + s.kind.code();
        }
    }
}
