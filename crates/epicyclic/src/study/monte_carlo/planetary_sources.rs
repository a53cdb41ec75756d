//! Tolerance spec → error model for a planetary (topology) train (PLANETARY.md §6, MONTECARLO.md
//! §1 extended): the sources are each central gear's eccentricity, bearing runout, seat position,
//! base pitch and profile, each planet step's eccentricity, bearing runout, base pitch and
//! profile, and each planet's pin-hole position error in the carrier — as a vector in the zone
//! ⌀t, or as signed radial and tangential components (e_r, e_t of §6.2 item 1).
//!
//! Gear kinds: an external gear is a `sun`, an internal gear a `ring`, every planet step a
//! `planet`; the pin holes belong to the `carrier`. The star train's kinds (`small_star`,
//! `large_star`, `star_pin_um`…) and correlation groups are refused naming the field, as are the
//! planetary fields on a star train.

use super::sources::{Distribution, GearKind, Source, SourceBody, SourceType, TopologyBody, TopologyPart};
use super::spec::*;
use super::validate::{
    bearing_bound, bound, check_settings, check_um, explicit_entries, override_source, Bound,
};
use super::ErrorModel;
use crate::model::topology::MemberKind;
use crate::model::Topology;

/// The fields of a tolerance file that only a star train has, with their values present.
fn star_fields(t: &TolerancesSpec) -> Vec<&'static str> {
    let given = [
        ("tolerances.gears.small_star", t.gears.small_star.is_some()),
        ("tolerances.gears.large_star", t.gears.large_star.is_some()),
        ("tolerances.bearings.small_star", t.bearings.small_star.is_some()),
        ("tolerances.bearings.large_star", t.bearings.large_star.is_some()),
        ("tolerances.position.star_pin_um", t.position.star_pin_um.is_some()),
        ("tolerances.position.star_pin_box_um", t.position.star_pin_box_um.is_some()),
        ("tolerances.explicit.small_star", t.explicit.small_star.is_some()),
        ("tolerances.explicit.large_star", t.explicit.large_star.is_some()),
    ];
    given.iter().filter(|g| g.1).map(|g| g.0).collect()
}

/// The fields of a tolerance file that only a planetary train has, with their values present.
pub(super) fn planetary_fields(t: &TolerancesSpec) -> Vec<&'static str> {
    let given = [
        ("tolerances.gears.planet", t.gears.planet.is_some()),
        ("tolerances.bearings.planet", t.bearings.planet.is_some()),
        ("tolerances.position.planet_pin_um", t.position.planet_pin_um.is_some()),
        ("tolerances.position.planet_pin_radial_um", t.position.planet_pin_radial_um.is_some()),
        ("tolerances.position.planet_pin_tangential_um", t.position.planet_pin_tangential_um.is_some()),
        ("tolerances.explicit.planet", t.explicit.planet.is_some()),
    ];
    given.iter().filter(|g| g.1).map(|g| g.0).collect()
}

/// Refuses the planetary fields on a star train.
pub(super) fn refuse_planetary_fields(t: &TolerancesSpec) -> Result<(), ToleranceError> {
    match planetary_fields(t).first() {
        Some(f) => Err(ToleranceError::new(
            *f,
            "a planetary (topology) model's field; this model is a star train, whose gear kinds are \
             ring, sun, small_star and large_star (star pins: star_pin_um, star_pin_box_um)",
        )),
        None => Ok(()),
    }
}

