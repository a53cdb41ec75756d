//! Validation: [`TrainSpec`] (human units, unchecked) → [`GearTrain`] (SI, checked).
//!
//! Every error names the field path, the value with its unit and what was expected, for example
//! `stage1.mesh_stiffness_n_per_m = -3e9 N/m: must be > 0`. Geometric checks follow MODEL.md §2.1
//! and §2.4: coaxial compound stars, no collision of neighbouring stars, involute at the ring tip,
//! no tangency-point interference, positive tip thickness (below 0.25 m_n is a warning).

use super::number::{human_list, human_number};
use super::spec::*;
use super::train::*;
use super::ModelError;
use crate::gear::{annulus_mass_properties, Flank, Gear, MeshGeometry, MeshKind, ToothForm};

const UM: f64 = 1e-6;
const MM: f64 = 1e-3;
/// Largest accepted `simulation.steps_per_mesh_period`: HHT-α at α ≈ −0.05 resolves a mesh
/// harmonic well with a few dozen steps per period; ten thousand only multiplies the run time.
const MAX_STEPS_PER_MESH_PERIOD: u32 = 10_000;

fn invalid(path: &str, value: impl std::fmt::Display, expected: impl Into<String>) -> ModelError {
    ModelError::Invalid { path: path.to_string(), value: value.to_string(), expected: expected.into() }
}

/// `v` with its unit, rounded as a person would write it (`30 deg`, `1e300 N/m`).
fn with_unit(v: f64, unit: &str) -> String {
    if unit.is_empty() {
        human_number(v)
    } else {
        format!("{} {unit}", human_number(v))
    }
}

fn positive(path: &str, v: f64, unit: &str) -> Result<f64, ModelError> {
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(invalid(path, with_unit(v, unit), "must be a finite number > 0"))
    }
}

fn non_negative(path: &str, v: f64, unit: &str) -> Result<f64, ModelError> {
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(invalid(path, with_unit(v, unit), "must be a finite number ≥ 0"))
    }
}

fn finite(path: &str, v: f64, unit: &str) -> Result<f64, ModelError> {
    if v.is_finite() {
        Ok(v)
    } else {
        Err(invalid(path, with_unit(v, unit), "must be a finite number"))
    }
}

fn in_open_range(path: &str, v: f64, unit: &str, lo: f64, hi: f64) -> Result<f64, ModelError> {
    if v.is_finite() && v > lo && v < hi {
        Ok(v)
    } else {
        Err(invalid(
            path,
            with_unit(v, unit),
            format!("must lie strictly between {} and {}", human_number(lo), human_number(hi)),
        ))
    }
}

fn unit_sign(path: &str, v: i32) -> Result<f64, ModelError> {
    match v {
        1 | -1 => Ok(f64::from(v)),
        _ => Err(invalid(path, v, "must be +1 or -1")),
    }
}

fn per_star(path: &str, v: &PerStar, n: usize) -> Result<Vec<f64>, ModelError> {
    if let PerStar::Each(list) = v {
        if list.len() != n {
            return Err(invalid(
                path,
                format!("a list of {} values", list.len()),
                format!("one value for all stars or a list of {n} values (one per star)"),
            ));
        }
    }
    Ok(v.expand(n))
}

fn ratio(path: &str, v: f64) -> Result<f64, ModelError> {
    non_negative(path, v, "")
}

/// The viscous damping c = 2ζ√(k·m) [N·s/m] of damping ratio ζ (field `path`) on stiffness `k`
/// [N/m] and mass `m` [kg]: zero when ζ = 0, and an error naming the ratio when k·m overflows
/// (a geometry-derived mass of 1e299 kg is finite, its damping is not).
fn damping_of_ratio(path: &str, zeta: f64, k: f64, m: f64) -> Result<f64, ModelError> {
    let c = 2.0 * zeta * (k * m).sqrt();
    if c.is_finite() {
        return Ok(c);
    }
    if zeta == 0.0 {
        return Ok(0.0);
    }
    Err(invalid(
        path,
        human_number(zeta),
        format!(
            "a ratio whose damping 2ζ√(k·m) is a finite number (k = {} N/m, m = {} kg give {c} N·s/m): check the stiffness and the geometry behind the mass",
            human_number(k),
            human_number(m)
        ),
    ))
}

