//! The parallel runner of parameter studies: 1 thread against N threads (bitwise), skipping
//! finished points, stopping early, failed points, and the MODEL.md O21 pressure-angle study.

use epicyclic::model::preset;
use epicyclic::study::{Axis, Grid, Sweep, SweepMethod, SweepRow};
use std::collections::BTreeSet;
use std::ops::ControlFlow;

fn sweep(axes: &[&str]) -> Sweep {
    let axes = axes.iter().map(|a| Axis::parse(a).expect("axis")).collect();
    Sweep::new(preset("paper").expect("preset"), Grid::new(axes).expect("grid")).expect("sweep")
}

/// A small grid with an error pattern that breaks the star symmetry, so the stars differ.
fn small_sweep() -> Sweep {
    sweep(&["stage1.drive_pressure_angle_deg=20:34:3", "errors.small_star.eccentricity_um=[6,0,0],[12,3,0]"])
}

fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new().num_threads(threads).build().expect("thread pool")
}

/// Runs `sweep` on `threads` threads and returns the rows sorted by index.
fn run_on(sweep: &Sweep, threads: usize, skip: &BTreeSet<usize>) -> Vec<SweepRow> {
    let mut rows = Vec::new();
    let report = sweep.run(&pool(threads), skip, |row| {
        rows.push(row);
        ControlFlow::Continue(())
    });
    assert_eq!(report.delivered, rows.len());
    assert!(!report.stopped);
    rows.sort_by_key(|r| r.index);
    rows
}

/// Every number of the row as its bit pattern, so that equality is bitwise.
fn bits(row: &SweepRow) -> Vec<u64> {
    let s = row.result.as_ref().expect("solved");
    let mut out = vec![s.mean_output_torque_nm.to_bits()];
    for st in &s.stages {
        out.push(st.lsc.to_bits());
        out.push(st.peak_lsc.to_bits());
        for v in [&st.star_max, &st.star_min, &st.mean_force_n, &st.max_force_n, &st.star_max_time_s] {
            out.extend(v.iter().map(|x| x.to_bits()));
        }
    }
    out
}

#[test]
fn one_thread_and_several_threads_give_bitwise_identical_rows() {
    let sweep = small_sweep();
    let none = BTreeSet::new();
    let serial = run_on(&sweep, 1, &none);
    assert_eq!(serial.len(), 6);
    assert_eq!(serial.iter().map(|r| r.index).collect::<Vec<_>>(), (0..6).collect::<Vec<_>>());
    for threads in [2, 4] {
        let parallel = run_on(&sweep, threads, &none);
        assert_eq!(parallel, serial, "{threads} threads");
        for (a, b) in serial.iter().zip(&parallel) {
            assert_eq!(bits(a), bits(b), "{threads} threads, point {}", a.index);
        }
        let layout = sweep.layout();
        for (a, b) in serial.iter().zip(&parallel) {
            assert_eq!(layout.record(a), layout.record(b));
        }
    }
}

#[test]
fn rows_equal_the_point_solved_alone() {
    let sweep = small_sweep();
    let rows = run_on(&sweep, 2, &BTreeSet::new());
    for row in &rows {
        assert_eq!(row, &sweep.run_point(row.index).expect("in range"));
        assert_eq!(row.method, SweepMethod::Exact);
    }
    assert_eq!(rows[4].values, vec!["34.0", "[6,0,0]"]);
}

#[test]
fn skipped_indices_are_not_solved_and_the_rest_are_unchanged() {
    let sweep = small_sweep();
    let all = run_on(&sweep, 2, &BTreeSet::new());
    let skip: BTreeSet<usize> = [0, 3, 5].into();
    let rest = run_on(&sweep, 2, &skip);
    assert_eq!(rest.iter().map(|r| r.index).collect::<Vec<_>>(), vec![1, 2, 4]);
    for row in &rest {
        assert_eq!(row, &all[row.index]);
    }
    let mut report = None;
    let everything: BTreeSet<usize> = (0..6).collect();
    let mut called = false;
    report.replace(sweep.run(&pool(2), &everything, |_| {
        called = true;
        ControlFlow::Continue(())
    }));
    assert!(!called);
    assert_eq!(report.map(|r| (r.skipped, r.delivered)), Some((6, 0)));
}

