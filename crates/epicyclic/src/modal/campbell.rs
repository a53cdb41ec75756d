//! The Campbell diagram of a general epicyclic train (PLANETARY.md §8.2, §13.9): the train modes
//! ([`train_modes`]) at a list of reference speeds, and the excitation lines of §6.3 (once per
//! revolution of each body relative to the carrier, the housing at −Ω_c) and §9.4 (mesh harmonics
//! l ω_m, ω_m = z_h |Ω_h − Ω_c|, each with the mode class it excites). Lines of equal order are
//! one line that names every source: the sun and ring meshes of a simple planet share their mesh
//! frequency (z_s |Ω_s − Ω_c| = z_r |Ω_r − Ω_c|), and in the `demo-30-30-90` train the carrier's
//! and the held ring's once-per-revolution lines coincide too.
//!
//! The computation only; `epicyclic modes --campbell` writes the CSV and draws the plot, the
//! Python package's `epicyclic.campbell` returns the same numbers as arrays.

use super::{mesh_harmonic_selection, train_modes, GroupSelection, ModalError, REPORTED_MESH_HARMONICS};
use crate::assembly::assemble_topology;
use crate::gear::phasing::ExcitedClass;
use crate::model::topology::{MemberKind, RoleKind};
use crate::model::Topology;

/// Relative tolerance within which two excitation orders are one line.
const SAME_ORDER: f64 = 1e-12;

/// One excitation line: frequency = `order` × reference speed (in the same unit, e.g. Hz per
/// rev/s).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CampbellLine {
    /// Legend name: `carrier 1×`, `mesh sun 2× (rotational)`; merged lines join their sources
    /// (`mesh sun, ring 2× (rotational)`, `carrier 1× = ring 1×`).
    pub name: String,
    /// Excitation frequency per unit reference speed [-].
    pub order: f64,
    /// Mesh harmonic l of a mesh line (1..=5); 0 for a once-per-revolution line of a body.
    pub harmonic: u32,
    /// The mode class a mesh harmonic excites (§9.4); `None` for body lines, for lumped groups
    /// and for merged mesh lines whose classes differ.
    pub class: Option<ExcitedClass>,
}

/// The modes of a train against its reference speed, with the excitation lines.
#[derive(Debug, Clone, PartialEq)]
pub struct CampbellDiagram {
    /// Reference speed of each point [rad/s]: the input member's, or the carrier's in a train
    /// without an input member.
    pub speeds_rad_per_s: Vec<f64>,
    /// Carrier speed of each point [rad/s].
    pub carrier_speeds_rad_per_s: Vec<f64>,
    /// Natural frequencies [Hz], one row per point, one column per mode in [`train_modes`]'s
    /// order (rigid-body modes first, at 0 Hz).
    pub frequencies_hz: Vec<Vec<f64>>,
    /// Excitation lines, coincident ones merged, in the order of §6.3 then the mesh harmonics.
    pub lines: Vec<CampbellLine>,
    /// True when the reference speed is the input member's (false: the carrier's).
    pub reference_is_input: bool,
}

/// A failure of the modal analysis at one point of the diagram.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("modes at a reference speed of {speed_rad_per_s} rad/s: {source}")]
pub struct CampbellError {
    /// Reference speed of the point [rad/s].
    pub speed_rad_per_s: f64,
    /// What failed.
    pub source: ModalError,
}

/// `count` equally spaced values from `min` to `max`, both included: min + (max − min) i/(count − 1)
/// (the CLI's `--campbell MIN:MAX:COUNT` and Python's `rpm_range`, in whatever unit they are given).
pub fn speed_grid(min: f64, max: f64, count: usize) -> Vec<f64> {
    if count < 2 {
        return vec![min; count];
    }
    (0..count).map(|i| min + (max - min) * i as f64 / (count - 1) as f64).collect()
}