impl TrainSpec {
    /// Checks the specification and converts it to SI units.
    pub fn validate(&self) -> Result<GearTrain, ModelError> {
        let n = self.star_count()?;
        let star_angles_rad = self.star_angles(n)?;
        let error_sign = unit_sign("error_sign", self.error_sign)?;
        self.check_teeth()?;
        let forms = [self.tooth_form("stage1", &self.stage1)?, self.tooth_form("stage2", &self.stage2)?];
        let gear = |teeth, internal, form| Gear { teeth, internal, form };
        let t = &self.teeth;
        let ring = gear(t.ring, true, forms[0]);
        let p1 = gear(t.small_star, false, forms[0]);
        let p2 = gear(t.large_star, false, forms[1]);
        let sun = gear(t.sun, false, forms[1]);
        let a1 = MeshGeometry::standard_centre_distance_m(MeshKind::Internal, &ring, &p1);
        let a2 = MeshGeometry::standard_centre_distance_m(MeshKind::External, &p2, &sun);
        if (a1 - a2).abs() >= 1e-9 {
            return Err(invalid(
                "teeth",
                format!(
                    "ring {} − small_star {} vs large_star {} + sun {} (a1 = {:.6} mm, a2 = {:.6} mm)",
                    t.ring,
                    t.small_star,
                    t.large_star,
                    t.sun,
                    a1 / MM,
                    a2 / MM
                ),
                "compound stars must be coaxial: z_ring − z_small_star = z_large_star + z_sun",
            ));
        }
        let mut warnings = Vec::new();
        let b1 = positive("stage1.face_width_mm", self.stage1.face_width_mm, "mm")? * MM;
        let b2 = positive("stage2.face_width_mm", self.stage2.face_width_mm, "mm")? * MM;
        let mesh1 = Self::checked_mesh(
            "stage1",
            &self.stage1,
            MeshGeometry::new(MeshKind::Internal, ring, p1, a1, b1),
            &mut warnings,
        )?;
        let mesh2 = Self::checked_mesh(
            "stage2",
            &self.stage2,
            MeshGeometry::new(MeshKind::External, p2, sun, a1, b2),
            &mut warnings,
        )?;
        self.check_star_spacing(&star_angles_rad, a1, &p1, &p2)?;
        let material = self.gear_material()?;
        let loads = self.line_loads_n_per_mm(n, [&mesh1, &mesh2]);
        let stages = [
            self.stage_model(
                "stage1",
                &self.stage1,
                self.gear_pair(mesh1, material),
                n,
                loads[0],
                &mut warnings,
            )?,
            self.stage_model(
                "stage2",
                &self.stage2,
                self.gear_pair(mesh2, material),
                n,
                loads[1],
                &mut warnings,
            )?,
        ];
        for (stage, spec) in [("stage1", &self.stage1), ("stage2", &self.stage2)] {
            warnings.extend(specific_stiffness_warning(stage, spec));
        }
        let bodies = self.bodies(n, [ring, sun, p1, p2], [b1, b2])?;
        let [ring_b, sun_b, p1_list, p2_list] = bodies;
        let coupling = self.coupling(&p1_list[0], &p2_list[0])?;
        let shafts = self.shafts(&ring_b[0], &sun_b[0])?;
        let input_torque_nm = positive("operating.input_torque_nm", self.operating.input_torque_nm, "N·m")?;
        let speed = positive("operating.input_speed_rpm", self.operating.input_speed_rpm, "r/min")?;
        let mut train = GearTrain {
            star_angles_rad,
            anchor: self.anchor,
            error_sign,
            stages,
            ring: ring_b[0].clone(),
            sun: sun_b[0].clone(),
            small_stars: p1_list,
            large_stars: p2_list,
            coupling,
            shafts,
            input_torque_nm,
            load_torque_nm: 0.0,
            input_speed_rad_per_s: speed * std::f64::consts::TAU / 60.0,
            speed_ramp_s: optional_positive("operating.speed_ramp_s", self.operating.speed_ramp_s, "s")?,
            torque_ramp_s: optional_positive("operating.torque_ramp_s", self.operating.torque_ramp_s, "s")?,
            simulation: self.simulation_settings(speed * std::f64::consts::TAU / 60.0)?,
            contact: self.contact_settings()?,
            warnings,
        };
        train.load_torque_nm = match self.operating.load_torque_nm {
            Some(v) => positive("operating.load_torque_nm", v, "N·m")?,
            None => train.ideal_output_torque_nm(),
        };
        Ok(train)
    }

    fn star_count(&self) -> Result<usize, ModelError> {
        if !(2..=64).contains(&self.stars) {
            return Err(invalid("stars", self.stars, "must be between 2 and 64"));
        }
        Ok(self.stars as usize)
    }

    fn star_angles(&self, n: usize) -> Result<Vec<f64>, ModelError> {
        let Some(list) = &self.star_angles_deg else {
            return Ok(equal_star_angles_deg(n).into_iter().map(f64::to_radians).collect());
        };
        if list.len() != n {
            return Err(invalid(
                "star_angles_deg",
                format!("a list of {} angles", list.len()),
                format!("one angle per star ({n})"),
            ));
        }
        list.iter()
            .enumerate()
            .map(|(i, &a)| finite(&format!("star_angles_deg[{i}]"), a, "deg").map(f64::to_radians))
            .collect()
    }