fn refuse_star_fields(spec: &ToleranceSpec) -> Result<(), ToleranceError> {
    let t = &spec.tolerances;
    if let Some(f) = star_fields(t).first() {
        return Err(ToleranceError::new(
            *f,
            "a star-train field; this model is planetary (topology form), whose gear kinds are sun, \
             ring and planet (pin holes: planet_pin_um, planet_pin_radial_um, planet_pin_tangential_um)",
        ));
    }
    if spec.monte_carlo.correlation != Correlation::Independent {
        return Err(ToleranceError::new(
            "monte_carlo.correlation",
            format!(
                "\"{}\": the star train's correlation groups; a planetary model's planet steps share \
                 one pin already (its pin-hole error acts on every step); expected \"independent\"",
                correlation_name(spec.monte_carlo.correlation)
            ),
        ));
    }
    let classes = [("ring", t.gears.ring), ("sun", t.gears.sun), ("planet", t.gears.planet)];
    if let Some((kind, Some(c))) = classes.iter().find(|c| c.1.is_some()) {
        return Err(ToleranceError::new(
            format!("tolerances.gears.{kind}"),
            format!(
                "class {c}: ISO 1328 classes are not mapped for planetary models yet (the topology \
                 form carries no face width per gear); give [tolerances.explicit.{kind}] bounds in um, \
                 e.g. eccentricity_um = F_rT/2"
            ),
        ));
    }
    Ok(())
}

fn correlation_name(c: Correlation) -> &'static str {
    match c {
        Correlation::Independent => "independent",
        Correlation::StarAxis => "star_axis",
        Correlation::StarBearing => "star_bearing",
        Correlation::StarAxisAndBearing => "star_axis_and_bearing",
    }
}

/// One body of the topology that carries sources: its source body, name and source types.
struct Body {
    body: SourceBody,
    name: String,
    types: &'static [SourceType],
}

const GEAR_TYPES: &[SourceType] = &[
    SourceType::Eccentricity,
    SourceType::Runout,
    SourceType::Installation,
    SourceType::BasePitch,
    SourceType::Profile,
];
const PLANET_TYPES: &[SourceType] =
    &[SourceType::Eccentricity, SourceType::Runout, SourceType::BasePitch, SourceType::Profile];
const PIN_TYPES: &[SourceType] =
    &[SourceType::Installation, SourceType::PinRadial, SourceType::PinTangential];

/// The bodies in source-id order: central gears (members in file order; a carrier has no tooth
/// errors), then per set and step the planets, then per set the pin holes.
fn bodies(topo: &Topology) -> Vec<Body> {
    let mut out = Vec::new();
    let mut code = 0u32;
    let mut next = || {
        code += 1;
        code - 1
    };
    for (j, m) in topo.members.iter().enumerate() {
        let c = next();
        let kind = match m.kind {
            MemberKind::ExternalGear => GearKind::Sun,
            MemberKind::InternalGear => GearKind::Ring,
            MemberKind::Carrier => continue,
        };
        let topology = Some(TopologyBody { part: TopologyPart::Member { member: j }, code: c });
        out.push(Body {
            body: SourceBody { kind, star: 0, topology },
            name: m.name.clone(),
            types: GEAR_TYPES,
        });
    }
    let sets = topo.planet_sets.len();
    let prefix = |s: usize| if sets > 1 { format!("set{}.", s + 1) } else { String::new() };
    for (s, set) in topo.planet_sets.iter().enumerate() {
        for (k, st) in set.steps.iter().enumerate() {
            for i in 0..st.planets.len() {
                let topology =
                    Some(TopologyBody { part: TopologyPart::Planet { set: s, step: k }, code: next() });
                out.push(Body {
                    body: SourceBody { kind: GearKind::Planet, star: i, topology },
                    name: format!("{}{}.{}", prefix(s), st.name, i + 1),
                    types: PLANET_TYPES,
                });
            }
        }
    }
    for (s, set) in topo.planet_sets.iter().enumerate() {
        for i in 0..set.angles_rad.len() {
            let topology = Some(TopologyBody { part: TopologyPart::Pin { set: s }, code: next() });
            out.push(Body {
                body: SourceBody { kind: GearKind::Carrier, star: i, topology },
                name: format!("{}pin.{}", prefix(s), i + 1),
                types: PIN_TYPES,
            });
        }
    }
    out
}

