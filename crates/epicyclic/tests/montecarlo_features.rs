//! MONTECARLO.md features beyond the oracles: the two-pass summary of a study larger than memory
//! (§5.2 rule 3), the uncertainty of the sampled Sobol indices (§3.4 Level 1), and the inverse
//! design's CVaR criterion, exchange pass, monotonicity check and non-gear shares (§4.1–4.3).

use epicyclic::model::{preset, GearTrain};
use epicyclic::study::monte_carlo::*;

const CLASS5: &str = include_str!("../../../examples/tolerances-class5.toml");

fn train(sets: &[&str]) -> GearTrain {
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    preset("paper").and_then(|s| s.with_assignments(&sets)).and_then(|s| s.validate()).expect("valid model")
}

fn study(t: &GearTrain, tol: &str) -> MonteCarlo {
    let tol = ToleranceSpec::from_toml_str(tol).expect("tolerance file parses");
    MonteCarlo::new(t, tol.validate(t).expect("valid tolerances")).expect("linear model")
}

/// The two-pass route gives bitwise the in-memory summary: every field's Debug text (which
/// prints each f64 so that it parses back to the same bits) is identical. Checked with the
/// default 2¹⁶ fine bins, with 3 bins (a needed rank shares its bin with a third of the sample)
/// and with 1 bin (everything collected), on a study whose last chunk is partial.
#[test]
fn two_pass_summary_equals_the_in_memory_one_bitwise() {
    let t = train(&[]);
    let tol = CLASS5.replace("samples = 100_000", "samples = 5_000");
    let mut mc = study(&t, &tol);
    mc.model.settings.chunk_size = 700;
    let n = 5_000;
    let all = mc.run_in_memory(n);
    let direct = format!("{:?}", summarise(&mc, &all));
    for bins in [FINE_BINS, 3, 1] {
        let mut reads = 0;
        let mut read = |c: usize| -> Result<Records, ()> {
            reads += 1;
            Ok(mc.chunk(c, n))
        };
        let passes = summarise_in_passes(&mc, mc.chunk_count(n), bins, &mut read).expect("no read error");
        assert_eq!(reads, 2 * mc.chunk_count(n), "each chunk is read once per pass");
        assert_eq!(format!("{passes:?}"), direct, "fine bins {bins}");
    }
}

/// The bootstrap standard errors of the Sobol indices estimate the estimators' sampling spread.
/// Output: the linear F_{1,1}(1 rad)/F̄ of MC13, whose exact total indices are the Level-0 shares.
/// Over 12 independent seeds of n = 3000 base samples: (1) the pooled spread of S_T and S_1
/// across seeds matches the mean bootstrap standard error within [0.7, 1.4] (12 replicates × 16
/// groups; the ratio of two spread estimates of ~190 and 200 degrees of freedom, correlated across
/// groups, stays well inside that); (2) the seed-mean of S_T lies within 4 standard errors of
/// the exact share for every group (a calibrated error bar covers the truth).
#[test]
fn sobol_bootstrap_errors_match_the_sampling_spread() {
    let t = train(&[]);
    let base = study(&t, CLASS5);
    let shares = linear_shares(&base, 0);
    let seeds = 12;
    let runs: Vec<Vec<SobolIndex>> = (0..seeds)
        .map(|s| {
            let mut mc = base.clone();
            mc.model.settings.seed = 100 + s;
            sobol(&mc, 3000, SobolOutput::MeshForce { mesh: 0, theta: 1.0 })
        })
        .collect();
    let groups = runs[0].len();
    let (mut spread_t, mut se_t, mut spread_1, mut se_1) = (0.0, 0.0, 0.0, 0.0);
    for g in 0..groups {
        let col = |f: &dyn Fn(&SobolIndex) -> f64| runs.iter().map(|r| f(&r[g])).collect::<Vec<f64>>();
        let var = |v: &[f64]| {
            let m = v.iter().sum::<f64>() / v.len() as f64;
            v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len() - 1) as f64
        };
        let totals = col(&|i| i.total);
        spread_t += var(&totals);
        spread_1 += var(&col(&|i| i.first_order));
        let mean_se = col(&|i| i.total_se).iter().sum::<f64>() / seeds as f64;
        se_t += col(&|i| i.total_se * i.total_se).iter().sum::<f64>() / seeds as f64;
        se_1 += col(&|i| i.first_order_se * i.first_order_se).iter().sum::<f64>() / seeds as f64;
        let exact = shares.iter().find(|s| s.group == runs[0][g].group).map_or(f64::NAN, |s| s.share);
        let mean_t = totals.iter().sum::<f64>() / seeds as f64;
        let z = (mean_t - exact) / (mean_se / (seeds as f64).sqrt());
        assert!(z.abs() < 4.0, "{}: S_T {mean_t} against the exact {exact}, z = {z}", runs[0][g].group);
        for r in &runs {
            let i = &r[g];
            assert!(i.total_ci[0] <= i.total && i.total <= i.total_ci[1] + 1e-12, "{i:?}");
        }
    }
    for (name, spread, se) in [("S_T", spread_t, se_t), ("S_1", spread_1, se_1)] {
        let ratio = (spread / se).sqrt();
        assert!((0.7..1.4).contains(&ratio), "{name}: sampling spread / bootstrap se = {ratio}");
    }
}