    fn check_teeth(&self) -> Result<(), ModelError> {
        let t = &self.teeth;
        for (name, z) in
            [("ring", t.ring), ("small_star", t.small_star), ("large_star", t.large_star), ("sun", t.sun)]
        {
            if z < 8 {
                return Err(invalid(&format!("teeth.{name}"), z, "must be at least 8 teeth"));
            }
        }
        if t.ring <= t.small_star {
            return Err(invalid(
                "teeth.ring",
                t.ring,
                format!("must exceed teeth.small_star = {}", t.small_star),
            ));
        }
        Ok(())
    }

    fn tooth_form(&self, stage: &str, s: &StageSpec) -> Result<ToothForm, ModelError> {
        let t = &self.tooth;
        let module = positive("tooth.module_mm", t.module_mm, "mm")? * MM;
        let helix = helix_angle_deg(t.helix_angle_deg)?;
        let drive = in_open_range(
            &format!("{stage}.drive_pressure_angle_deg"),
            s.drive_pressure_angle_deg,
            "deg",
            0.0,
            60.0,
        )?;
        let coast = in_open_range(
            &format!("{stage}.coast_pressure_angle_deg"),
            s.coast_pressure_angle_deg,
            "deg",
            0.0,
            60.0,
        )?;
        let addendum = positive("tooth.addendum_coeff", t.addendum_coeff, "")?;
        let dedendum = positive("tooth.dedendum_coeff", t.dedendum_coeff, "")?;
        if dedendum <= addendum {
            return Err(invalid(
                "tooth.dedendum_coeff",
                human_number(dedendum),
                format!("must exceed tooth.addendum_coeff = {} (root clearance)", human_number(addendum)),
            ));
        }
        Ok(ToothForm {
            normal_module_m: module,
            helix_angle_rad: helix.abs().to_radians(),
            drive_pressure_angle_rad: drive.to_radians(),
            coast_pressure_angle_rad: coast.to_radians(),
            addendum_coeff: addendum,
            dedendum_coeff: dedendum,
        })
    }

    /// The §2.4 checks of one stage's mesh (`None`: no working pressure angle exists).
    fn checked_mesh(
        stage: &str,
        spec: &StageSpec,
        mesh: Option<MeshGeometry>,
        warnings: &mut Vec<String>,
    ) -> Result<MeshGeometry, ModelError> {
        let angle_path = format!("{stage}.drive_pressure_angle_deg");
        let mesh = mesh.ok_or_else(|| {
            invalid(&angle_path, "", "no working pressure angle exists at this centre distance")
        })?;
        let (kind, outer, inner) = (mesh.kind, mesh.outer, mesh.inner);
        let (drive_deg, coast_deg) = (spec.drive_pressure_angle_deg, spec.coast_pressure_angle_deg);
        let value = |flank: Flank| match flank {
            Flank::Drive => (angle_path.clone(), format!("{}°", human_number(drive_deg))),
            Flank::Coast => {
                (format!("{stage}.coast_pressure_angle_deg"), format!("{}°", human_number(coast_deg)))
            }
        };
        // the tip thickness depends on both flanks: name the steeper one, quote the other
        let steeper = if coast_deg > drive_deg { Flank::Coast } else { Flank::Drive };
        let both = format!("drive {}°, coast {}°", human_number(drive_deg), human_number(coast_deg));
        for (gear, name) in [outer, inner].into_iter().zip(gear_names(kind)) {
            match gear.tip_thickness_m() {
                None => {
                    let (p, v) = value(steeper);
                    return Err(invalid(
                        &p,
                        v,
                        format!("the {name} tip lies inside a base circle ({both}): no involute at the tip"),
                    ));
                }
                Some(s) if s <= 0.0 => {
                    let (p, v) = value(steeper);
                    return Err(invalid(
                        &p,
                        v,
                        format!(
                            "the {name} teeth are pointed (tip thickness {:.3} mm with {both}); must be > 0",
                            s / MM
                        ),
                    ));
                }
                Some(s) if s < 0.25 * gear.form.normal_module_m => warnings
                    .push(format!("{stage}: the {name} tip thickness {:.3} mm is below 0.25 m_n", s / MM)),
                Some(_) => {}
            }
        }
        for flank in [Flank::Drive, Flank::Coast] {
            let (line, g_outer, g_inner) = mesh.tangency_lengths_m(flank);
            let ok = match kind {
                MeshKind::External => g_outer <= line && g_inner <= line,
                MeshKind::Internal => g_outer > line,
            };
            if !ok {
                let (p, v) = value(flank);
                return Err(invalid(&p, v, "tangency-point interference: a tip reaches past the base-circle tangency point of its mate"));
            }
            let eps = mesh.flank(flank).transverse_contact_ratio;
            if eps.is_nan() || eps < 1.0 {
                let (p, v) = value(flank);
                return Err(invalid(
                    &p,
                    v,
                    format!("transverse contact ratio {eps:.4} on this flank must be ≥ 1"),
                ));
            }
        }
        Ok(mesh)
    }