/// Bounds per gear kind (ring, sun, planet, carrier pins) from bearings, positions and explicit
/// values (the later winning).
fn kind_bounds(t: &TolerancesSpec) -> Result<Vec<Vec<(SourceType, Bound)>>, ToleranceError> {
    let mut out = vec![Vec::new(); 6];
    let mut set = |kind: GearKind, ty: SourceType, b: Bound| {
        let list: &mut Vec<(SourceType, Bound)> = &mut out[kind as usize];
        list.retain(|(t, _)| *t != ty);
        list.push((ty, b));
    };
    let bearings = [
        (GearKind::Ring, &t.bearings.ring),
        (GearKind::Sun, &t.bearings.sun),
        (GearKind::Planet, &t.bearings.planet),
    ];
    for (kind, b) in bearings {
        if let Some(b) = b {
            set(kind, SourceType::Runout, bearing_bound(&format!("tolerances.bearings.{}", kind.name()), b)?);
        }
    }
    let p = &t.position;
    let zone = |field: &str, v: f64| -> Result<Bound, ToleranceError> {
        let v = check_um(&format!("tolerances.position.{field}"), v)?;
        Ok(bound(v / 2.0, format!("position zone diameter {v} um: t/2"), "firm"))
    };
    let seats = [
        (GearKind::Ring, SourceType::Installation, p.ring_seat_um, "ring_seat_um"),
        (GearKind::Sun, SourceType::Installation, p.sun_seat_um, "sun_seat_um"),
        (GearKind::Carrier, SourceType::Installation, p.planet_pin_um, "planet_pin_um"),
    ];
    for (kind, ty, v, field) in seats {
        if let Some(v) = v {
            set(kind, ty, zone(field, v)?);
        }
    }
    let pins = [
        (SourceType::PinRadial, p.planet_pin_radial_um, "planet_pin_radial_um", "radial"),
        (SourceType::PinTangential, p.planet_pin_tangential_um, "planet_pin_tangential_um", "tangential"),
    ];
    for (ty, v, field, what) in pins {
        if let Some(v) = v {
            let v = check_um(&format!("tolerances.position.{field}"), v)?;
            set(GearKind::Carrier, ty, bound(v, format!("pin hole ±{v} um {what}"), "firm"));
        }
    }
    let explicit = [
        (GearKind::Ring, &t.explicit.ring),
        (GearKind::Sun, &t.explicit.sun),
        (GearKind::Planet, &t.explicit.planet),
    ];
    for (kind, e) in explicit {
        let Some(e) = e else { continue };
        let allowed = |ty: SourceType| match ty {
            SourceType::Timing | SourceType::DirectOffset => false,
            SourceType::Installation => kind != GearKind::Planet,
            _ => true,
        };
        let rule = "a planetary model has no timing or extra_error_um; a planet's seat is its pin: \
                    tolerances.position.planet_pin_*";
        for (ty, b) in explicit_entries(kind, e, allowed, rule, None)? {
            set(kind, ty, b);
        }
    }
    Ok(out)
}

impl ToleranceSpec {
    /// Validates against a planetary (topology) model into an [`ErrorModel`]: sources per
    /// central gear, planet step and pin hole (see the module documentation).
    pub fn validate_topology(&self, topo: &Topology) -> Result<ErrorModel, ToleranceError> {
        let settings = check_settings(&self.monte_carlo)?;
        refuse_star_fields(self)?;
        let t = &self.tolerances;
        let d = &t.distributions;
        let vector = Distribution::parse(&d.vector, d.k, true)
            .map_err(|m| ToleranceError::new("tolerances.distributions.vector", m))?;
        let scalar = Distribution::parse(&d.scalar, d.k, false)
            .map_err(|m| ToleranceError::new("tolerances.distributions.scalar", m))?;
        let per_kind = kind_bounds(t)?;
        let bodies = bodies(topo);
        let mut sources = Vec::new();
        for b in &bodies {
            for (ty, bd) in &per_kind[b.body.kind as usize] {
                if b.types.contains(ty) {
                    sources.push(source(
                        b,
                        *ty,
                        bd.bound_m,
                        bd.dist.unwrap_or(if ty.is_vector() { vector } else { scalar }),
                        bd,
                    ));
                }
            }
        }
        apply_overrides(&mut sources, &bodies, &t.overrides, d.k)?;
        sources.retain(|s| s.bound_m > 0.0);
        sources.sort_by_key(|s| s.id);
        Ok(ErrorModel { sources, gear_tables: Vec::new(), settings })
    }
}

