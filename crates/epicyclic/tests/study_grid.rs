//! Grid expansion of parameter studies: axis syntax, linspace endpoints, the point order and the
//! errors that name the offending path.

use epicyclic::model::{preset, PerStar, TrainSpec};
use epicyclic::study::{linspace, Axis, AxisSource, Grid, StudyError, Sweep, SweepMethod, ValueKind};

fn paper() -> TrainSpec {
    preset("paper").expect("preset")
}

fn axis(text: &str) -> Axis {
    Axis::parse(text).expect("axis parses")
}

#[test]
fn linspace_includes_both_endpoints_exactly() {
    let v = linspace(20.0, 34.0, 8);
    assert_eq!(v, vec![20.0, 22.0, 24.0, 26.0, 28.0, 30.0, 32.0, 34.0]);
    // an inexact step still ends exactly on STOP
    let v = linspace(0.1, 0.7, 7);
    assert_eq!(v.len(), 7);
    assert_eq!(v[0].to_bits(), 0.1f64.to_bits());
    assert_eq!(v[6].to_bits(), 0.7f64.to_bits());
    assert!(v.windows(2).all(|w| w[1] > w[0]));
    assert_eq!(linspace(5.0, 5.0, 1), vec![5.0]);
    assert!(linspace(1.0, 2.0, 0).is_empty());
}

#[test]
fn range_axis_gives_float_texts_that_read_back_to_the_same_values() {
    let a = axis("stage1.drive_pressure_angle_deg=20:34:8");
    assert_eq!(a.path, "stage1.drive_pressure_angle_deg");
    assert_eq!(a.values, vec!["20.0", "22.0", "24.0", "26.0", "28.0", "30.0", "32.0", "34.0"]);
    assert_eq!(a.source, AxisSource::Linspace { start: 20.0, stop: 34.0, count: 8 });
    assert_eq!(a.value_kind(), ValueKind::Float);
    let b = axis("x=0.1:0.7:7");
    for (text, v) in b.values.iter().zip(linspace(0.1, 0.7, 7)) {
        assert_eq!(text.parse::<f64>().expect("float").to_bits(), v.to_bits(), "{text}");
    }
}