    fn check_star_spacing(&self, angles: &[f64], a: f64, p1: &Gear, p2: &Gear) -> Result<(), ModelError> {
        let clearance =
            non_negative("tooth.star_tip_clearance_modules", self.tooth.star_tip_clearance_modules, "")?
                * p1.form.normal_module_m;
        let mut sorted: Vec<f64> = angles.iter().map(|a| a.rem_euclid(std::f64::consts::TAU)).collect();
        sorted.sort_by(f64::total_cmp);
        let gaps = sorted.windows(2).map(|w| w[1] - w[0]);
        let wrap = std::f64::consts::TAU - (sorted[sorted.len() - 1] - sorted[0]);
        let min_gap = gaps.chain(std::iter::once(wrap)).fold(f64::INFINITY, f64::min);
        let spacing = 2.0 * a * (min_gap / 2.0).sin();
        let needed = 2.0 * p1.tip_radius_m().max(p2.tip_radius_m()) + clearance;
        if spacing <= needed {
            let path = if self.star_angles_deg.is_some() { "star_angles_deg" } else { "stars" };
            let value = if self.star_angles_deg.is_some() {
                format!("{} deg", human_list(self.star_angles_deg.as_deref().unwrap_or_default()))
            } else {
                self.stars.to_string()
            };
            return Err(invalid(
                path,
                value,
                format!(
                    "neighbouring stars collide: centre spacing {:.2} mm must exceed two tip radii plus clearance, {:.2} mm (use fewer stars, other tooth numbers or a smaller module)",
                    spacing / MM,
                    needed / MM
                ),
            ));
        }
        Ok(())
    }

    fn stage_model(
        &self,
        stage: &str,
        s: &StageSpec,
        pair: crate::mesh::potential_energy::GearPair,
        n: usize,
        line_load_n_per_mm: f64,
        warnings: &mut Vec<String>,
    ) -> Result<StageModel, ModelError> {
        let extra = per_star(&format!("{stage}.extra_error_um"), &s.extra_error_um, n)?;
        for (i, v) in extra.iter().enumerate() {
            finite(&format!("{stage}.extra_error_um[{i}]"), *v, "µm")?;
        }
        let resolved =
            super::stiffness::resolve(stage, s, &pair, line_load_n_per_mm, self.material.bore_ratio)?;
        warnings.extend(resolved.warnings);
        Ok(StageModel {
            law: mesh_law(stage, &s.law)?,
            stiffness_model: resolved.model,
            phase_offset: finite(&format!("{stage}.mesh_phase_offset"), s.mesh_phase_offset, "cycles")?,
            mesh: pair.mesh,
            stiffness_n_per_m: resolved.mean_n_per_m,
            stiffness_mean: s.stiffness_mean,
            pair,
            line_load_n_per_mm,
            iso_internal_reading: s.iso_internal_reading,
            damping_ns_per_m: non_negative(
                &format!("{stage}.mesh_damping_ns_per_m"),
                s.mesh_damping_ns_per_m,
                "N·s/m",
            )?,
            axial_sign: unit_sign(&format!("{stage}.axial_sign"), s.axial_sign)? * self.helix_hand(),
            extra_error_m: extra.into_iter().map(|v| v * UM).collect(),
        })
    }

    /// Bodies in the order ring, sun, small stars, large stars.
    fn bodies(
        &self,
        n: usize,
        gears: [Gear; 4],
        widths: [f64; 2],
    ) -> Result<[Vec<BodyModel>; 4], ModelError> {
        let [ring, sun, p1, p2] = gears;
        let m = &self.material;
        let rho = positive("material.density_kg_per_m3", m.density_kg_per_m3, "kg/m³")?;
        let kappa = non_negative("material.bore_ratio", m.bore_ratio, "")?;
        if kappa >= 1.0 {
            return Err(invalid("material.bore_ratio", human_number(kappa), "must lie in [0, 1)"));
        }
        let rim = positive("material.rim_thickness_modules", m.rim_thickness_modules, "")?
            * ring.form.normal_module_m;
        let external =
            |g: &Gear, b| annulus_mass_properties(rho, g.pitch_radius_m(), kappa * g.pitch_radius_m(), b);
        let geometric = [
            annulus_mass_properties(rho, ring.root_radius_m() + rim, ring.pitch_radius_m(), widths[0]),
            external(&sun, widths[1]),
            external(&p1, widths[0]),
            external(&p2, widths[1]),
        ];
        let names = ["ring", "sun", "small_star", "large_star"];
        let overrides =
            [&self.bodies.ring, &self.bodies.sun, &self.bodies.small_star, &self.bodies.large_star];
        let supports =
            [&self.supports.ring, &self.supports.sun, &self.supports.small_star, &self.supports.large_star];
        let mut out: [Vec<BodyModel>; 4] = Default::default();
        for k in 0..4 {
            let gear = [ring, sun, p1, p2][k];
            let mut mass = geometric[k];
            if let Some(v) = overrides[k].mass_kg {
                mass.mass_kg = positive(&format!("bodies.{}.mass_kg", names[k]), v, "kg")?;
            }
            if let Some(v) = overrides[k].inertia_kg_m2 {
                mass.inertia_kg_m2 = positive(&format!("bodies.{}.inertia_kg_m2", names[k]), v, "kg·m²")?;
            }
            checked_mass(names[k], mass)?;
            let support = support(&format!("supports.{}", names[k]), supports[k], mass.mass_kg)?;
            let count = if k < 2 { 1 } else { n };
            let errors = self.body_errors(k, n)?;
            out[k] = (0..count)
                .map(|i| BodyModel {
                    gear,
                    mass,
                    base_radius_m: gear.base_radius_m(Flank::Drive),
                    support,
                    errors: errors[i],
                })
                .collect();
        }
        Ok(out)
    }