impl ToleranceSpec {
    /// [`validate`](Self::validate) or [`validate_topology`](Self::validate_topology) by the
    /// model's form.
    pub fn validate_model(&self, valid: &crate::model::ValidModel) -> Result<ErrorModel, ToleranceError> {
        match valid {
            crate::model::ValidModel::Star(train) => self.validate(train),
            crate::model::ValidModel::Topology(topo) => self.validate_topology(topo),
        }
    }
}

fn source(b: &Body, ty: SourceType, bound_m: f64, dist: Distribution, origin: &Bound) -> Source {
    let id = 8 * b.body.code() + ty.code();
    Source {
        id,
        draw_id: id,
        body: b.body,
        kind: ty,
        bound_m,
        dist,
        origin: origin.origin.clone(),
        status: origin.status.clone(),
        name: b.name.clone(),
    }
}

/// Which bodies an override key's BODY names: a kind (`ring`, `sun`, `planet`, `pin`: every body
/// of it) or one body's name (`p.2`, `pin.3`, a member's name).
fn override_bodies<'a>(key: &str, bodies: &'a [Body]) -> Result<(Vec<&'a Body>, SourceType), String> {
    let (body, ty) = key.rsplit_once('.').ok_or_else(|| "expected BODY.TYPE, e.g. \"p.2.E\"".to_string())?;
    let ty = SourceType::parse(ty).ok_or_else(|| {
        format!("unknown error type \"{ty}\"; expected E, Eb, A, ep, xi (gears) or A, er, et (pins)")
    })?;
    let kind = match body {
        "ring" => Some(GearKind::Ring),
        "sun" => Some(GearKind::Sun),
        "planet" => Some(GearKind::Planet),
        "pin" => Some(GearKind::Carrier),
        _ => None,
    };
    let named: Vec<&Body> = bodies.iter().filter(|b| b.name == body).collect();
    let chosen: Vec<&Body> = match kind {
        _ if !named.is_empty() => named,
        Some(k) => bodies.iter().filter(|b| b.body.kind == k).collect(),
        None => {
            let known: Vec<&str> = bodies.iter().map(|b| b.name.as_str()).collect();
            return Err(format!(
                "unknown body \"{body}\"; expected ring, sun, planet, pin or one of {}",
                known.join(", ")
            ));
        }
    };
    if let Some(b) = chosen.iter().find(|b| !b.types.contains(&ty)) {
        let types: Vec<&str> = b.types.iter().map(|t| t.short()).collect();
        return Err(format!(
            "{} has no source \"{}\"; its sources are {}",
            b.name,
            ty.short(),
            types.join(", ")
        ));
    }
    Ok((chosen, ty))
}

fn apply_overrides(
    sources: &mut Vec<Source>,
    bodies: &[Body],
    overrides: &std::collections::BTreeMap<String, OverrideSpec>,
    default_k: f64,
) -> Result<(), ToleranceError> {
    for (key, o) in overrides {
        let field = format!("tolerances.overrides.\"{key}\"");
        let (chosen, ty) = override_bodies(key, bodies).map_err(|m| ToleranceError::new(&field, m))?;
        for b in chosen {
            let id = 8 * b.body.code() + ty.code();
            let pos = match sources.iter().position(|x| x.id == id) {
                Some(p) => p,
                None => {
                    let law = if ty.is_vector() { Distribution::UniformDisc } else { Distribution::Uniform };
                    let none =
                        Bound { bound_m: 0.0, origin: String::new(), status: "explicit".into(), dist: None };
                    sources.push(source(b, ty, 0.0, law, &none));
                    sources.len() - 1
                }
            };
            override_source(&mut sources[pos], o, &field, default_k)?;
        }
    }
    Ok(())
}