fn request(criterion: Criterion, exchange: bool, costs: [f64; 4]) -> AllocationRequest {
    AllocationRequest {
        target: 1.10,
        quantile: 0.95,
        samples: 3000,
        validation_samples: 3000,
        costs,
        criterion,
        exchange,
    }
}

/// §4.2 with the ISO-stiffness example: without the exchange pass the design is the greedy one;
/// with it, every accepted step lowers the cost Σ c_g (11 − A_g) and stays feasible on the CRN
/// samples, and at the end no single "loosen g, tighten h" pair with c_g > c_h is feasible, nor
/// any single loosening (each of those designs was evaluated, and is found among the trials
/// above the target).
#[test]
fn exchange_pass_lowers_the_cost_and_ends_at_a_local_optimum() {
    let t = train(&["stage1.mesh_stiffness_n_per_m=1.45e9", "stage2.mesh_stiffness_n_per_m=1.45e9"]);
    let tol = ToleranceSpec::from_toml_str(CLASS5).expect("parses");
    let costs = [1.0, 1.0, 3.0, 3.0];
    let plain = allocate(&t, &tol, &request(Criterion::Quantile, false, costs)).expect("designs");
    assert_eq!(plain.greedy, plain.design);
    assert!(plain.exchanges.is_empty());
    let a = allocate(&t, &tol, &request(Criterion::Quantile, true, costs)).expect("designs");
    assert_eq!(a.greedy, plain.greedy, "the exchange pass starts from the greedy result");
    let design = a.design.clone().expect("feasible");
    assert!(design.value <= 1.10);
    let [greedy_cost, cost] = a.cost.expect("cost");
    assert!(cost <= greedy_cost);
    assert_eq!(cost < greedy_cost, !a.exchanges.is_empty(), "{:?}", a.exchanges);
    let mut last = greedy_cost;
    for step in &a.exchanges {
        let c = design_cost(step.classes, &costs);
        assert!(step.value <= 1.10 && c < last, "{step:?} costs {c} after {last}");
        last = c;
    }
    let find = |c: [u8; 4]| a.trials.iter().find(|t| t.classes == c).cloned();
    for g in 0..4 {
        let mut up = design.classes;
        if up[g] < 11 {
            up[g] += 1;
            assert!(find(up).expect("evaluated").value > 1.10, "loosening {g} is still feasible");
        }
        for h in 0..4 {
            let mut c = design.classes;
            if g == h || c[g] >= 11 || c[h] <= 1 || costs[g] <= costs[h] {
                continue;
            }
            c[g] += 1;
            c[h] -= 1;
            assert!(find(c).expect("evaluated").value > 1.10, "exchange {g}/{h} to {c:?} is still feasible");
        }
    }
}

/// CVaR_p as the criterion: every trial's value is its CVaR, with a positive interval; the
/// non-gear shares are the Level-0 shares of
/// bearing runout and installation only; the monotonicity check compares every ordered pair
/// of visited designs.
#[test]
fn cvar_criterion_and_the_design_outputs() {
    let t = train(&["stage1.mesh_stiffness_n_per_m=1.45e9", "stage2.mesh_stiffness_n_per_m=1.45e9"]);
    let tol = ToleranceSpec::from_toml_str(CLASS5).expect("parses");
    let a = allocate(&t, &tol, &request(Criterion::Cvar, false, [1.0, 1.0, 3.0, 3.0])).expect("designs");
    for tr in &a.trials {
        assert_eq!(tr.value, tr.cvar);
        assert!(tr.half_width > 0.0);
    }
    assert!(a
        .non_gear_shares_floor
        .groups
        .iter()
        .all(|g| matches!(g.source_type, SourceType::Runout | SourceType::Installation)));
    assert!(a.non_gear_shares_floor.total > 0.0 && a.non_gear_shares_floor.total <= 1.0 + 1e-12);
    if let (Some(design), Some(shares)) = (&a.design, &a.non_gear_shares_design) {
        assert!(design.value <= 1.10);
        assert_eq!(shares.classes, design.classes);
        // looser gears leave the bearings and seats a smaller share of the variance
        assert!(shares.total <= a.non_gear_shares_floor.total);
    }
    let ordered = a
        .trials
        .iter()
        .flat_map(|x| a.trials.iter().map(move |y| (x, y)))
        .filter(|(x, y)| x.classes != y.classes && x.classes.iter().zip(&y.classes).all(|(p, q)| p <= q))
        .count();
    assert_eq!(a.monotonicity.pairs, ordered);
}