    fn body_errors(&self, kind: usize, n: usize) -> Result<Vec<BodyErrors>, ModelError> {
        let e = &self.errors;
        match kind {
            0 => Ok(vec![central_errors("errors.ring", &e.ring)?]),
            1 => Ok(vec![central_errors("errors.sun", &e.sun)?]),
            2 => star_errors("errors.small_star", &e.small_star, n),
            _ => star_errors("errors.large_star", &e.large_star, n),
        }
    }

    fn coupling(&self, p1: &BodyModel, p2: &BodyModel) -> Result<SpringDamper, ModelError> {
        let k = positive("coupling.stiffness_n_per_m", self.coupling.stiffness_n_per_m, "N/m")?;
        let zeta = ratio("coupling.damping_ratio", self.coupling.damping_ratio)?;
        let (j1, j2) = (p1.mass.inertia_kg_m2, p2.mass.inertia_kg_m2);
        let me = j1 * j2 / ((j1 + j2) * p1.base_radius_m.powi(2));
        Ok(SpringDamper {
            stiffness_n_per_m: k,
            damping_ns_per_m: damping_of_ratio("coupling.damping_ratio", zeta, k, me)?,
        })
    }

    fn shafts(&self, ring: &BodyModel, sun: &BodyModel) -> Result<Shafts, ModelError> {
        let s = &self.shafts;
        let zeta = ratio("shafts.damping_ratio", s.damping_ratio)?;
        let paper = self.anchor == AnchorMode::PaperCompat;
        let shaft = |path: &str, k: f64, body: &BodyModel, used: bool| -> Result<SpringDamper, ModelError> {
            let k = if used { positive(path, k, "N/m")? } else { non_negative(path, k, "N/m")? };
            let c = if paper {
                0.0
            } else {
                damping_of_ratio("shafts.damping_ratio", zeta, k, body.torsional_mass_kg())?
            };
            Ok(SpringDamper { stiffness_n_per_m: k, damping_ns_per_m: c })
        };
        let sun_used = matches!(self.anchor, AnchorMode::SunAnchored | AnchorMode::PaperCompat);
        let ring_used = matches!(self.anchor, AnchorMode::RingAnchored | AnchorMode::PaperCompat);
        Ok(Shafts {
            output: shaft("shafts.output_stiffness_n_per_m", s.output_stiffness_n_per_m, sun, sun_used)?,
            input: shaft("shafts.input_stiffness_n_per_m", s.input_stiffness_n_per_m, ring, ring_used)?,
            star_stiffness_n_per_m: non_negative(
                "shafts.star_stiffness_n_per_m",
                s.star_stiffness_n_per_m,
                "N/m",
            )?,
        })
    }
}

/// Face-width-specific mesh stiffness c' = k / b [N/(mm·µm)] outside which a warning is given:
/// ISO 6336-1 gives c_γ ≈ 20 N/(mm·µm) for steel spur and helical pairs; the paper's values
/// (2e10 and 1e10 N/m on 80 mm, 250 and 125 N/(mm·µm)) lie inside this deliberately wide band,
/// a factor 50 either side of ISO's.
const SPECIFIC_STIFFNESS_BAND: (f64, f64) = (0.4, 1000.0);

/// A warning when `stage`'s mesh stiffness per face width lies far outside the ISO 6336 range.
fn specific_stiffness_warning(stage: &str, s: &StageSpec) -> Option<String> {
    let c = s.mesh_stiffness_n_per_m / s.face_width_mm * 1e-6;
    let (lo, hi) = SPECIFIC_STIFFNESS_BAND;
    (c < lo || c > hi).then(|| {
        format!(
            "{stage}.mesh_stiffness_n_per_m = {} N/m on {stage}.face_width_mm = {} mm is {} N/(mm·µm) per face width, far outside ISO 6336's ≈ 20 N/(mm·µm) (warned outside {}–{})",
            human_number(s.mesh_stiffness_n_per_m),
            human_number(s.face_width_mm),
            human_number(c),
            human_number(lo),
            human_number(hi)
        )
    })
}