/// The Campbell diagram of `topology` at each reference speed of `speeds_rad_per_s`.
pub fn campbell(topology: &Topology, speeds_rad_per_s: &[f64]) -> Result<CampbellDiagram, CampbellError> {
    let mut frequencies_hz = Vec::with_capacity(speeds_rad_per_s.len());
    let mut carrier = Vec::with_capacity(speeds_rad_per_s.len());
    for &w in speeds_rad_per_s {
        let t = topology.at_speed(w);
        let m = train_modes(&assemble_topology(&t))
            .map_err(|source| CampbellError { speed_rad_per_s: w, source })?;
        frequencies_hz.push(m.modes.iter().map(|x| x.frequency_hz()).collect());
        carrier.push(t.planet_sets.first().map_or(0.0, |_| t.carrier_speed_rad_per_s(0)));
    }
    let selection = mesh_harmonic_selection(&assemble_topology(topology), REPORTED_MESH_HARMONICS);
    Ok(CampbellDiagram {
        speeds_rad_per_s: speeds_rad_per_s.to_vec(),
        carrier_speeds_rad_per_s: carrier,
        frequencies_hz,
        lines: excitation_lines(topology, &selection),
        reference_is_input: topology.members.iter().any(|m| m.role == RoleKind::Input),
    })
}

/// A line before merging: its source (`carrier`, `sun`, `mesh sun`, `planet`).
struct Raw {
    source: String,
    order: f64,
    harmonic: u32,
    class: Option<ExcitedClass>,
}

/// §6.3 and §9.4 lines per unit reference speed, coincident orders merged (first occurrence's
/// position).
pub fn excitation_lines(topo: &Topology, selection: &[GroupSelection]) -> Vec<CampbellLine> {
    let mut raw = raw_lines(topo, selection);
    raw.retain(|l| l.order > 0.0);
    let mut groups: Vec<Vec<Raw>> = Vec::new();
    for l in raw {
        match groups.iter_mut().find(|g| (g[0].order - l.order).abs() <= SAME_ORDER * l.order) {
            Some(g) => g.push(l),
            None => groups.push(vec![l]),
        }
    }
    groups.into_iter().map(merged).collect()
}

fn raw_lines(topo: &Topology, selection: &[GroupSelection]) -> Vec<Raw> {
    let Some(set) = topo.planet_sets.first() else { return Vec::new() };
    let k = &topo.kinematics;
    let c = k.member_ratio[set.carrier];
    let body = |source: &str, order: f64| Raw { source: source.into(), order, harmonic: 0, class: None };
    let mut out = vec![body("carrier", c.abs())];
    for (j, m) in topo.members.iter().enumerate() {
        if m.kind == MemberKind::Carrier {
            continue;
        }
        let rel = (k.member_ratio[j] - c).abs();
        out.push(body(&m.name, rel));
        let Some(z) = m.teeth else { continue };
        // the class each harmonic excites (§9.4), from the group of this gear
        let group = selection.iter().find(|g| g.group.starts_with(&format!("{}–", m.name)));
        for l in 1..=REPORTED_MESH_HARMONICS {
            let class = group.and_then(|g| g.harmonics.iter().find(|h| h.harmonic == l)).map(|h| h.class);
            out.push(Raw {
                source: format!("mesh {}", m.name),
                order: f64::from(l) * f64::from(z) * rel,
                harmonic: l,
                class,
            });
        }
    }
    out.push(body("planet", (k.planet_ratio[0] - c).abs()));
    out
}

fn class_suffix(class: Option<ExcitedClass>) -> String {
    class.map_or(String::new(), |c| format!(" ({})", c.label()))
}

/// One line from raw lines of equal order: mesh lines of one harmonic and class read
/// `mesh sun, ring 2× (rotational)`; anything else joins the single names with ` = `.
fn merged(group: Vec<Raw>) -> CampbellLine {
    let first = &group[0];
    let single = |l: &Raw| match l.harmonic {
        0 => format!("{} 1×", l.source),
        h => format!("{} {h}×{}", l.source, class_suffix(l.class)),
    };
    let alike = group.iter().all(|l| l.harmonic == first.harmonic && l.class == first.class);
    let name = if first.harmonic > 0 && alike {
        let gears: Vec<&str> = group.iter().map(|l| l.source.trim_start_matches("mesh ")).collect();
        format!("mesh {} {}×{}", gears.join(", "), first.harmonic, class_suffix(first.class))
    } else {
        group.iter().map(single).collect::<Vec<_>>().join(" = ")
    };
    CampbellLine {
        name,
        order: first.order,
        harmonic: if alike { first.harmonic } else { 0 },
        class: if alike { first.class } else { None },
    }
}