#[test]
fn the_sink_can_stop_the_run_after_k_rows() {
    let sweep = small_sweep();
    let mut rows = Vec::new();
    let report = sweep.run(&pool(2), &BTreeSet::new(), |row| {
        rows.push(row);
        if rows.len() == 2 {
            ControlFlow::Break(())
        } else {
            ControlFlow::Continue(())
        }
    });
    assert!(report.stopped);
    assert_eq!(report.delivered, 2);
    assert_eq!(rows.len(), 2);
}

#[test]
fn a_failing_point_records_its_error_and_does_not_stop_the_sweep() {
    let sweep = sweep(&["stage1.drive_pressure_angle_deg=20,50,30"]);
    let rows = run_on(&sweep, 2, &BTreeSet::new());
    assert_eq!(rows.len(), 3);
    assert!(rows[0].is_ok() && rows[2].is_ok());
    let error = rows[1].error().expect("50° fails validation");
    assert!(error.contains("stage1.drive_pressure_angle_deg"), "{error}");
    let layout = sweep.layout();
    let record = layout.record(&rows[1]);
    assert_eq!(record.len(), layout.header().len());
    assert_eq!(record[2], "exact");
    assert_eq!(record[3], "failed");
    let error_column = layout.header().iter().position(|c| c == "error").expect("an error column");
    assert_eq!(record[error_column], error);
}

#[test]
fn o21_stage1_lsc_decreases_smoothly_with_the_drive_pressure_angle() {
    // MODEL.md §11 O21 (SunAnchored), printed to 4 decimals
    let sweep = sweep(&["stage1.drive_pressure_angle_deg=20:34:8"]);
    let rows = run_on(&sweep, 2, &BTreeSet::new());
    let lsc: Vec<f64> = rows.iter().map(|r| r.stage_lsc().expect("solved")[0]).collect();
    for (i, printed) in [(0, 1.3077), (3, 1.2724), (5, 1.2649), (7, 1.2586)] {
        assert!((lsc[i] - printed).abs() <= 5e-5, "point {i}: {} vs {printed}", lsc[i]);
    }
    // a smooth monotonic decrease: every 2° step lowers the LSC, by less than 0.02 (no jump; the
    // steps are 0.002–0.012 and change slope near 26° where another star/time takes the maximum)
    let steps: Vec<f64> = lsc.windows(2).map(|w| w[0] - w[1]).collect();
    assert!(steps.iter().all(|&s| s > 0.0 && s < 0.02), "{lsc:?}");
}

#[test]
fn time_integration_points_are_solved_with_the_chosen_method() {
    // a 0.1 s window after a 0.02 s transient keeps the test fast (a whole common period is
    // 3.5 s); the frozen-static start makes the transient small
    let base = preset("paper")
        .expect("preset")
        .with_assignments(&["simulation.window_start_s=0.02", "simulation.window_end_s=0.12"])
        .expect("set");
    let grid =
        Grid::new(vec![Axis::parse("stage1.drive_pressure_angle_deg=30").expect("axis")]).expect("grid");
    let sweep = Sweep::new(base, grid).expect("sweep");
    let exact = sweep.clone().with_method(SweepMethod::Exact).run_point(0).expect("in range");
    let exact = exact.stage_lsc().expect("solved");
    // (Dormand–Prince is dispatched the same way but crawls on the 1e13 N/m supports; not here)
    for method in [SweepMethod::Hht] {
        let row = sweep.clone().with_method(method).run_point(0).expect("in range");
        assert_eq!(row.method, method);
        let lsc = row.stage_lsc().unwrap_or_else(|| panic!("{method}: {:?}", row.error()));
        // the maximum over part of the period cannot exceed the exact one over the whole period
        // (beyond the integration error); it is well above 1 with these errors
        for (t, e) in lsc.iter().zip(&exact) {
            assert!(*t > 1.05 && *t < e + 1e-4, "{method}: {t} vs exact {e}");
        }
    }
}