/// Equally spaced star angles 360°·i/N [deg], i = 0…N−1 (the default of `star_angles_deg`).
pub(super) fn equal_star_angles_deg(n: usize) -> Vec<f64> {
    (0..n).map(|i| 360.0 * i as f64 / n as f64).collect()
}

/// The reference helix angle β [deg]: its magnitude below 45°, its sign the hand (+ right, − left).
fn helix_angle_deg(v: f64) -> Result<f64, ModelError> {
    if v.is_finite() && v.abs() < 45.0 {
        Ok(v)
    } else {
        Err(invalid(
            "tooth.helix_angle_deg",
            with_unit(v, "deg"),
            "must lie strictly between -45 and 45 (0 is spur; a negative angle is a left-hand helix)",
        ))
    }
}

impl TrainSpec {
    /// The helix hand: +1 for a right-hand helix (β ≥ 0), −1 for a left-hand one (β < 0). A left
    /// hand mirrors the train in z: it flips every axial sign χ (MODEL.md §3.4) and every contact
    /// helix twist sign (CONTACT.md §2.5), and leaves the load sharing unchanged.
    fn helix_hand(&self) -> f64 {
        if self.tooth.helix_angle_deg < 0.0 {
            -1.0
        } else {
            1.0
        }
    }
}

/// Finite guard on a body's mass and inertia (from geometry or given).
fn checked_mass(name: &str, m: crate::gear::MassProperties) -> Result<(), ModelError> {
    let ok = |v: f64| v.is_finite() && v > 0.0;
    if ok(m.mass_kg) && ok(m.inertia_kg_m2) {
        return Ok(());
    }
    Err(invalid(
        &format!("bodies.{name}.mass_kg"),
        format!("{} kg and {} kg·m² from geometry", human_number(m.mass_kg), human_number(m.inertia_kg_m2)),
        "the mass and inertia must be finite and > 0: check material.density_kg_per_m3, material.rim_thickness_modules, material.bore_ratio, tooth.module_mm, tooth.dedendum_coeff and the face widths, or give bodies.NAME.mass_kg and inertia_kg_m2",
    ))
}

fn optional_positive(path: &str, v: Option<f64>, unit: &str) -> Result<Option<f64>, ModelError> {
    v.map(|v| positive(path, v, unit)).transpose()
}

fn mesh_law(stage: &str, law: &MeshLawSpec) -> Result<crate::mesh::MeshLaw, ModelError> {
    use crate::mesh::MeshLaw;
    let p = |f: &str| format!("{stage}.law.{f}");
    Ok(match *law {
        MeshLawSpec::Linear => MeshLaw::Linear,
        MeshLawSpec::ContactLoss => MeshLaw::ContactLoss,
        MeshLawSpec::Backlash { backlash_um } => {
            MeshLaw::Backlash { backlash_m: non_negative(&p("backlash_um"), backlash_um, "µm")? * UM }
        }
        MeshLawSpec::Impact { stiffness, exponent, max_damping_ns_per_m, full_damping_depth_mm } => {
            MeshLaw::Impact {
                stiffness: positive(&p("stiffness"), stiffness, "N/m^e")?,
                exponent: in_open_range(&p("exponent"), exponent, "", 0.999_999, 10.0)?,
                max_damping_ns_per_m: non_negative(
                    &p("max_damping_ns_per_m"),
                    max_damping_ns_per_m,
                    "N·s/m",
                )?,
                full_damping_depth_m: positive(&p("full_damping_depth_mm"), full_damping_depth_mm, "mm")?
                    * MM,
            }
        }
    })
}

impl TrainSpec {
    fn simulation_settings(&self, speed_rad_per_s: f64) -> Result<SimulationSettings, ModelError> {
        self.simulation.settings(
            self.common_period_s(speed_rad_per_s),
            Some(self.fastest_mesh_period_s(speed_rad_per_s)),
        )
    }
}

