//! The paper's parameter studies as data: what is varied, over which values, in which variants,
//! and what the paper reports. Every study is run on the `paper` preset in the two torsional modes
//! `SunAnchored` (physical default) and `PaperCompat` (the paper's double-anchored equations).

use std::f64::consts::FRAC_PI_2;

/// How a study's points are solved.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Solver {
    /// Exact periodic steady state (linear, constant stiffness).
    Exact,
    /// HHT-α time integration with contact-line mesh stiffness, window of one common period after
    /// 0.1 s, Δt = 1/(40 f_m2) (MODEL.md §8.3's bound for time-varying stiffness; below 47 r/min
    /// this is longer than the 1e-4 s default, which the report checks against the exact solution).
    HhtContactLine,
}

/// One curve family of a study: fixed overrides plus the fields that take the swept value.
#[derive(Clone, Debug)]
pub struct Variant {
    /// Legend and table name.
    pub name: String,
    /// Overrides applied before the swept value.
    pub base: Vec<(String, String)>,
    /// Fields set to the swept value.
    pub paths: Vec<String>,
}

/// A parameter study.
#[derive(Clone, Debug)]
pub struct Study {
    /// File-name stem.
    pub id: &'static str,
    /// Section title.
    pub title: &'static str,
    /// Which figure or table of the paper.
    pub source: &'static str,
    /// Swept quantity and its unit (for axes and tables).
    pub x_label: &'static str,
    /// Unit of the swept quantity as shown.
    pub x_unit: &'static str,
    /// Values shown on the axis (the file value is `x × to_file`).
    pub x: Vec<f64>,
    /// Factor from the shown value to the model-file value.
    pub to_file: f64,
    /// Curve families.
    pub variants: Vec<Variant>,
    /// What the paper reports.
    pub paper: &'static str,
    /// The paper's numbers, per stage, at the swept values (tables only).
    pub paper_values: Option<[Vec<f64>; 2]>,
    /// Solver.
    pub solver: Solver,
}

fn variant(name: &str, paths: &[&str]) -> Variant {
    Variant { name: name.to_string(), base: Vec::new(), paths: paths.iter().map(|p| p.to_string()).collect() }
}

/// Overrides that pin the axial support of each body at its Table 2 value (1e13 N/m ring,
/// 2e13 N/m sun), so that zeroing the radial stiffness leaves the axial support in place.
fn keep_axial(bodies: &[&str]) -> Vec<(String, String)> {
    bodies
        .iter()
        .map(|b| {
            (format!("supports.{b}.axial_n_per_m"), if *b == "ring" { "1e13" } else { "2e13" }.to_string())
        })
        .collect()
}

fn range(start: f64, stop: f64, count: usize) -> Vec<f64> {
    (0..count).map(|i| start + (stop - start) * i as f64 / (count - 1) as f64).collect()
}

const BODIES: [(&str, &str); 4] = [
    ("sun", "sun"),
    ("ring (internal gear)", "ring"),
    ("large stars", "large_star"),
    ("small stars", "small_star"),
];