#[test]
fn list_axis_splits_only_at_top_level_commas() {
    let a = axis("errors.small_star.eccentricity_um=[6,0,0],[12,0,0], 3");
    assert_eq!(a.values, vec!["[6,0,0]", "[12,0,0]", "3"]);
    assert_eq!(a.value_kind(), ValueKind::Text);
    let b = axis(r#"stage1.law={kind="Backlash",backlash_um=50},{kind="Linear"}"#);
    assert_eq!(b.values, vec![r#"{kind="Backlash",backlash_um=50}"#, r#"{kind="Linear"}"#]);
    assert_eq!(axis("anchor=SunAnchored,PaperCompat").values, vec!["SunAnchored", "PaperCompat"]);
    assert_eq!(axis("teeth.sun=40,44").value_kind(), ValueKind::Integer);
    assert_eq!(axis("tooth.module_mm=3,3.5").value_kind(), ValueKind::Float);
    assert_eq!(axis("stars=3").values, vec!["3"]);
}

#[test]
fn malformed_axes_are_errors_that_quote_the_axis() {
    for text in [
        "stage1.drive_pressure_angle_deg",
        "stage1.drive_pressure_angle_deg=",
        "stage1.drive_pressure_angle_deg=20:34",
        "stage1.drive_pressure_angle_deg=20:34:x",
        "stage1.drive_pressure_angle_deg=20:34:0",
        "stage1.drive_pressure_angle_deg=20:34:1",
        "stage1.drive_pressure_angle_deg=a:34:3",
        "errors.small_star.eccentricity_um=[6,0,0",
        "errors.small_star.eccentricity_um=1,,2",
        "=1,2",
        "stage 1=1,2",
    ] {
        match Axis::parse(text) {
            Err(e @ StudyError::BadAxis { .. }) => assert!(e.to_string().contains(text), "{text}: {e}"),
            other => panic!("{text}: expected BadAxis, got {other:?}"),
        }
    }
}

#[test]
fn grid_order_is_row_major_with_the_last_axis_fastest() {
    let grid = Grid::new(vec![axis("a=1,2"), axis("b=x,y,z"), axis("c=10,20")]).expect("grid");
    assert_eq!(grid.len(), 12);
    let points: Vec<Vec<(&str, &str)>> = grid.points().map(|(_, p)| p).collect();
    let mut expected = Vec::new();
    for a in ["1", "2"] {
        for b in ["x", "y", "z"] {
            for c in ["10", "20"] {
                expected.push(vec![("a", a), ("b", b), ("c", c)]);
            }
        }
    }
    assert_eq!(points, expected);
    assert_eq!(grid.positions(7), Some(vec![1, 0, 1]));
    assert!(grid.point(12).is_none());
    assert_eq!(grid.points().map(|(i, _)| i).collect::<Vec<_>>(), (0..12).collect::<Vec<_>>());
}

#[test]
fn a_grid_without_axes_is_the_single_base_point() {
    let grid = Grid::new(vec![]).expect("grid");
    assert_eq!(grid.len(), 1);
    assert_eq!(grid.point(0), Some(vec![]));
}

#[test]
fn the_same_path_twice_is_an_error() {
    let e = Grid::new(vec![axis("stars=3"), axis("stars=4")]).expect_err("duplicate");
    assert_eq!(e, StudyError::DuplicatePath { path: "stars".into() });
}

#[test]
fn point_spec_applies_every_override_to_the_base() {
    let grid = Grid::new(vec![
        axis("stage1.drive_pressure_angle_deg=20:30:3"),
        axis("errors.small_star.eccentricity_um=[6,0,0],[12,0,0]"),
    ])
    .expect("grid");
    let sweep = Sweep::new(paper(), grid).expect("sweep");
    let spec = sweep.spec(3).expect("spec");
    assert_eq!(spec.stage1.drive_pressure_angle_deg, 25.0);
    assert_eq!(spec.errors.small_star.eccentricity_um, PerStar::Each(vec![12.0, 0.0, 0.0]));
    let mut expected = paper();
    expected.stage1.drive_pressure_angle_deg = 25.0;
    expected.errors.small_star.eccentricity_um = PerStar::Each(vec![12.0, 0.0, 0.0]);
    assert_eq!(spec, expected);
    assert!(matches!(sweep.spec(6), Err(StudyError::IndexOutOfRange { index: 6, len: 6 })));
}

#[test]
fn unknown_path_is_an_error_naming_the_path() {
    let grid = Grid::new(vec![axis("stage1.pressure_angle=20,30")]).expect("grid");
    let e = Sweep::new(paper(), grid).expect_err("unknown path");
    let text = e.to_string();
    assert!(matches!(e, StudyError::Override { ref path, .. } if path == "stage1.pressure_angle"), "{e:?}");
    assert!(text.contains("stage1.pressure_angle") && text.contains("unknown field"), "{text}");
}

#[test]
fn value_of_the_wrong_type_is_an_error_naming_the_path() {
    // START:STOP:COUNT gives floats; an integer field needs a list
    let grid = Grid::new(vec![axis("teeth.sun=40:44:3")]).expect("grid");
    let e = Sweep::new(paper(), grid).expect_err("float tooth count");
    assert!(e.to_string().contains("teeth.sun"), "{e}");
}

#[test]
fn default_method_is_exact_for_linear_time_invariant_models_and_hht_otherwise() {
    let lti =
        Sweep::new(paper(), Grid::new(vec![axis("stage1.drive_pressure_angle_deg=20,30")]).expect("grid"))
            .expect("sweep");
    assert_eq!(lti.method(), SweepMethod::Exact);
    let nonlinear =
        Sweep::new(paper(), Grid::new(vec![axis(r#"stage1.law={kind="ContactLoss"}"#)]).expect("grid"))
            .expect("sweep");
    assert_eq!(nonlinear.method(), SweepMethod::Hht);
    assert_eq!(nonlinear.with_method(SweepMethod::DormandPrince).method(), SweepMethod::DormandPrince);
    assert_eq!("dopri5".parse::<SweepMethod>(), Ok(SweepMethod::DormandPrince));
    assert!("rk4".parse::<SweepMethod>().is_err());
}

#[test]
fn star_columns_follow_a_stars_axis() {
    let sweep = Sweep::new(paper(), Grid::new(vec![axis("stars=3,4")]).expect("grid")).expect("sweep");
    let header = sweep.layout().header();
    assert!(header.contains(&"stage2_star4_mean_force_n".to_string()), "{header:?}");
    assert!(!header.iter().any(|h| h.contains("star5")), "{header:?}");
}