impl SimulationSpec {
    /// The validated settings of a model whose common period is `common_period_s` [s] (the window
    /// of `window_periods` periods from `window_start_s` unless `window_end_s` is given). A train
    /// without a finite common period (at rest) needs `window_end_s`. `fastest_mesh_period_s` [s]
    /// is what `steps_per_mesh_period` divides (the star's from its tooth numbers, a topology
    /// model's from its System, `solve::fastest_mesh_period_s`); `None` (no toothed mesh) refuses
    /// that field.
    pub fn settings(
        &self,
        common_period_s: f64,
        fastest_mesh_period_s: Option<f64>,
    ) -> Result<SimulationSettings, ModelError> {
        let s = self;
        let t0 = non_negative("simulation.window_start_s", s.window_start_s, "s")?;
        let dt = self.step_s(fastest_mesh_period_s)?;
        let out = match s.output_dt_s {
            Some(v) => positive("simulation.output_dt_s", v, "s")?,
            None => dt,
        };
        let alpha = s.hht_alpha;
        if !(-1.0 / 3.0..=0.0).contains(&alpha) {
            return Err(invalid("simulation.hht_alpha", human_number(alpha), "must lie in [-1/3, 0]"));
        }
        let (t1, periods) = match s.window_end_s {
            Some(t1) => {
                let t1 = positive("simulation.window_end_s", t1, "s")?;
                if t1 <= t0 {
                    return Err(invalid(
                        "simulation.window_end_s",
                        with_unit(t1, "s"),
                        format!("must exceed simulation.window_start_s = {}", with_unit(t0, "s")),
                    ));
                }
                (t1, None)
            }
            None => {
                if s.window_periods == 0 {
                    return Err(invalid("simulation.window_periods", 0, "must be at least 1"));
                }
                if !common_period_s.is_finite() {
                    return Err(invalid(
                        "simulation.window_periods",
                        s.window_periods,
                        "the train has no finite common period (it is at rest): give simulation.window_end_s",
                    ));
                }
                (t0 + f64::from(s.window_periods) * common_period_s, Some(s.window_periods))
            }
        };
        Ok(SimulationSettings {
            method: s.method,
            window_s: (t0, t1),
            window_periods: periods,
            dt_s: dt,
            output_dt_s: out,
            hht_alpha: alpha,
            rtol: positive("simulation.rtol", s.rtol, "")?,
            atol: positive("simulation.atol", s.atol, "m")?,
            initial: s.initial,
        })
    }

    /// The HHT step Δt [s]: `simulation.dt_s`, or with `simulation.steps_per_mesh_period` = n
    /// the smaller of it and T_mesh,fast / n.
    fn step_s(&self, fastest_mesh_period_s: Option<f64>) -> Result<f64, ModelError> {
        let dt = positive("simulation.dt_s", self.dt_s, "s")?;
        let Some(n) = self.steps_per_mesh_period else { return Ok(dt) };
        if !(1..=MAX_STEPS_PER_MESH_PERIOD).contains(&n) {
            return Err(invalid(
                "simulation.steps_per_mesh_period",
                n,
                format!("must be a whole number of steps between 1 and {MAX_STEPS_PER_MESH_PERIOD}"),
            ));
        }
        let Some(period) = fastest_mesh_period_s else {
            return Err(invalid(
                "simulation.steps_per_mesh_period",
                n,
                "needs a mesh with teeth (lumped meshes have no mesh cycle): give simulation.dt_s",
            ));
        };
        Ok(dt.min(period / f64::from(n)))
    }
}

impl TrainSpec {
    /// The `[contact]` section (CONTACT.md §10).
    fn contact_settings(&self) -> Result<ContactSettings, ModelError> {
        let c = &self.contact;
        if !(1..=1000).contains(&c.slices) {
            return Err(invalid("contact.slices", c.slices, "must be between 1 and 1000"));
        }
        let thinning = non_negative("contact.thinning_mm", c.thinning_mm, "mm")?;
        let module_mm = self.tooth.module_mm;
        if thinning >= 0.25 * module_mm {
            return Err(invalid(
                "contact.thinning_mm",
                with_unit(thinning, "mm"),
                format!("must be below a quarter module ({})", with_unit(0.25 * module_mm, "mm")),
            ));
        }
        let h = &c.helix_signs;
        let hand = self.helix_hand();
        Ok(ContactSettings {
            slices: c.slices as usize,
            thinning_m: thinning * MM,
            weighting: c.weighting,
            coast_contact: c.coast_contact,
            helix_signs: [
                unit_sign("contact.helix_signs.ring", h.ring)? * hand,
                unit_sign("contact.helix_signs.small_star", h.small_star)? * hand,
                unit_sign("contact.helix_signs.large_star", h.large_star)? * hand,
                unit_sign("contact.helix_signs.sun", h.sun)? * hand,
            ],
            ring_clocking_rad: finite("contact.ring_clocking_rad", c.ring_clocking_rad, "rad")?,
            sun_clocking_rad: finite("contact.sun_clocking_rad", c.sun_clocking_rad, "rad")?,
            dt_s: positive("contact.dt_s", c.dt_s, "s")?,
        })
    }

    /// The shorter of the two stages' mesh periods [s] at the input speed Ω_I [rad/s]: stage 1
    /// meshes at z_I Ω_I, stage 2 at z_S Ω_S = z_I z_p2 Ω_I / z_p1 (carrier fixed).
    fn fastest_mesh_period_s(&self, speed_rad_per_s: f64) -> f64 {
        let t = &self.teeth;
        let ratio = (f64::from(t.large_star) / f64::from(t.small_star)).max(1.0);
        std::f64::consts::TAU / (speed_rad_per_s * f64::from(t.ring) * ratio)
    }