/// Every study of the paper, in report order.
pub fn studies() -> Vec<Study> {
    let angles = range(20.0, 34.0, 8);
    let per_body = |field: &str| -> Vec<Variant> {
        BODIES.iter().map(|(name, key)| variant(name, &[&format!("errors.{key}.{field}")])).collect()
    };
    vec![
        Study {
            id: "table3_pressure_angle_stage1",
            title: "Drive-flank pressure angle of stage 1 (ring–small stars)",
            source: "Table 3",
            x_label: "drive-flank normal pressure angle, stage 1",
            x_unit: "deg",
            x: angles.clone(),
            to_file: 1.0,
            variants: vec![variant("stage 1 drive angle", &["stage1.drive_pressure_angle_deg"])],
            paper: "LSC 1.3658–1.3792 with no regular trend; the pressure angle \"has rarely effect\"",
            paper_values: Some([vec![1.3685, 1.3792, 1.3657, 1.3710, 1.3701, 1.3671, 1.3676, 1.3658], vec![]]),
            solver: Solver::Exact,
        },
        Study {
            id: "table4_pressure_angle_stage2",
            title: "Drive-flank pressure angle of stage 2 (large stars–sun)",
            source: "Table 4",
            x_label: "drive-flank normal pressure angle, stage 2",
            x_unit: "deg",
            x: angles,
            to_file: 1.0,
            variants: vec![variant("stage 2 drive angle", &["stage2.drive_pressure_angle_deg"])],
            paper: "LSC 1.5562–1.5754 with no regular trend",
            paper_values: Some([vec![], vec![1.5565, 1.5564, 1.5752, 1.5563, 1.5563, 1.5562, 1.5562, 1.5754]]),
            solver: Solver::Exact,
        },
        Study {
            id: "fig20_manufacturing_error",
            title: "Manufacturing error (eccentricity) of each gear",
            source: "Fig. 20",
            x_label: "eccentricity",
            x_unit: "µm",
            x: range(0.0, 30.0, 6),
            to_file: 1.0,
            variants: per_body("eccentricity_um"),
            paper: "LSC grows with the error; the external-mesh gears (sun, large star) matter most (about +0.1 over the range); more than the installation error",
            paper_values: None,
            solver: Solver::Exact,
        },
        Study {
            id: "fig21_installation_error",
            title: "Installation error of each gear",
            source: "Fig. 21",
            x_label: "installation error",
            x_unit: "µm",
            x: range(0.0, 30.0, 6),
            to_file: 1.0,
            variants: per_body("installation_um"),
            paper: "LSC grows with the installation error, less than with the manufacturing error",
            paper_values: None,
            solver: Solver::Exact,
        },
        Study {
            id: "fig22_support_stiffness",
            title: "Radial support stiffness of each gear",
            source: "Fig. 22",
            x_label: "radial support stiffness",
            x_unit: "N/m",
            x: range(2e10, 1e11, 5),
            to_file: 1.0,
            variants: BODIES
                .iter()
                .map(|(name, key)| variant(name, &[&format!("supports.{key}.radial_n_per_m")]))
                .collect(),
            paper: "stiffer sun support raises the LSC (about +0.02); stiffer large-star support lowers it (−0.025); stiffer ring and small-star supports lower it (about −0.01)",
            paper_values: None,
            solver: Solver::Exact,
        },
        Study {
            id: "fig23_mesh_damping",
            title: "Mesh damping of each stage",
            source: "Fig. 23",
            x_label: "mesh damping",
            x_unit: "N·s/m",
            x: range(0.5e6, 2.5e6, 5),
            to_file: 1.0,
            variants: vec![
                variant("stage 1 damping", &["stage1.mesh_damping_ns_per_m"]),
                variant("stage 2 damping", &["stage2.mesh_damping_ns_per_m"]),
            ],
            paper: "stage-1 LSC rises by about 0.2 over the range, stage-2 LSC by about 0.06",
            paper_values: None,
            solver: Solver::Exact,
        },
        Study {
            id: "fig24_installation_phase",
            title: "Initial phase of the installation error",
            source: "Fig. 24",
            x_label: "installation-error phase",
            x_unit: "rad",
            x: range(0.0, FRAC_PI_2, 7),
            to_file: 1.0,
            variants: vec![
                variant("central gears (ring and sun)", &["errors.ring.installation_phase_rad", "errors.sun.installation_phase_rad"]),
                variant("star gears (small and large)", &[
                    "errors.small_star.installation_phase_rad",
                    "errors.large_star.installation_phase_rad",
                ]),
            ],
            paper: "central gears: LSC rises to a maximum near 30° (0.52 rad) and then falls; star gears: LSC rises with the phase",
            paper_values: None,
            solver: Solver::Exact,
        },
        Study {
            id: "fig25_input_torque",
            title: "Input torque, symmetric 20°/20° against asymmetric 20°/30° teeth",
            source: "Fig. 25",
            x_label: "input torque",
            x_unit: "N·m",
            x: range(1e5, 6e5, 6),
            to_file: 1.0,
            variants: vec![
                Variant {
                    name: "asymmetric 20°/30°".into(),
                    base: Vec::new(),
                    paths: vec!["operating.input_torque_nm".into()],
                },
                Variant {
                    name: "symmetric 20°/20°".into(),
                    base: vec![
                        ("stage1.drive_pressure_angle_deg".into(), "20".into()),
                        ("stage2.drive_pressure_angle_deg".into(), "20".into()),
                    ],
                    paths: vec!["operating.input_torque_nm".into()],
                },
            ],
            paper: "LSC falls as the torque grows; the asymmetric train has the lower LSC at every torque",
            paper_values: None,
            solver: Solver::Exact,
        },
        Study {
            id: "floating_members",
            title: "Floating central members",
            source: "abstract (no figure)",
            x_label: "radial support stiffness of the floating member(s)",
            x_unit: "N/m",
            x: vec![0.0, 1e8, 1e13, 2e13],
            to_file: 1.0,
            // radial supports only: the axial supports stay (Table 2 values), as MODEL.md §4.3 asks
            variants: vec![
                Variant { base: keep_axial(&["ring"]), ..variant("ring floating", &["supports.ring.radial_n_per_m"]) },
                Variant { base: keep_axial(&["sun"]), ..variant("sun floating", &["supports.sun.radial_n_per_m"]) },
                Variant {
                    base: keep_axial(&["ring", "sun"]),
                    ..variant("ring and sun floating", &["supports.ring.radial_n_per_m", "supports.sun.radial_n_per_m"])
                },
            ],
            paper: "floating members are studied (no numbers given); the literature expects floating members to improve load sharing",
            paper_values: None,
            solver: Solver::Exact,
        },
        Study {
            id: "input_speed",
            title: "Input speed with time-varying (contact-line) mesh stiffness",
            source: "abstract (no figure)",
            x_label: "input speed",
            x_unit: "r/min",
            x: vec![1.0, 5.0, 17.0, 50.0, 100.0, 150.0, 200.0, 250.0, 300.0, 350.0, 400.0, 500.0, 700.0, 1000.0],
            to_file: 1.0,
            variants: vec![variant("contact-line stiffness", &["operating.input_speed_rpm"])],
            paper: "the influence of the input speed is analysed (no numbers given)",
            paper_values: None,
            solver: Solver::HhtContactLine,
        },
    ]
}

/// The model-file overrides of the time-integration settings for the speed study at `rpm`:
/// contact-line stiffness in both stages, Δt = 1/(40 f_m2), window one common period after 0.1 s
/// (MODEL.md §8.3, §9).
/// `mesh2_per_ring_turn` is f_m2 / f_I = z_I z_p2 / z_p1 (320 for the paper's teeth).
pub fn speed_settings(rpm: f64, mesh2_per_ring_turn: f64) -> Vec<(String, String)> {
    let f_mesh2 = mesh2_per_ring_turn * rpm / 60.0;
    let dt = 1.0 / (40.0 * f_mesh2);
    vec![
        ("stage1.stiffness_model".into(), "ContactLine".into()),
        ("stage2.stiffness_model".into(), "ContactLine".into()),
        ("simulation.dt_s".into(), format!("{dt:e}")),
        ("simulation.window_start_s".into(), "0.1".into()),
        ("simulation.window_periods".into(), "1".into()),
    ]
}