    /// T_c of the ring, stars and sun (§1.1) for the spec's tooth numbers [s].
    fn common_period_s(&self, speed_rad_per_s: f64) -> f64 {
        let t = &self.teeth;
        let ratios = [
            (1_i64, 1_i64),
            (i64::from(t.ring), i64::from(t.small_star)),
            (i64::from(t.ring) * i64::from(t.large_star), i64::from(t.small_star) * i64::from(t.sun)),
        ];
        std::f64::consts::TAU / (speed_rad_per_s * crate::solve::fundamental_ratio(&ratios))
    }
}

fn gear_names(kind: MeshKind) -> [&'static str; 2] {
    match kind {
        MeshKind::Internal => ["ring", "small star"],
        MeshKind::External => ["large star", "sun"],
    }
}

fn support(path: &str, s: &SupportSpec, mass_kg: f64) -> Result<Support, ModelError> {
    let kr = non_negative(&format!("{path}.radial_n_per_m"), s.radial_n_per_m, "N/m")?;
    let kz = match s.axial_n_per_m {
        Some(v) => non_negative(&format!("{path}.axial_n_per_m"), v, "N/m")?,
        None => kr,
    };
    let ratio_path = format!("{path}.damping_ratio");
    let zeta = ratio(&ratio_path, s.damping_ratio)?;
    let c = |k: f64| damping_of_ratio(&ratio_path, zeta, k, mass_kg);
    Ok(Support { radial_n_per_m: kr, axial_n_per_m: kz, radial_ns_per_m: c(kr)?, axial_ns_per_m: c(kz)? })
}

struct ErrorValues {
    e: f64,
    ge: f64,
    eb: f64,
    gb: Option<f64>,
    a: f64,
    ga: f64,
    ep: f64,
    xi: f64,
}

fn checked_errors(path: &str, suffix: &str, v: ErrorValues) -> Result<BodyErrors, ModelError> {
    let p = |f: &str| format!("{path}.{f}{suffix}");
    Ok(BodyErrors {
        eccentricity_m: non_negative(&p("eccentricity_um"), v.e, "µm")? * UM,
        eccentricity_phase_rad: finite(&p("eccentricity_phase_rad"), v.ge, "rad")?,
        runout_m: non_negative(&p("runout_um"), v.eb, "µm")? * UM,
        runout_phase_rad: match v.gb {
            Some(g) => finite(&p("runout_phase_rad"), g, "rad")?,
            None => v.ge,
        },
        installation_m: non_negative(&p("installation_um"), v.a, "µm")? * UM,
        installation_phase_rad: finite(&p("installation_phase_rad"), v.ga, "rad")?,
        base_pitch_m: finite(&p("base_pitch_um"), v.ep, "µm")? * UM,
        profile_m: finite(&p("profile_um"), v.xi, "µm")? * UM,
    })
}

fn central_errors(path: &str, s: &BodyErrorSpec<f64>) -> Result<BodyErrors, ModelError> {
    checked_errors(
        path,
        "",
        ErrorValues {
            e: s.eccentricity_um,
            ge: s.eccentricity_phase_rad,
            eb: s.runout_um,
            gb: s.runout_phase_rad,
            a: s.installation_um,
            ga: s.installation_phase_rad,
            ep: s.base_pitch_um,
            xi: s.profile_um,
        },
    )
}

fn star_errors(path: &str, s: &BodyErrorSpec<PerStar>, n: usize) -> Result<Vec<BodyErrors>, ModelError> {
    let list = |f: &str, v: &PerStar| per_star(&format!("{path}.{f}"), v, n);
    let e = list("eccentricity_um", &s.eccentricity_um)?;
    let ge = list("eccentricity_phase_rad", &s.eccentricity_phase_rad)?;
    let eb = list("runout_um", &s.runout_um)?;
    let gb = match &s.runout_phase_rad {
        Some(v) => Some(list("runout_phase_rad", v)?),
        None => None,
    };
    let a = list("installation_um", &s.installation_um)?;
    let ga = list("installation_phase_rad", &s.installation_phase_rad)?;
    let ep = list("base_pitch_um", &s.base_pitch_um)?;
    let xi = list("profile_um", &s.profile_um)?;
    (0..n)
        .map(|i| {
            let values = ErrorValues {
                e: e[i],
                ge: ge[i],
                eb: eb[i],
                gb: gb.as_ref().map(|g| g[i]),
                a: a[i],
                ga: ga[i],
                ep: ep[i],
                xi: xi[i],
            };
            checked_errors(path, &format!("[{i}]"), values)
        })
        .collect()
}
